// Grading by height and round a point: height_grade is monotone in the world height along the
// scene's up axis, mist thins with height, halo falls with the 3D distance from its centre.
#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "capriccio/core/error.h"
#include "capriccio/geometry/positions.h"
#include "effect_test_support.h"

using namespace capriccio;

namespace {

/// The effect scale of every surface pixel with a measure of its world point (computed here in
/// double, independently of the effects' row kernels).
struct Samples {
    std::vector<float> amount;
    std::vector<double> measure;
    std::size_t background = 0;
    float background_max = 0;
};

template <class Measure>
Samples sample(const Document& doc, const std::string& effect, const effects::EffectParams& params,
               Measure&& measure) {
    const int w = doc.input().width(), h = doc.input().height();
    auto source = test::make_source(doc, effect, params);
    Samples s;
    std::vector<Rgba> row(static_cast<std::size_t>(w));
    for (int y = 0; y < h; ++y) {
        source->colour_row(y, 0, w, row.data());
        for (int x = 0; x < w; ++x) {
            const double z = doc.depth().at(x, y);
            const float a = row[std::size_t(x)].a;
            if (!std::isfinite(z)) {
                ++s.background;
                s.background_max = std::max(s.background_max, a);
                continue;
            }
            s.amount.push_back(a);
            s.measure.push_back(measure(world_position(doc.input().camera, x, y, z)));
        }
    }
    return s;
}

double height(const glm::dvec3& p) {
    return p.z; // the samples are Z-up
}

/// Over every pair of pixels, a larger measure never has a smaller amount (`rising`) or a
/// larger one (falling), beyond float rounding (`slack` of the measure, relative).
void expect_monotone(const Samples& s, bool rising, double slack = 1e-5) {
    std::vector<std::size_t> order(s.amount.size());
    for (std::size_t i = 0; i < order.size(); ++i)
        order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return s.measure[a] < s.measure[b]; });
    ASSERT_GT(order.size(), 1000u);
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    std::size_t k = 0, violations = 0;
    for (std::size_t j : order) {
        const double m = s.measure[j];
        while (s.measure[order[k]] < m - slack * std::max(1.0, std::abs(m))) {
            lo = std::min(lo, s.amount[order[k]]);
            hi = std::max(hi, s.amount[order[k]]);
            ++k;
        }
        if (k > 0)
            violations += rising ? (s.amount[j] + 1e-6f < hi) : (s.amount[j] > lo + 1e-6f);
    }
    EXPECT_EQ(violations, 0u);
    const auto [mn, mx] = std::minmax_element(s.amount.begin(), s.amount.end());
    EXPECT_GT(*mx - *mn, 0.3f) << "the amount hardly varies";
}

} // namespace

TEST(HeightGrade, IsMonotoneInWorldHeightAndLinearBetweenLowAndHigh) {
    auto doc = test::sample_document("city", 320, 200);
    const double low = 5, high = 35;
    const effects::EffectParams linear{
        {"low", low}, {"high", high}, {"curve", std::string("linear")}};
    const Samples s = sample(*doc, "height_grade", linear, height);
    expect_monotone(s, true);
    for (std::size_t i = 0; i < s.amount.size(); ++i)
        ASSERT_NEAR(s.amount[i], std::clamp((s.measure[i] - low) / (high - low), 0.0, 1.0), 1e-4);
    EXPECT_EQ(s.background_max, 0.0f);
    effects::EffectParams fading = linear;
    fading.set("direction", std::string("fading"));
    fading.set("curve", std::string("smooth"));
    expect_monotone(sample(*doc, "height_grade", fading, height), false);
}

TEST(HeightGrade, FollowsTheScenesUpAxis) {
    // The same scene stated Y-up: the grade now follows world y.
    auto doc = test::sample_document("city", 160, 100);
    EPix y_up = doc->input();
    y_up.units.up_axis = 'Y';
    Document turned(y_up);
    const Samples s = sample(turned, "height_grade",
                             {{"low", -60.0}, {"high", 200.0}, {"curve", std::string("linear")}},
                             [](const glm::dvec3& p) { return p.y; });
    expect_monotone(s, true);
}

TEST(HeightGrade, StrengthZeroChangesNothingAndBadHeightsAreRefused) {
    auto doc = test::sample_document("city", 160, 100);
    const Plane<Rgba> before = doc->canvas();
    doc->apply(test::effect_fill("height_grade", {{"strength", 0.0}}, {1, 0.4f, 0.1f}));
    EXPECT_TRUE(doc->canvas() == before);
    EXPECT_THROW(test::make_source(*doc, "height_grade", {{"low", 10.0}, {"high", 10.0}}),
                 ParameterError);
}

TEST(Mist, LayerDecreasesWithHeightFromFullAtTheGround) {
    auto doc = test::sample_document("city", 320, 200);
    const double ground = 0.5, thickness = 6;
    const Samples s = sample(*doc, "mist",
                             {{"model", std::string("layer")},
                              {"ground", ground},
                              {"height", thickness},
                              {"strength", 1.0}},
                             height);
    expect_monotone(s, false);
    for (std::size_t i = 0; i < s.amount.size(); ++i)
        ASSERT_NEAR(s.amount[i], std::exp(-std::max(s.measure[i] - ground, 0.0) / thickness), 1e-4);
}

