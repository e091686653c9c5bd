// Fog: monotone in the distance from the eye, none before 'near' and full beyond 'far' (linear),
// 1 − exp(−density·d) (exponential), strength 0 changes nothing.
#include <algorithm>
#include <limits>

#include <glm/geometric.hpp>

#include "capriccio/core/error.h"
#include "capriccio/geometry/positions.h"
#include "effect_test_support.h"
#include "effects/colour_with_alpha.h"

using namespace capriccio;

namespace {

/// Every pixel's effect scale and its distance, measured independently of the effect: the true
/// 3D distance from the camera's eye in double, or the planar depth.
struct Samples {
    std::vector<float> amount;
    std::vector<double> distance;
    std::vector<bool> surface;
};

Samples sample_fog(const Document& doc, const effects::EffectParams& params, bool planar = false) {
    const int w = doc.input().width(), h = doc.input().height();
    auto source = test::make_source(doc, "fog", params);
    Samples s;
    std::vector<Rgba> row(static_cast<std::size_t>(w));
    const Camera& camera = doc.input().camera;
    for (int y = 0; y < h; ++y) {
        source->colour_row(y, 0, w, row.data());
        for (int x = 0; x < w; ++x) {
            const double z = doc.depth().at(x, y);
            s.amount.push_back(row[std::size_t(x)].a);
            s.surface.push_back(std::isfinite(z));
            s.distance.push_back(!std::isfinite(z) ? std::numeric_limits<double>::infinity()
                                 : planar
                                     ? z
                                     : glm::length(world_position(camera, x, y, z) - camera.eye()));
        }
    }
    return s;
}

/// For every pair of surface pixels with d_i < d_j, a_i ≤ a_j (to float rounding): sorted by
/// distance, no pixel has less fog than the most of any pixel clearly nearer.
void expect_monotone(const Samples& s) {
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < s.amount.size(); ++i)
        if (s.surface[i])
            order.push_back(i);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return s.distance[a] < s.distance[b]; });
    ASSERT_GT(order.size(), 1000u);
    // Running maximum over the pixels nearer by more than the float rounding of a distance.
    float most_nearer = 0;
    std::size_t k = 0, violations = 0;
    for (std::size_t j : order) {
        while (s.distance[order[k]] < s.distance[j] * (1 - 1e-5)) {
            most_nearer = std::max(most_nearer, s.amount[order[k]]);
            ++k;
        }
        violations += s.amount[j] + 1e-6f < most_nearer ? 1 : 0;
    }
    EXPECT_EQ(violations, 0u);
    // And the fog does vary over the picture.
    EXPECT_GT(s.amount[order.back()] - s.amount[order.front()], 0.3f);
}

} // namespace

TEST(Fog, IsMonotoneInDistanceForEveryFalloffAndDistance) {
    auto doc = test::sample_document("city", 320, 200);
    expect_monotone(sample_fog(*doc, {{"near", 20.0}, {"far", 300.0}}));
    expect_monotone(sample_fog(*doc, {{"falloff", std::string("exponential")}, {"near", 5.0}}));
    expect_monotone(sample_fog(*doc, {{"distance", std::string("depth")}, {"near", 20.0}}, true));
}

TEST(Fog, LinearIsZeroBeforeNearFullBeyondFarAndStraightBetween) {
    auto doc = test::sample_document("city", 320, 200);
    const double near = 30, far = 150;
    const Samples s = sample_fog(*doc, {{"near", near}, {"far", far}, {"strength", 1.0}});
    std::size_t before = 0, beyond = 0;
    for (std::size_t i = 0; i < s.amount.size(); ++i) {
        if (!s.surface[i]) {
            ASSERT_EQ(s.amount[i], 1.0f); // the sky gets the far value
            continue;
        }
        const double d = s.distance[i];
        // Away from the ends by more than the float rounding of a distance.
        if (d < near * (1 - 1e-5)) {
            ASSERT_EQ(s.amount[i], 0.0f) << d;
            ++before;
        } else if (d > far * (1 + 1e-5)) {
            ASSERT_EQ(s.amount[i], 1.0f) << d;
            ++beyond;
        } else {
            ASSERT_NEAR(s.amount[i], (d - near) / (far - near), 1e-4) << d;
        }
    }
    EXPECT_GT(before, 100u);
    EXPECT_GT(beyond, 100u);
}

