// Glow: graded by 3D distance from its source point, full there and nothing beyond the radius.
#include "effect_test_support.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

using namespace capriccio;

TEST(GlowEffect, IsMonotoneInDistanceAndZeroBeyondTheRadius) {
    auto doc = test::sample_document("courtyard", 200, 120);
    const Camera& camera = doc->input().camera;
    const glm::dvec3 source = camera.pixel_centre_world(100, 90, doc->depth().at(100, 90));
    const double radius = 8.0;
    auto glow = test::make_source(*doc, "glow", {{"source", source}, {"radius", radius}},
                                  {1.0f, 0.6f, 0.2f});
    std::vector<std::pair<double, float>> by_distance;
    std::vector<Rgba> row(200);
    for (int y = 0; y < 120; ++y) {
        glow->colour_row(y, 0, 200, row.data());
        for (int x = 0; x < 200; ++x) {
            EXPECT_EQ(row[std::size_t(x)].r, 1.0f);
            const double d = doc->depth().at(x, y);
            const float a = row[std::size_t(x)].a;
            if (!std::isfinite(d)) {
                EXPECT_EQ(a, 0.0f);
                continue;
            }
            const double r = glm::length(camera.pixel_centre_world(x, y, d) - source);
            by_distance.emplace_back(r, a);
            if (r >= radius) {
                EXPECT_EQ(a, 0.0f) << x << "," << y;
            }
        }
    }
    std::sort(by_distance.begin(), by_distance.end());
    std::size_t inside = 0;
    for (std::size_t i = 1; i < by_distance.size(); ++i) {
        // Float positions: equal distances may differ by rounding.
        EXPECT_LE(by_distance[i].second, by_distance[i - 1].second + 1e-4f);
        inside += by_distance[i].first < radius;
    }
    EXPECT_GT(inside, 500u);
    EXPECT_GT(by_distance.front().second, 0.95f); // the source itself glows fully
}

TEST(GlowEffect, FalloffExponentShapesTheFade) {
    auto doc = test::sample_document("boxes", 120, 80);
    const Camera& camera = doc->input().camera;
    const glm::dvec3 source = camera.pixel_centre_world(60, 60, doc->depth().at(60, 60));
    auto linear =
        test::make_source(*doc, "glow", {{"source", source}, {"radius", 10.0}, {"falloff", 1.0}});
    auto steep =
        test::make_source(*doc, "glow", {{"source", source}, {"radius", 10.0}, {"falloff", 3.0}});
    std::vector<Rgba> a(120), b(120);
    linear->colour_row(50, 0, 120, a.data());
    steep->colour_row(50, 0, 120, b.data());
    for (int x = 0; x < 120; ++x) {
        const double d = doc->depth().at(x, 50);
        if (!std::isfinite(d))
            continue;
        const double r = glm::length(camera.pixel_centre_world(x, 50, d) - source);
        const double t = std::max(0.0, 1.0 - r / 10.0);
        EXPECT_NEAR(a[std::size_t(x)].a, t, 1e-4);
        EXPECT_NEAR(b[std::size_t(x)].a, t * t * t, 1e-4);
    }
}

TEST(GlowEffect, StrengthZeroChangesNothing) {
    auto doc = test::sample_document("city", 96, 64);
    const Plane<Rgba> before = doc->canvas();
    doc->apply(test::effect_fill("glow", {{"strength", 0.0}}, {1, 1, 0}, paint::PaintMode::Screen));
    EXPECT_TRUE(doc->canvas() == before);
}

TEST(GlowEffect, MatchesGolden) {
    auto doc = test::sample_document("city", 160, 100);
    const Camera& camera = doc->input().camera;
    const glm::dvec3 source = camera.pixel_centre_world(80, 75, doc->depth().at(80, 75));
    doc->apply(test::effect_fill("glow", {{"source", source}, {"radius", 25.0}},
                                 {1.0f, 0.65f, 0.25f}, paint::PaintMode::Screen));
    test::expect_matches_golden(doc->canvas(), "effects/glow");
}
