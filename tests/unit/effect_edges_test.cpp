// Edges: silhouettes of the Blender courtyard are drawn, its shadow boundaries (strong changes
// of colour where depth and normal are continuous) never; lines thin and fade with distance.
#include "capriccio/geometry/geometry.h"
#include "effect_test_support.h"
#include "test_support.h"

#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

using namespace capriccio;

namespace {

Plane<float> ink_of(const Document& doc, const effects::EffectParams& params) {
    auto source = test::make_source(doc, "edges", params);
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

/// Luminance of the input, averaged over 5 × 5 pixels (Blender's render is noisy).
Plane<float> smooth_luminance(const EPix& e) {
    Plane<float> l(e.width(), e.height());
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            double s = 0;
            int n = 0;
            for (int j = std::max(0, y - 2); j <= std::min(e.height() - 1, y + 2); ++j)
                for (int i = std::max(0, x - 2); i <= std::min(e.width() - 1, x + 2); ++i) {
                    const Rgba c = e.colour.at(i, j);
                    s += 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
                    ++n;
                }
            l.at(x, y) = float(s / n);
        }
    return l;
}

} // namespace

TEST(EdgesEffect, MarksTheCourtyardSilhouettesAndNoneOfItsShadows) {
    CAPRICCIO_REQUIRE_DATA("blender/court_persp.exr");
    Document doc(load_epix(data_root / "blender/court_persp.exr"));
    attach_geometry(doc);
    const Geometry& g = *doc.geometry();
    const Plane<float>& depth = doc.depth();
    const Plane<float> ink = ink_of(doc, {{"depth_fade", 0.0}, {"width", 2.0}});
    const int w = depth.width(), h = depth.height();

    // Silhouettes straight from the depth: the nearer pixel of a jump of more than 10%.
    std::size_t silhouettes = 0, drawn = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x + 1 < w; ++x) {
            const float a = depth.at(x, y), b = depth.at(x + 1, y);
            const float nearer = std::min(a, b), farther = std::max(a, b);
            if (!std::isfinite(nearer) || !(farther > 1.1f * nearer))
                continue;
            ++silhouettes;
            drawn += ink.at(a < b ? x : x + 1, y) > 0.5f;
        }
    ASSERT_GT(silhouettes, 300u);
    EXPECT_GT(double(drawn), 0.97 * double(silhouettes));

    // Shadow boundaries: the smoothed luminance changes by a third or more across 3 pixels,
    // while nothing in the geometry changes within 4 pixels (no silhouette, crease or material
    // edge, and the normal stays within 2°).
    const Plane<float> lum = smooth_luminance(doc.input());
    auto quiet = [&](int x, int y) {
        const glm::vec3 n0 = g.normal.at(x, y);
        if (n0 == glm::vec3(0.0f))
            return false;
        for (int j = std::max(0, y - 4); j <= std::min(h - 1, y + 4); ++j)
            for (int i = std::max(0, x - 4); i <= std::min(w - 1, x + 4); ++i)
                if (g.silhouette.at(i, j) || g.crease.at(i, j) > 20 || g.material_edge.at(i, j) ||
                    glm::dot(g.normal.at(i, j), n0) < 0.9994f)
                    return false;
        return true;
    };
    std::size_t shadow_edges = 0, inked = 0;
    for (int y = 4; y < h - 4; ++y)
        for (int x = 4; x < w - 4; ++x) {
            const float l = lum.at(x, y);
            const float r = std::max({lum.at(x + 3, y) / l, l / lum.at(x + 3, y),
                                      lum.at(x, y + 3) / l, l / lum.at(x, y + 3)});
            if (!(r > 1.33f) || !quiet(x, y))
                continue;
            ++shadow_edges;
            inked += ink.at(x, y) > 0.0f;
        }
    ASSERT_GT(shadow_edges, 100u) << "the courtyard's shadows were not found";
    EXPECT_EQ(inked, 0u) << "of " << shadow_edges << " shadow boundary pixels";
}

