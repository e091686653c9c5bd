// Solid textures: patterns of the world position of each pixel. Stacked planes keep their spacing
// in scene units and run on round corners; noise is deterministic, in range and centred on 0.5;
// wood and marble without their noise are their analytic rings and veins.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "capriccio/core/error.h"
#include "capriccio/geometry/geometry.h"
#include "capriccio/geometry/positions.h"
#include "effect_test_support.h"
#include "effects/noise.h"

using namespace capriccio;

namespace {

/// The effect scales of the whole image, row by row.
Plane<float> amounts(const Document& doc, const std::string& effect,
                     const effects::EffectParams& params) {
    const int w = doc.input().width(), h = doc.input().height();
    auto source = test::make_source(doc, effect, params);
    Plane<float> out(w, h, 0.0f);
    std::vector<Rgba> row(static_cast<std::size_t>(w));
    for (int y = 0; y < h; ++y) {
        source->colour_row(y, 0, w, row.data());
        for (int x = 0; x < w; ++x)
            out.at(x, y) = row[std::size_t(x)].a;
    }
    return out;
}

glm::dvec3 world(const Document& doc, int x, int y) {
    return world_position(doc.input().camera, x, y, doc.depth().at(x, y));
}

/// Scene units per pixel across the view at pixel (x, y): where a pattern of period p is
/// sharp (footprint below a quarter period), the effects do not fade it.
double footprint(const Document& doc, int x, int y) {
    return doc.depth().at(x, y) / doc.input().camera.intrinsics().fx;
}

} // namespace

TEST(StackedPlanes, LinesAreTheirSpacingApartInSceneUnitsAlongAWall) {
    auto doc = test::sample_document("city", 320, 200);
    const Geometry& g = *doc->geometry();
    // The column with the longest vertical run on one vertical wall.
    int best_x = -1, best_y0 = 0, best_len = 0;
    for (int x = 0; x < 320; ++x)
        for (int y = 0; y < 200;) {
            const std::uint32_t id = g.plane_id.at(x, y);
            int y1 = y;
            while (y1 < 200 && g.plane_id.at(x, y1) == id)
                ++y1;
            if (id != 0 && std::abs(g.planes[id].normal.z) < 0.02 && y1 - y > best_len)
                best_x = x, best_y0 = y, best_len = y1 - y;
            y = y1;
        }
    ASSERT_GT(best_len, 80) << "no wall found";
    const double spacing = 1.7;
    const Plane<float> a =
        amounts(*doc, "stacked_planes", {{"spacing", spacing}, {"thickness", 0.3}});
    // Each line's centre: its pixels' world heights weighted by the effect scale.
    std::vector<double> centres;
    double sum = 0, weight = 0;
    for (int y = best_y0 + 1; y < best_y0 + best_len - 1; ++y) {
        const float v = a.at(best_x, y);
        if (v > 0) {
            sum += v * world(*doc, best_x, y).z;
            weight += v;
        } else if (weight > 0) {
            centres.push_back(sum / weight);
            sum = weight = 0;
        }
    }
    ASSERT_GE(centres.size(), 4u);
    for (std::size_t i = 2; i < centres.size(); ++i) // the first run may be cut by the wall's end
        EXPECT_NEAR(std::abs(centres[i] - centres[i - 1]), spacing, 0.02 * spacing) << i;
}

TEST(StackedPlanes, AreTheSame3DPatternOnBothFacesOfEveryCorner) {
    auto doc = test::sample_document("boxes", 320, 200);
    const Geometry& g = *doc->geometry();
    const double spacing = 1.0, thickness = 0.5;
    const glm::dvec3 normal = glm::normalize(glm::dvec3(1, 1, 0));
    const Plane<float> a = amounts(*doc, "stacked_planes",
                                   {{"axis", std::string("direction")},
                                    {"direction", glm::dvec3(1, 1, 0)},
                                    {"spacing", spacing},
                                    {"thickness", thickness},
                                    {"offset", 0.1}});
    auto phase = [&](int x, int y) {
        return (glm::dot(world(*doc, x, y), normal) - 0.1) / spacing;
    };
    std::size_t checked = 0, at_corners = 0, lines_across = 0;
    for (int y = 0; y < 199; ++y)
        for (int x = 0; x < 319; ++x) {
            if (!std::isfinite(doc->depth().at(x, y)) ||
                !std::isfinite(doc->depth().at(x + 1, y)) ||
                !std::isfinite(doc->depth().at(x, y + 1)) || g.silhouette.at(x, y) > 0)
                continue;
            // The analytic pattern, where the pixel is clearly inside or outside a line.
            const double p = phase(x, y);
            const double w = std::max(std::abs(phase(x + 1, y) - p), std::abs(phase(x, y + 1) - p));
            const double q = p + thickness / 2, f = q - std::floor(q);
            const double edge = std::min({f, std::abs(f - thickness), 1 - f});
            if (edge < 1.5 * w + 1e-3)
                continue;
            ASSERT_NEAR(a.at(x, y), f < thickness ? 1.0 : 0.0, 1e-3) << x << "," << y;
            ++checked;
            if (g.crease.at(x, y) > 0) {
                ++at_corners;
                // The pixels across the corner: a line here is a line there too.
                for (const auto& [x2, y2] : {std::pair{x + 1, y}, std::pair{x, y + 1}})
                    if (g.plane_id.at(x2, y2) != g.plane_id.at(x, y) && f < thickness &&
                        a.at(x2, y2) > 0.9f)
                        ++lines_across;
            }
        }
    EXPECT_GT(checked, 20000u);
    EXPECT_GT(at_corners, 50u);
    EXPECT_GT(lines_across, 10u);
}