TEST(Mist, AlongTheRayMatchesANumericalIntegralAndThickensAsTheGroundRises) {
    auto doc = test::sample_document("city", 160, 100);
    const Camera& camera = doc->input().camera;
    const double ground = 1, thickness = 4, density = 0.05;
    auto source = test::make_source(
        *doc, "mist", {{"ground", ground}, {"height", thickness}, {"density", density}});
    auto higher = test::make_source(
        *doc, "mist", {{"ground", ground + 3}, {"height", thickness}, {"density", density}});
    std::vector<Rgba> row(160), row_higher(160);
    int checked = 0;
    for (int y = 0; y < 100; y += 3) {
        source->colour_row(y, 0, 160, row.data());
        higher->colour_row(y, 0, 160, row_higher.data());
        for (int x = 0; x < 160; x += 3) {
            ASSERT_GE(row_higher[std::size_t(x)].a + 1e-6f, row[std::size_t(x)].a);
            const double z = doc->depth().at(x, y);
            if (!std::isfinite(z))
                continue;
            // Midpoint rule along the segment from the eye to the surface.
            const glm::dvec3 eye = camera.eye(), p = world_position(camera, x, y, z);
            const int steps = 4000;
            double optical = 0;
            for (int i = 0; i < steps; ++i) {
                const double h = glm::mix(eye, p, (i + 0.5) / steps).z;
                optical += std::exp(-std::max(h - ground, 0.0) / thickness);
            }
            optical *= density * glm::length(p - eye) / steps;
            ASSERT_NEAR(row[std::size_t(x)].a, 1 - std::exp(-optical), 2e-4) << x << "," << y;
            ++checked;
        }
    }
    EXPECT_GT(checked, 500);
}

TEST(Mist, StrengthZeroChangesNothing) {
    auto doc = test::sample_document("city", 160, 100);
    const Plane<Rgba> before = doc->canvas();
    doc->apply(test::effect_fill("mist", {{"strength", 0.0}}));
    doc->apply(test::effect_fill("mist", {{"strength", 0.0}, {"model", std::string("layer")}}));
    EXPECT_TRUE(doc->canvas() == before);
}

TEST(Halo, FallsWithTheDistanceFromItsCentreAndIsZeroBeyondTheRadius) {
    auto doc = test::sample_document("city", 320, 200);
    const Camera& camera = doc->input().camera;
    const glm::dvec3 centre = world_position(camera, 160, 160, doc->depth().at(160, 160));
    const double radius = 30;
    for (const char* falloff : {"linear", "smooth", "quadratic"}) {
        const Samples s =
            sample(*doc, "halo",
                   {{"centre", centre}, {"radius", radius}, {"falloff", std::string(falloff)}},
                   [&](const glm::dvec3& p) { return glm::length(p - centre); });
        expect_monotone(s, false, 1e-4);
        for (std::size_t i = 0; i < s.amount.size(); ++i) {
            if (s.measure[i] > radius * (1 + 1e-5)) {
                ASSERT_EQ(s.amount[i], 0.0f) << falloff;
            }
            if (std::string(falloff) == "linear") {
                ASSERT_NEAR(s.amount[i], std::max(1 - s.measure[i] / radius, 0.0), 1e-4);
            }
        }
        EXPECT_EQ(s.background_max, 0.0f);
    }
    auto source = test::make_source(*doc, "halo", {{"centre", centre}, {"strength", 0.6}});
    std::vector<Rgba> row(320);
    source->colour_row(160, 0, 320, row.data());
    EXPECT_NEAR(row[160].a, 0.6f, 1e-3f); // full strength at the picked point
    const Plane<Rgba> before = doc->canvas();
    doc->apply(test::effect_fill("halo", {{"centre", centre}, {"strength", 0.0}}));
    EXPECT_TRUE(doc->canvas() == before);
}

TEST(HeightGrade, MatchesGolden) {
    auto doc = test::sample_document("city", 160, 100);
    doc->apply(test::effect_fill("height_grade", {{"low", 6.0}, {"high", 40.0}, {"strength", 0.8}},
                                 {1, 0.45f, 0.12f}, paint::PaintMode::Multiply));
    test::expect_matches_golden(doc->canvas(), "effects/height_grade");
}

TEST(Mist, MatchesGolden) {
    auto doc = test::sample_document("city", 160, 100);
    doc->apply(test::effect_fill("mist", {{"height", 5.0}, {"density", 0.03}, {"strength", 0.9}},
                                 {0.85f, 0.88f, 0.92f}));
    test::expect_matches_golden(doc->canvas(), "effects/mist");
}

TEST(Halo, MatchesGolden) {
    auto doc = test::sample_document("city", 160, 100);
    const Camera& camera = doc->input().camera;
    const glm::dvec3 centre = world_position(camera, 82, 75, doc->depth().at(82, 75));
    doc->apply(test::effect_fill("halo", {{"centre", centre}, {"radius", 25.0}}, {1, 0.75f, 0.35f},
                                 paint::PaintMode::Lighten));
    test::expect_matches_golden(doc->canvas(), "effects/halo");
}
