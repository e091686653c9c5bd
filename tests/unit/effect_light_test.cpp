// Light: Lambert's cosine on the planes of the boxes sample, and shadows traced through the
// z-buffer that fall on the side of a box away from the sun.
#include "capriccio/geometry/geometry.h"
#include "effect_test_support.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>

using namespace capriccio;

namespace {

/// The sun direction the effect documents: azimuth counter-clockwise from +X, Z up.
glm::dvec3 sun(double azimuth_deg, double elevation_deg) {
    const double az = azimuth_deg * std::numbers::pi / 180,
                 el = elevation_deg * std::numbers::pi / 180;
    return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

/// The effect's `a` over the whole image.
Plane<float> light_of(const Document& doc, const effects::EffectParams& params) {
    auto source = test::make_source(doc, "light", params);
    const int w = doc.canvas().width(), h = doc.canvas().height();
    Plane<float> a(w, h);
    std::vector<Rgba> row(static_cast<std::size_t>(w));
    for (int y = 0; y < h; ++y) {
        source->colour_row(y, 0, w, row.data());
        for (int x = 0; x < w; ++x)
            a.at(x, y) = row[std::size_t(x)].a;
    }
    return a;
}

/// The box face's exact normal: the plane normal snapped to the nearest axis.
glm::dvec3 axis_normal(const glm::dvec3& n) {
    glm::dvec3 a(0.0);
    int k = 0;
    for (int i = 1; i < 3; ++i)
        if (std::abs(n[i]) > std::abs(n[k]))
            k = i;
    a[k] = n[k] > 0 ? 1.0 : -1.0;
    return a;
}

} // namespace

TEST(LightEffect, FollowsLambertOnTheBoxesPlanes) {
    auto doc = test::sample_document("boxes", 240, 160);
    const Geometry& g = *doc->geometry();
    for (const auto& [azimuth, elevation] : {std::pair{200.0, 35.0}, std::pair{-60.0, 60.0}}) {
        const Plane<float> a =
            light_of(*doc, {{"azimuth", azimuth}, {"elevation", elevation}, {"shadows", false}});
        const glm::dvec3 l = sun(azimuth, elevation);
        std::size_t checked = 0, within = 0;
        for (int y = 0; y < 160; ++y)
            for (int x = 0; x < 240; ++x) {
                const std::uint32_t id = g.plane_id.at(x, y);
                if (id == 0 || g.silhouette.at(x, y) || g.crease.at(x, y))
                    continue;
                const double expected =
                    std::max(0.0, glm::dot(axis_normal(g.planes[id].normal), l));
                ++checked;
                within += std::abs(a.at(x, y) - expected) < 0.02;
            }
        EXPECT_GT(checked, 10000u);
        EXPECT_GT(double(within), 0.99 * double(checked)) << azimuth;
    }
}

TEST(LightEffect, AFaceTurnedTowardsTheSunIsLitMore) {
    auto doc = test::sample_document("boxes", 240, 160);
    const Geometry& g = *doc->geometry();
    // Sun low in the south: faces looking −Y are lit more than the roofs, +X faces barely.
    const Plane<float> a =
        light_of(*doc, {{"azimuth", 270.0}, {"elevation", 20.0}, {"shadows", false}});
    double south = 0, up = 0, east = 0;
    std::size_t ns = 0, nu = 0, ne = 0;
    for (int y = 0; y < 160; ++y)
        for (int x = 0; x < 240; ++x) {
            const glm::vec3 n = g.normal.at(x, y);
            if (n.y < -0.95f) {
                south += a.at(x, y), ++ns;
            } else if (n.z > 0.95f) {
                up += a.at(x, y), ++nu;
            } else if (n.x > 0.95f) {
                east += a.at(x, y), ++ne;
            }
        }
    ASSERT_GT(ns, 100u);
    ASSERT_GT(nu, 100u);
    ASSERT_GT(ne, 100u);
    EXPECT_GT(south / double(ns), up / double(nu) + 0.4);
    EXPECT_LT(east / double(ne), 0.05);
}

namespace {

struct Box {
    glm::dvec3 min, max;
    /// Whether the ray from `p` along `d` meets the box (slab test).
    bool hit(const glm::dvec3& p, const glm::dvec3& d) const {
        double t0 = 0, t1 = INFINITY;
        for (int k = 0; k < 3; ++k) {
            const double a = (min[k] - p[k]) / d[k], b = (max[k] - p[k]) / d[k];
            t0 = std::max(t0, std::min(a, b));
            t1 = std::min(t1, std::max(a, b));
        }
        return t0 <= t1;
    }
    /// The box grown by `m` on every side (shrunk when negative).
    Box grown(double m) const { return {min - glm::dvec3(m), max + glm::dvec3(m)}; }
    double gap(const glm::dvec3& p) const { // ground distance from the footprint
        const double dx = std::max({min.x - p.x, 0.0, p.x - max.x});
        const double dy = std::max({min.y - p.y, 0.0, p.y - max.y});
        return std::hypot(dx, dy);
    }
};

} // namespace

TEST(LightEffect, ABoxCastsItsShadowAwayFromTheSun) {
    auto doc = test::sample_document("boxes", 640, 400);
    const Camera& camera = doc->input().camera;
    // The block of the boxes sample, and boxes around the scene's other solids.
    const Box block{{-4.5, -1.5, 0}, {-1, 2, 3.2}};
    const Box others[] = {{{0.5, -2.5, 0}, {4.5, 1.5, 1.2}},   // plinth
                          {{1.4, -1.6, 1.2}, {3.6, 0.6, 3.4}}, // sphere
                          {{-2, 3.5, 0}, {0.5, 6, 6.2}},       // tall box
                          {{2.3, 3.6, 0}, {4.1, 5.4, 4}}};     // cylinder
    // Sun in the south-west: the ground south of the block faces it, the ground east of it
    // is on the side away from it.
    const glm::dvec3 l = sun(225.0, 25.0);
    const Plane<float> a = light_of(*doc, {{"azimuth", 225.0}, {"elevation", 25.0}});
    std::size_t shade = 0, shade_dark = 0, open = 0, open_lit = 0, towards = 0, towards_lit = 0;
    for (int y = 0; y < 400; ++y)
        for (int x = 0; x < 640; ++x) {
            const double d = doc->depth().at(x, y);
            if (!std::isfinite(d))
                continue;
            const glm::dvec3 p = camera.pixel_centre_world(x, y, d);
            if (std::abs(p.z) > 0.01 || block.gap(p) > 3.0 || block.gap(p) < 0.15)
                continue; // only the ground around the block, off its foot
            // Rays that graze a box (within 0.2) are left out: the shadow's edge is as sharp
            // as the z-buffer's pixels, no sharper.
            const bool by_block = block.grown(-0.2).hit(p, l);
            bool by_other = block.grown(0.2).hit(p, l) && !by_block;
            for (const Box& b : others)
                by_other |= b.grown(0.2).hit(p, l);
            const float v = a.at(x, y);
            if (by_block) {
                ++shade, shade_dark += v < 0.05f;
            } else if (!by_other) {
                ++open, open_lit += v > 0.3f;
                if (p.y < block.min.y) // the side towards the sun
                    ++towards, towards_lit += v > 0.3f;
            }
        }
    ASSERT_GT(shade, 50u);
    ASSERT_GT(towards, 50u);
    EXPECT_GT(double(shade_dark), 0.9 * double(shade));
    EXPECT_GT(double(open_lit), 0.97 * double(open));
    EXPECT_GT(double(towards_lit), 0.98 * double(towards));
    // Without shadows the whole ground is lit.
    const Plane<float> bare =
        light_of(*doc, {{"azimuth", 225.0}, {"elevation", 25.0}, {"shadows", false}});
    std::size_t lit = 0, ground = 0;
    for (int y = 0; y < 400; ++y)
        for (int x = 0; x < 640; ++x)
            if (doc->geometry()->normal.at(x, y).z > 0.99f)
                ++ground, lit += bare.at(x, y) > 0.3f;
    EXPECT_EQ(lit, ground);
}

TEST(LightEffect, PointLightFadesToNothingAtItsRange) {
    auto doc = test::sample_document("boxes", 160, 100);
    const glm::dvec3 lamp{0, 0, 4};
    const Plane<float> a = light_of(
        *doc,
        {{"kind", std::string("point")}, {"position", lamp}, {"range", 6.0}, {"shadows", false}});
    const Camera& camera = doc->input().camera;
    std::size_t beyond = 0, near_lit = 0;
    for (int y = 0; y < 100; ++y)
        for (int x = 0; x < 160; ++x) {
            const double d = doc->depth().at(x, y);
            if (!std::isfinite(d))
                continue;
            const double r = glm::length(camera.pixel_centre_world(x, y, d) - lamp);
            if (r >= 6.0) {
                ++beyond;
                EXPECT_EQ(a.at(x, y), 0.0f);
            } else if (r < 4.5 && doc->geometry()->normal.at(x, y).z > 0.99f) {
                near_lit += a.at(x, y) > 0.0f;
            }
        }
    EXPECT_GT(beyond, 100u);
    EXPECT_GT(near_lit, 20u);
}

TEST(LightEffect, AmbientAndIntensityScaleTheLight) {
    auto doc = test::sample_document("boxes", 96, 64);
    const Plane<float> none = light_of(*doc, {{"intensity", 0.0}});
    for (float v : none.pixels())
        ASSERT_EQ(v, 0.0f);
    const Plane<float> flat = light_of(*doc, {{"ambient", 1.0}, {"intensity", 0.5}});
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 96; ++x)
            if (std::isfinite(doc->depth().at(x, y))) {
                ASSERT_FLOAT_EQ(flat.at(x, y), 0.5f);
            }
}

TEST(LightEffect, MatchesGolden) {
    auto doc = test::sample_document("boxes", 160, 100);
    doc->apply(test::effect_fill("light", {{"azimuth", 150.0}, {"elevation", 40.0}},
                                 {1.0f, 0.85f, 0.55f}, paint::PaintMode::Screen));
    test::expect_matches_golden(doc->canvas(), "effects/light");
}
