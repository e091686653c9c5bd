#pragma once
/// Deterministic, platform-independent random numbers: the standard library's distributions
/// differ between implementations, and a replay or a sample scene must be bit-identical.
#include <algorithm>
#include <cstdint>

namespace capriccio {

/// SplitMix64.
class SplitMix64 {
public:
    explicit SplitMix64(std::uint64_t seed) noexcept : m_state(seed) {}
    /// Uniform in [0, 1).
    double uniform() noexcept {
        std::uint64_t z = (m_state += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        z ^= z >> 31;
        return double(z >> 11) * 0x1.0p-53;
    }
    double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
    /// Uniform integer in [lo, hi].
    int integer(int lo, int hi) noexcept {
        return std::min(hi, lo + int(uniform() * double(hi - lo + 1)));
    }

private:
    std::uint64_t m_state;
};

/// One independent stream per (seed, index), e.g. per dab of a stroke.
inline SplitMix64 random_stream(std::uint64_t seed, std::uint64_t index) noexcept {
    return SplitMix64(seed ^ (index * 0xd1b54a32d192ed03ull));
}

} // namespace capriccio
