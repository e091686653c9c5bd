// The seeded lattice permutation of the gradient noise.
#include "noise.h"

#include <numeric>
#include <utility>

#include "capriccio/core/random.h"

namespace capriccio::effects {

GradientNoise::GradientNoise(std::uint64_t seed) noexcept {
    std::array<std::uint16_t, 256> p{};
    std::iota(p.begin(), p.end(), std::uint16_t(0));
    // Fisher–Yates with SplitMix64: the same permutation on every platform.
    SplitMix64 random(seed ^ 0x6e6f697365ull);
    for (int i = 255; i > 0; --i)
        std::swap(p[std::size_t(i)], p[std::size_t(random.integer(0, i))]);
    for (std::size_t i = 0; i < 512; ++i)
        m_perm[i] = p[i & 255u];
}

} // namespace capriccio::effects