TEST(EdgesEffect, SilhouettesAreHeavierThanCreasesAndLinesFadeWithDistance) {
    auto doc = test::sample_document("courtyard", 320, 200);
    const Geometry& g = *doc->geometry();
    const Plane<float> ink = ink_of(*doc, {{"depth_fade", 0.0}, {"crease", 0.5}});
    double sil = 0, crease = 0;
    std::size_t ns = 0, nc = 0;
    for (int y = 0; y < 200; ++y)
        for (int x = 0; x < 320; ++x) {
            if (g.silhouette.at(x, y) >= 200)
                sil += ink.at(x, y), ++ns;
            else if (g.crease.at(x, y) >= 200 && g.silhouette.at(x, y) == 0)
                crease += ink.at(x, y), ++nc;
        }
    ASSERT_GT(ns, 100u);
    ASSERT_GT(nc, 50u);
    EXPECT_GT(sil / double(ns), 0.95);
    EXPECT_NEAR(crease / double(nc), 0.5, 0.1);
    // No creases at all with crease 0; with depth fade the far lines are lighter.
    const Plane<float> no_crease = ink_of(*doc, {{"crease", 0.0}, {"depth_fade", 0.0}});
    const Plane<float> faded = ink_of(*doc, {{"depth_fade", 1.5}});
    double far_plain = 0, far_faded = 0;
    const double ref = g.options.reference_depth;
    for (int y = 0; y < 200; ++y)
        for (int x = 0; x < 320; ++x) {
            const float d = doc->depth().at(x, y);
            if (g.silhouette.at(x, y) >= 200 && std::isfinite(d) && d > 2 * ref) {
                far_plain += ink.at(x, y);
                far_faded += faded.at(x, y);
            }
            if (g.crease.at(x, y) >= 200 && g.silhouette.at(x, y) == 0) {
                bool near_silhouette = false;
                for (int j = std::max(0, y - 3); j <= std::min(199, y + 3); ++j)
                    for (int i = std::max(0, x - 3); i <= std::min(319, x + 3); ++i)
                        near_silhouette |= g.silhouette.at(i, j) > 0;
                if (!near_silhouette) {
                    EXPECT_EQ(no_crease.at(x, y), 0.0f) << x << "," << y;
                }
            }
        }
    ASSERT_GT(far_plain, 0.0);
    EXPECT_LT(far_faded, 0.6 * far_plain);
}

TEST(EdgesEffect, DarknessZeroChangesNothingAndWobbleMovesTheLines) {
    auto doc = test::sample_document("boxes", 160, 100);
    const Plane<Rgba> before = doc->canvas();
    doc->apply(test::effect_fill("edges", {{"darkness", 0.0}}, {0, 0, 0}));
    EXPECT_TRUE(doc->canvas() == before);
    const Plane<float> exact = ink_of(*doc, {});
    const Plane<float> wobbly = ink_of(*doc, {{"wobble", 3.0}, {"wobble_scale", 20.0}});
    double total_exact = 0, total_wobbly = 0, moved = 0;
    for (std::size_t i = 0; i < exact.size(); ++i) {
        total_exact += exact.data()[i];
        total_wobbly += wobbly.data()[i];
        moved += std::abs(exact.data()[i] - wobbly.data()[i]);
    }
    EXPECT_GT(moved, 0.3 * total_exact);                        // the lines are elsewhere...
    EXPECT_NEAR(total_wobbly, total_exact, 0.35 * total_exact); // ...but about as much ink
}

TEST(EdgesEffect, EveryEdgeByteAboveItsThresholdDrawsWhereverItLies) {
    // The effect skips runs of 8 pixels whose bytes are all below the thresholds by testing
    // them at once; one byte just over a threshold must still draw, in every place of its run
    // and in the last, short one (67 = 8 · 8 + 3), and one at the threshold must not.
    const int w = 67, h = 9;
    EPix e(Camera::look_at({0, 0, 0}, {0, 1, 0}, {0, 0, 1}, 40, w, h));
    e.depth = Plane<float>(w, h, 1.0f);
    Geometry g;
    g.normal = Plane<glm::vec3>(w, h, glm::vec3(0, -1, 0));
    g.options.reference_depth = 1.0;
    struct Kind {
        Plane<std::uint8_t> Geometry::*bytes;
        int threshold; // strength 0 at or below it
        double crease, materials;
    };
    for (const Kind& kind :
         {Kind{&Geometry::silhouette, 64, 0.0, 0.0}, Kind{&Geometry::crease, 40, 0.5, 0.0},
          Kind{&Geometry::material_edge, 127, 0.0, 1.0}})
        for (int x = 0; x < w; ++x)
            for (int value : {kind.threshold, kind.threshold + 1, 255}) {
                g.silhouette = g.crease = g.material_edge = Plane<std::uint8_t>(w, h, 0);
                (g.*kind.bytes).at(x, 4) = std::uint8_t(value);
                const effects::EffectContext context{.input = e,
                                                     .canvas = e.colour,
                                                     .depth = e.depth,
                                                     .material = e.material,
                                                     .geometry = &g};
                auto source = effects::make_effect(
                    "edges", context, {{"crease", kind.crease}, {"materials", kind.materials}});
                std::vector<Rgba> row(std::size_t{w});
                source->colour_row(4, 0, w, row.data());
                if (value > kind.threshold) {
                    ASSERT_GT(row[std::size_t(x)].a, 0.0f) << value << " at " << x;
                } else {
                    ASSERT_EQ(row[std::size_t(x)].a, 0.0f) << value << " at " << x;
                }
            }
}

TEST(EdgesEffect, MatchesGolden) {
    auto doc = test::sample_document("city", 160, 100);
    doc->apply(test::effect_fill("edges", {{"width", 1.5}}, {0.05f, 0.04f, 0.03f}));
    test::expect_matches_golden(doc->canvas(), "effects/edges");
}