TEST(StackedPlanes, ToneThinsTheLinesWhereTheInputIsLightAndStrengthZeroChangesNothing) {
    auto doc = test::sample_document("city", 160, 100);
    const Plane<float> plain = amounts(*doc, "stacked_planes", {{"spacing", 2.0}});
    const Plane<float> toned = amounts(*doc, "stacked_planes", {{"spacing", 2.0}, {"tone", 1.0}});
    double sum_plain = 0, sum_toned = 0;
    for (int y = 0; y < 100; ++y)
        for (int x = 0; x < 160; ++x) {
            ASSERT_LE(toned.at(x, y), plain.at(x, y) + 1e-5f);
            sum_plain += plain.at(x, y), sum_toned += toned.at(x, y);
        }
    EXPECT_LT(sum_toned, 0.8 * sum_plain);
    const Plane<Rgba> before = doc->canvas();
    doc->apply(test::effect_fill("stacked_planes", {{"strength", 0.0}}, {0, 0, 0}));
    EXPECT_TRUE(doc->canvas() == before);
    EXPECT_THROW(
        test::make_source(*doc, "stacked_planes",
                          {{"axis", std::string("direction")}, {"direction", glm::dvec3(0, 0, 0)}}),
        ParameterError);
}

TEST(NoiseTexture, IsDeterministicInRangeCentredAndTheNoiseOfTheWorldPoint) {
    auto doc = test::sample_document("city", 160, 100);
    const effects::EffectParams params{
        {"kind", std::string("noise")}, {"scale", 4.0}, {"contrast", 1.0}, {"seed", 9.0}};
    const Plane<float> a = amounts(*doc, "noise", params);
    EXPECT_TRUE(a == amounts(*doc, "noise", params));
    effects::EffectParams other = params;
    other.set("seed", 10.0);
    EXPECT_FALSE(a == amounts(*doc, "noise", other));
    const effects::GradientNoise noise(9);
    double sum = 0;
    std::size_t surface = 0, sharp = 0;
    for (int y = 0; y < 100; ++y)
        for (int x = 0; x < 160; ++x) {
            const float v = a.at(x, y);
            ASSERT_GE(v, 0.0f);
            ASSERT_LE(v, 1.0f);
            if (!std::isfinite(doc->depth().at(x, y))) {
                ASSERT_EQ(v, 0.0f);
                continue;
            }
            sum += v, ++surface;
            if (footprint(*doc, x, y) < 0.2 * 4.0) {
                const glm::vec3 p(world(*doc, x, y) / 4.0);
                ASSERT_NEAR(v, noise.unit_noise(p.x, p.y, p.z), 2e-3) << x << "," << y;
                ++sharp;
            }
        }
    EXPECT_NEAR(sum / double(surface), 0.5, 0.06);
    EXPECT_GT(sharp, 5000u);
    // Fractal noise is centred too; turbulence and contrast stay in range.
    const Plane<float> f = amounts(*doc, "noise", {{"contrast", 1.0}});
    double fsum = 0;
    for (int y = 0; y < 100; ++y)
        for (int x = 0; x < 160; ++x)
            fsum += std::isfinite(doc->depth().at(x, y)) ? f.at(x, y) : 0.0f;
    EXPECT_NEAR(fsum / double(surface), 0.5, 0.06);
    // (Kept in a variable: a range-for over a temporary's pixels() would read freed memory.)
    const Plane<float> turbulence =
        amounts(*doc, "noise", {{"kind", std::string("turbulence")}, {"contrast", 4.0}});
    for (float v : turbulence.pixels())
        ASSERT_TRUE(v >= 0.0f && v <= 1.0f);
}

TEST(NoiseTexture, ToneScalesByTheInputsLightness) {
    auto doc = test::sample_document("city", 160, 100);
    const Plane<float> plain = amounts(*doc, "noise", {});
    const Plane<float> toned = amounts(*doc, "noise", {{"tone", 1.0}});
    for (int y = 0; y < 100; ++y)
        for (int x = 0; x < 160; ++x) {
            const Rgba in = doc->input().colour.at(x, y);
            const float lum =
                in.a > 0 ? (0.2126f * in.r + 0.7152f * in.g + 0.0722f * in.b) / in.a : 0;
            const float l = std::sqrt(std::clamp(lum, 0.0f, 1.0f));
            ASSERT_NEAR(toned.at(x, y), plain.at(x, y) * (1 - l), 1e-5f);
        }
    const Plane<Rgba> before = doc->canvas();
    doc->apply(test::effect_fill("noise", {{"strength", 0.0}}));
    EXPECT_TRUE(doc->canvas() == before);
}