TEST(Fog, ExponentialIsOneMinusExpOfDensityTimesDistance) {
    auto doc = test::sample_document("city", 320, 200);
    for (const double density : {0.003, 0.02, 0.2}) {
        const Samples s = sample_fog(
            *doc, {{"falloff", std::string("exponential")}, {"near", 0.0}, {"density", density}});
        for (std::size_t i = 0; i < s.amount.size(); ++i)
            if (s.surface[i]) {
                ASSERT_NEAR(s.amount[i], 1 - std::exp(-density * s.distance[i]), 1e-4)
                    << density << " at " << s.distance[i];
            }
    }
    // Strength scales it; the planar depth is the other choice of distance.
    const Samples p = sample_fog(*doc,
                                 {{"falloff", std::string("exponential")},
                                  {"near", 0.0},
                                  {"density", 0.01},
                                  {"strength", 0.5},
                                  {"distance", std::string("depth")}},
                                 true);
    for (std::size_t i = 0; i < p.amount.size(); ++i)
        if (p.surface[i]) {
            ASSERT_NEAR(p.amount[i], 0.5 * (1 - std::exp(-0.01 * p.distance[i])), 1e-4);
        }
}

TEST(Fog, ClearSkyAndStrengthZeroChangeNothingThere) {
    auto doc = test::sample_document("city", 160, 100);
    const Samples s = sample_fog(*doc, {{"background", std::string("clear")}});
    for (std::size_t i = 0; i < s.amount.size(); ++i)
        if (!s.surface[i]) {
            ASSERT_EQ(s.amount[i], 0.0f);
        }
    const Plane<Rgba> before = doc->canvas();
    doc->apply(test::effect_fill("fog", {{"strength", 0.0}}, {0.7f, 0.8f, 0.9f}));
    doc->apply(test::effect_fill(
        "fog", {{"strength", 0.0}, {"falloff", std::string("exponential")}}, {0.7f, 0.8f, 0.9f}));
    EXPECT_TRUE(doc->canvas() == before);
}

TEST(Fog, FarNotBeyondNearIsAClearError) {
    auto doc = test::sample_document("city", 64, 40);
    try {
        test::make_source(*doc, "fog", {{"near", 50.0}, {"far", 50.0}});
        FAIL() << "no error";
    } catch (const ParameterError& e) {
        EXPECT_NE(std::string(e.what()).find("fog: 'far'"), std::string::npos) << e.what();
    }
    // The exponential falloff does not use 'far'.
    EXPECT_NO_THROW(test::make_source(
        *doc, "fog", {{"near", 50.0}, {"far", 50.0}, {"falloff", std::string("exponential")}}));
}

TEST(Fog, MatchesGolden) {
    auto doc = test::sample_document("city", 160, 100);
    doc->apply(test::effect_fill("fog", {{"near", 20.0}, {"far", 260.0}, {"strength", 0.85}},
                                 {0.72f, 0.78f, 0.88f}));
    test::expect_matches_golden(doc->canvas(), "effects/fog");
}

TEST(Fog, ColourWithAlphaWritesExactlyTheNPixelsAsked) {
    // The fog's writer shuffles whole vectors of alphas with the colour, 4, 8 or 16 at a time
    // by the processor; each copy this processor runs, for every length, must give the plain
    // loop's pixels and leave the next one alone.
    using Copy = void (*)(Rgb, const float*, int, Rgba*) noexcept;
    std::vector<std::pair<const char*, Copy>> copies{
        {"chosen", effects::colour_with_alpha}, {"baseline", effects::colour_with_alpha_baseline}};
#if defined(__x86_64__) && defined(__linux__)
    if (__builtin_cpu_supports("avx2"))
        copies.emplace_back("avx2", effects::colour_with_alpha_avx2);
    if (__builtin_cpu_supports("avx512f"))
        copies.emplace_back("avx512", effects::colour_with_alpha_avx512);
#endif
    const Rgb colour{0.25f, 0.5f, 0.75f};
    std::vector<float> alpha(70);
    for (std::size_t i = 0; i < alpha.size(); ++i)
        alpha[i] = float(i) / 64.0f - 0.1f;
    for (const auto& [name, copy] : copies)
        for (int n = 0; n <= 69; ++n) {
            std::vector<Rgba> out(std::size_t(n) + 1, Rgba{9, 9, 9, 9});
            copy(colour, alpha.data(), n, out.data());
            for (int i = 0; i < n; ++i)
                ASSERT_EQ(out[std::size_t(i)], (Rgba{0.25f, 0.5f, 0.75f, alpha[std::size_t(i)]}))
                    << name << " " << n << " " << i;
            ASSERT_EQ(out[std::size_t(n)], (Rgba{9, 9, 9, 9})) << name << " " << n;
        }
}
