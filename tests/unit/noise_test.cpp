// Gradient noise: deterministic by seed, in its documented range, mean about zero, continuous,
// zero on the lattice; fractal noise and turbulence in range.
#include <cmath>

#include <gtest/gtest.h>

#include "effects/noise.h"

using capriccio::effects::GradientNoise;

namespace {

/// Sample points spread over many lattice cells, off the lattice.
template <class F>
void for_samples(int count, F&& f) {
    for (int i = 0; i < count; ++i) {
        const float t = float(i);
        f(std::fmod(t * 0.6180339f, 97.0f) - 40.0f, std::fmod(t * 0.4142135f, 89.0f) - 30.0f,
          std::fmod(t * 0.7320508f, 83.0f) - 20.0f);
    }
}

} // namespace

TEST(Noise, IsDeterministicBySeedAndDiffersBetweenSeeds) {
    const GradientNoise a(7), b(7), c(8);
    int differ = 0;
    for_samples(2000, [&](float x, float y, float z) {
        ASSERT_EQ(a.noise(x, y, z), b.noise(x, y, z));
        ASSERT_EQ(a.noise(x, y), b.noise(x, y));
        ASSERT_EQ(a.fbm(x, y, z, 5), b.fbm(x, y, z, 5));
        differ += a.noise(x, y, z) != c.noise(x, y, z) ? 1 : 0;
    });
    EXPECT_GT(differ, 1900);
}

TEST(Noise, StaysInRangeWithMeanAboutZero) {
    const GradientNoise n(3);
    double sum2 = 0, sum3 = 0, sum_fbm = 0, sum_turb = 0;
    float max2 = 0, max3 = 0;
    const int count = 50000;
    for_samples(count, [&](float x, float y, float z) {
        const float v2 = n.noise(x, y), v3 = n.noise(x, y, z);
        const float f = n.fbm(x, y, z, 6), t = n.turbulence(x, y, z, 6);
        ASSERT_LE(std::abs(v2), 1.0f);
        ASSERT_LE(std::abs(v3), 1.0f);
        ASSERT_LE(std::abs(f), 1.0f);
        ASSERT_GE(t, 0.0f);
        ASSERT_LE(t, 1.0f);
        const float u = n.unit_fbm(x, y, z, 4);
        ASSERT_GE(u, 0.0f);
        ASSERT_LE(u, 1.0f);
        max2 = std::max(max2, std::abs(v2));
        max3 = std::max(max3, std::abs(v3));
        sum2 += v2, sum3 += v3, sum_fbm += f, sum_turb += t;
    });
    EXPECT_NEAR(sum2 / count, 0.0, 0.02);
    EXPECT_NEAR(sum3 / count, 0.0, 0.02);
    EXPECT_NEAR(sum_fbm / count, 0.0, 0.02);
    // Not a constant: the noise uses most of its range.
    EXPECT_GT(max2, 0.6f);
    EXPECT_GT(max3, 0.6f);
    // Turbulence is the mean of |noise|: clearly positive, well below 1.
    EXPECT_GT(sum_turb / count, 0.1);
    EXPECT_LT(sum_turb / count, 0.4);
}

TEST(Noise, IsZeroOnTheLatticeAndContinuous) {
    const GradientNoise n(11);
    for (int i = -5; i <= 5; ++i) {
        EXPECT_EQ(n.noise(float(i), float(2 * i)), 0.0f);
        EXPECT_EQ(n.noise(float(i), float(-i), float(3 * i)), 0.0f);
    }
    // A small step moves the value by at most (max gradient slope) × step.
    for_samples(5000, [&](float x, float y, float z) {
        const float h = 1e-3f;
        ASSERT_NEAR(n.noise(x, y, z), n.noise(x + h, y, z), 4 * h);
        ASSERT_NEAR(n.noise(x, y), n.noise(x, y + h), 4 * h);
    });
}

TEST(Noise, ValuesDecorrelateOverALatticeCell) {
    // Neighbouring cells are independent enough: the correlation of n(p) and n(p + 1.5 x̂) is
    // small, while n(p) and n(p + 0.05 x̂) are almost equal.
    const GradientNoise n(5);
    double sab = 0, saa = 0, sbb = 0, near_diff = 0;
    const int count = 20000;
    for_samples(count, [&](float x, float y, float z) {
        const double a = n.noise(x, y, z), b = n.noise(x + 1.5f, y, z);
        sab += a * b, saa += a * a, sbb += b * b;
        near_diff += std::abs(a - double(n.noise(x + 0.05f, y, z)));
    });
    EXPECT_LT(std::abs(sab / std::sqrt(saa * sbb)), 0.15);
    EXPECT_LT(near_diff / count, 0.05);
}