TEST(Wood, WithoutWobbleIsRingsOfTheDistanceFromTheAxis) {
    auto doc = test::sample_document("city", 160, 100);
    const double spacing = 3, sharpness = 2;
    const glm::dvec3 centre(5, 20, 0);
    const Plane<float> a = amounts(*doc, "wood",
                                   {{"axis", std::string("up")},
                                    {"centre", centre},
                                    {"spacing", spacing},
                                    {"wobble", 0.0},
                                    {"sharpness", sharpness}});
    std::size_t sharp = 0;
    for (int y = 0; y < 100; ++y)
        for (int x = 0; x < 160; ++x) {
            if (!std::isfinite(doc->depth().at(x, y)) || footprint(*doc, x, y) > 0.2 * spacing)
                continue;
            const glm::dvec3 p = world(*doc, x, y) - centre;
            const double r = std::hypot(p.x, p.y);
            const double ring = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * r / spacing);
            ASSERT_NEAR(a.at(x, y), std::pow(ring, sharpness), 2e-3) << x << "," << y;
            ++sharp;
        }
    EXPECT_GT(sharp, 5000u);
}

TEST(Marble, WithoutTurbulenceIsVeinsAlongItsAxis) {
    auto doc = test::sample_document("city", 160, 100);
    const double spacing = 4, sharpness = 3;
    const glm::dvec3 axis = glm::normalize(glm::dvec3(1, 0.4, 0.7));
    const Plane<float> a = amounts(
        *doc, "marble", {{"spacing", spacing}, {"turbulence", 0.0}, {"sharpness", sharpness}});
    std::size_t sharp = 0;
    for (int y = 0; y < 100; ++y)
        for (int x = 0; x < 160; ++x) {
            if (!std::isfinite(doc->depth().at(x, y)) || footprint(*doc, x, y) > 0.2 * spacing)
                continue;
            const double s =
                std::sin(std::numbers::pi * glm::dot(world(*doc, x, y), axis) / spacing);
            ASSERT_NEAR(a.at(x, y), std::pow(1 - std::abs(s), sharpness), 2e-3) << x << "," << y;
            ++sharp;
        }
    EXPECT_GT(sharp, 5000u);
}

TEST(SolidTextures, FadeToTheirMeanWhereFinerThanAPixel) {
    // A far wall with rings far finer than a pixel gets an even tone, not moiré: neighbouring
    // pixels differ little.
    auto doc = test::sample_document("city", 160, 100);
    for (const char* effect : {"wood", "marble", "stacked_planes"}) {
        const Plane<float> a = amounts(*doc, effect, {{"spacing", 0.01}});
        double diff = 0;
        std::size_t n = 0;
        for (int y = 0; y < 100; ++y)
            for (int x = 0; x + 1 < 160; ++x)
                if (std::isfinite(doc->depth().at(x, y)) &&
                    std::isfinite(doc->depth().at(x + 1, y)) &&
                    doc->geometry()->silhouette.at(x, y) == 0) {
                    diff += std::abs(a.at(x, y) - a.at(x + 1, y));
                    ++n;
                }
        EXPECT_LT(diff / double(n), 0.03) << effect;
    }
}

TEST(SolidTextures, MatchGolden) {
    struct Case {
        const char* effect;
        effects::EffectParams params;
        Rgb colour;
        paint::PaintMode mode;
    };
    const Case cases[] = {
        {"stacked_planes",
         {{"spacing", 0.8}, {"thickness", 0.18}, {"offset", 0.4}, {"strength", 0.8}},
         {0.12f, 0.1f, 0.1f},
         paint::PaintMode::Ink},
        {"noise",
         {{"scale", 4.0}, {"contrast", 2.2}, {"strength", 0.7}},
         {0.25f, 0.2f, 0.15f},
         paint::PaintMode::Multiply},
        {"wood",
         {{"axis", std::string("direction")},
          {"direction", glm::dvec3(1, 0.3, 0.2)},
          {"spacing", 1.2},
          {"wobble", 1.5},
          {"grain", 8.0},
          {"strength", 0.6}},
         {0.35f, 0.18f, 0.06f},
         paint::PaintMode::Multiply},
        {"marble",
         {{"spacing", 3.0}, {"turbulence", 3.0}, {"scale", 4.0}, {"strength", 0.75}},
         {0.3f, 0.32f, 0.38f},
         paint::PaintMode::Multiply},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.effect);
        auto doc = test::sample_document("city", 160, 100);
        doc->apply(test::effect_fill(c.effect, c.params, c.colour, c.mode));
        test::expect_matches_golden(doc->canvas(), std::string("effects/") + c.effect, 0.5, 0.004);
    }
}
