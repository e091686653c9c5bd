#pragma once
// Deterministic, platform-independent random numbers for dabs (the standard distributions differ
// between library implementations, and a replay must be bit-identical).
#include <cstdint>

namespace capriccio::paint {

/// SplitMix64 of `seed` mixed with `index`: one independent stream per dab.
class DabRandom {
public:
    DabRandom(std::uint64_t seed, std::uint64_t index) noexcept
        : m_state(seed ^ (index * 0xd1b54a32d192ed03ull)) {}
    /// Uniform in [0, 1).
    double uniform() noexcept {
        std::uint64_t z = (m_state += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        z ^= z >> 31;
        return double(z >> 11) * 0x1.0p-53;
    }

private:
    std::uint64_t m_state;
};

} // namespace capriccio::paint
