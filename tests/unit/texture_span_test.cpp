// The row sampler of the texture and threshold effects gives, pixel for pixel and bit for bit,
// what the one-pixel anisotropic sampler gives: for isotropic and anisotropic footprints, at
// every level of the pyramid, for coordinates far out (reduced) or not finite, and it writes 0
// where there is no surface.
#include "capriccio/effects/texture.h"
#include "effects/texture_span.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

using namespace capriccio;
using namespace capriccio::effects;

namespace {

std::uint32_t bits(float f) {
    return std::bit_cast<std::uint32_t>(f);
}

/// A non-square grey texture of random values, so that the two axes' wrapping differ.
std::shared_ptr<const Texture> random_texture(int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> value(0.0f, 1.0f);
    Plane<float> p(w, h);
    for (float& v : p.pixels())
        v = value(rng);
    return Texture::grey("random", p);
}

void expect_span_equals_pixels(const Texture& t, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> coord(-3000.0f, 3000.0f), width(0.0f, 40.0f),
        axis(-90.0f, 90.0f), pick(0.0f, 1.0f);
    constexpr int n = kSpanPixels;
    for (int round = 0; round < 40; ++round) {
        std::vector<float> u(n), v(n), minor(n), au(n), av(n), out(n, -7.0f);
        for (int i = 0; i < n; ++i) {
            u[i] = coord(rng), v[i] = coord(rng);
            minor[i] = width(rng), au[i] = axis(rng), av[i] = axis(rng);
            const float p = pick(rng);
            if (p < 0.1f)
                minor[i] = -1.0f; // no surface
            else if (p < 0.3f)
                au[i] *= 0.01f, av[i] *= 0.01f; // isotropic, fine levels
            else if (p < 0.35f)
                u[i] = 3.0e7f * (pick(rng) - 0.5f); // reduced before flooring
            else if (p < 0.37f)
                v[i] = INFINITY;
            else if (p < 0.39f)
                au[i] = NAN;
            else if (p < 0.45f)
                minor[i] = 1e6f; // beyond the top level
        }
        sample_grey_span(t, n, u.data(), v.data(), minor.data(), au.data(), av.data(), out.data());
        for (int i = 0; i < n; ++i) {
            const float want =
                minor[i] < 0.0f ? 0.0f : t.sample_grey(u[i], v[i], minor[i], au[i], av[i]);
            EXPECT_EQ(bits(out[i]), bits(want))
                << "pixel " << i << " of round " << round << ": u " << u[i] << " v " << v[i]
                << " minor " << minor[i] << " axis " << au[i] << "," << av[i] << ": " << out[i]
                << " against " << want;
        }
    }
}

} // namespace

TEST(TextureSpan, EqualsTheOnePixelSamplerOnABuiltInTexture) {
    expect_span_equals_pixels(*find_texture("bricks"), 1);
}

TEST(TextureSpan, EqualsTheOnePixelSamplerOnANonSquareTexture) {
    expect_span_equals_pixels(*random_texture(64, 16, 5), 2);
}

TEST(TextureSpan, ShorterSpansGiveTheSameValues) {
    // The first k pixels of a span are the same whatever follows them.
    const auto t = find_texture("bricks");
    std::vector<float> u(kSpanPixels), v(kSpanPixels), minor(kSpanPixels), au(kSpanPixels),
        av(kSpanPixels), all(kSpanPixels), part(kSpanPixels);
    for (int i = 0; i < kSpanPixels; ++i) {
        u[i] = 3.7f * float(i), v[i] = 100.0f - 2.1f * float(i);
        minor[i] = 0.1f * float(i), au[i] = 0.5f * float(i), av[i] = 0.2f * float(i % 7);
    }
    sample_grey_span(*t, kSpanPixels, u.data(), v.data(), minor.data(), au.data(), av.data(),
                     all.data());
    for (int k : {1, 5, 16, 17, 63}) {
        sample_grey_span(*t, k, u.data(), v.data(), minor.data(), au.data(), av.data(),
                         part.data());
        for (int i = 0; i < k; ++i)
            EXPECT_EQ(bits(part[i]), bits(all[i])) << "span of " << k << ", pixel " << i;
    }
}

TEST(TextureQuads, TexelCentresReadTheLevelToSixteenBits) {
    // At a texel's centre, with a footprint of one texel, the sampler reads that texel of level
    // 0 alone: its value to within half a 16-bit step, at every texel (the quads' neighbours
    // wrap at both edges).
    const auto t = random_texture(32, 8, 11);
    for (int y = 0; y < t->height(); ++y)
        for (int x = 0; x < t->width(); ++x)
            ASSERT_NEAR(t->sample_grey(float(x) + 0.5f, float(y) + 0.5f, 1.0f),
                        t->grey_level(0).at(x, y), 0.5f * t->grey_unit())
                << x << "," << y;
    // Halfway between the last texel and the first (wrapped), the mean of the two.
    const float between = t->sample_grey(float(t->width()), 0.5f, 1.0f);
    EXPECT_NEAR(between,
                0.5f * (t->grey_level(0).at(t->width() - 1, 0) + t->grey_level(0).at(0, 0)),
                t->grey_unit());
}

TEST(TextureQuads, BrightColourTexturesKeepTheirLuminance) {
    // A scene-linear colour texture may be brighter than 1: its steps scale to its brightest
    // texel instead of clipping (the opacity tint and thresholds read its luminance).
    Plane<Rgba> p(4, 4, Rgba{4.0f, 4.0f, 4.0f, 1.0f});
    p.at(1, 1) = {0.5f, 0.5f, 0.5f, 1.0f};
    const auto t = Texture::colour("bright", p);
    EXPECT_NEAR(t->sample_grey(0.5f, 0.5f, 1.0f), 4.0f, 4.0f / 65535.0f);
    EXPECT_NEAR(t->sample_grey(1.5f, 1.5f, 1.0f), 0.5f, 4.0f / 65535.0f);
}
