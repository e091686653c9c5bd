// Automatic marks: precise marks keep to the plane under their middle, loose ones cross it;
// each mark has the picture's colour at its middle; the layer depends only on the seed.
#include <vector>

#include "capriccio/core/error.h"
#include "capriccio/geometry/geometry.h"
#include "effect_test_support.h"
#include "effects/effect_support.h"
#include "effects/marks.h"

using namespace capriccio;
using namespace capriccio::effects;

namespace {

/// The effect's colour and `a` over the whole document.
Plane<Rgba> marks_layer(const Document& doc, const EffectParams& params, std::uint64_t seed = 0,
                        int threads = 1) {
    const EffectContext context{.input = doc.input(),
                                .canvas = doc.canvas(),
                                .depth = doc.depth(),
                                .material = doc.material(),
                                .geometry = doc.geometry(),
                                .colour = {0.1f, 0.2f, 0.3f},
                                .seed = seed,
                                .threads = threads};
    auto source = make_effect("marks", context, params);
    const int w = doc.input().width(), h = doc.input().height();
    Plane<Rgba> layer(w, h);
    for (int y = 0; y < h; ++y)
        source->colour_row(y, 0, w, layer.row(y).data());
    return layer;
}

/// Long wobbling marks, so that many reach across a plane's edge.
const MarkStyle kLong{.length = 24,
                      .direction = 30,
                      .spread = 40,
                      .straightness = 0.5f,
                      .width = 2.5f,
                      .grain = 0.3f,
                      .density = 6};

} // namespace

TEST(MarksEffect, PreciseMarksNeverLeaveThePlaneUnderTheirMiddleAndLooseOnesDo) {
    auto doc = test::sample_document("city", 320, 200);
    const Geometry& g = *doc->geometry();
    const Plane<std::uint32_t> ids = plane_clip_ids(g, doc->material());
    const std::vector<Mark> marks = scatter_marks(320, 200, kLong, 5);
    ASSERT_GT(marks.size(), 300u);
    std::vector<MarkPixel> precise, loose;
    std::size_t crossing = 0, pixels = 0;
    for (const Mark& m : marks) {
        const std::uint32_t plane = g.plane_id.at(mark_pixel_x(m, 320), mark_pixel_y(m, 200));
        precise.clear();
        rasterize_mark(m, kLong, &ids, 320, 0, 200, precise);
        for (const MarkPixel& p : precise)
            ASSERT_EQ(g.plane_id.at(p.x, p.y), plane) << "a precise mark crosses a plane edge";
        pixels += precise.size();
        loose.clear();
        rasterize_mark(m, kLong, nullptr, 320, 0, 200, loose);
        EXPECT_GE(loose.size(), precise.size());
        for (const MarkPixel& p : loose)
            if (g.plane_id.at(p.x, p.y) != plane) {
                ++crossing;
                break;
            }
    }
    EXPECT_GT(pixels, 10000u);
    EXPECT_GT(crossing, marks.size() / 10) << "loose marks should run across plane edges";

    // The effect paints exactly these marks: its layer is theirs.
    const EffectParams params{{"length", 24.0},      {"direction", 30.0}, {"spread", 40.0},
                              {"straightness", 0.5}, {"width", 2.5},      {"grain", 0.3},
                              {"density", 6.0},      {"variation", 0.0}};
    std::vector<Mark> coloured = marks;
    for (Mark& m : coloured)
        m.colour = straight(doc->input().colour.at(mark_pixel_x(m, 320), mark_pixel_y(m, 200)));
    EXPECT_TRUE(marks_layer(*doc, params, 5) == render_marks(coloured, kLong, 320, 200, &ids, 1));
    // By material: no mark pixel on another material than its middle's.
    for (const Mark& m : marks) {
        precise.clear();
        rasterize_mark(m, kLong, &doc->material(), 320, 0, 200, precise);
        const std::uint32_t material =
            doc->material().at(mark_pixel_x(m, 320), mark_pixel_y(m, 200));
        for (const MarkPixel& p : precise)
            ASSERT_EQ(doc->material().at(p.x, p.y), material);
    }
}

TEST(MarksEffect, EachMarkHasTheInputColourAtItsMiddle) {
    auto doc = test::sample_document("courtyard", 240, 160);
    const EffectParams params{{"density", 2.0},
                              {"grain", 0.0},
                              {"width", 3.0},
                              {"clip", std::string("loose")},
                              {"variation", 0.0}};
    const Plane<Rgba> layer = marks_layer(*doc, params, 11);
    const MarkStyle style{.length = 14,
                          .direction = 80,
                          .spread = 12,
                          .straightness = 0.75f,
                          .width = 3,
                          .grain = 0,
                          .density = 2};
    const std::vector<Mark> marks = scatter_marks(240, 160, style, 11);
    ASSERT_GT(marks.size(), 50u);
    // The topmost mark at each middle pixel is the last one (in paint order) covering it.
    std::size_t checked = 0;
    for (std::size_t i = 0; i < marks.size(); ++i) {
        const int x = mark_pixel_x(marks[i], 240), y = mark_pixel_y(marks[i], 160);
        bool covered_later = false;
        std::vector<MarkPixel> px;
        for (std::size_t j = i + 1; j < marks.size() && !covered_later; ++j) {
            px.clear();
            rasterize_mark(marks[j], style, nullptr, 240, y, y + 1, px);
            for (const MarkPixel& p : px)
                covered_later |= p.x == x;
        }
        if (covered_later)
            continue;
        const Rgb in = straight(doc->input().colour.at(x, y));
        const Rgba& out = layer.at(x, y);
        ASSERT_NEAR(out.a, 1.0f, 1e-6f) << "a 3 px mark covers its middle";
        EXPECT_NEAR(out.r, in.r, 1e-5f);
        EXPECT_NEAR(out.g, in.g, 1e-5f);
        EXPECT_NEAR(out.b, in.b, 1e-5f);
        ++checked;
    }
    EXPECT_GT(checked, marks.size() / 2);
    // With variation each mark is lighter or darker by up to that fraction, no more.
    EffectParams varied = params;
    varied.set("variation", 0.3);
    const Plane<Rgba> shaded = marks_layer(*doc, varied, 11);
    double lowest = 2, highest = 0;
    for (int y = 0; y < 160; ++y)
        for (int x = 0; x < 240; ++x)
            if (layer.at(x, y).a == 1.0f && layer.at(x, y).g > 0.05f) {
                const double ratio = shaded.at(x, y).g / layer.at(x, y).g;
                lowest = std::min(lowest, ratio);
                highest = std::max(highest, ratio);
            }
    EXPECT_GE(lowest, 0.7 - 1e-4);
    EXPECT_LE(highest, 1.3 + 1e-4);
    EXPECT_LT(lowest, 0.8);
    EXPECT_GT(highest, 1.2);
    // The current colour instead, where asked.
    EffectParams current = params;
    current.set("pick_up", 0.0);
    const Plane<Rgba> flat = marks_layer(*doc, current, 11);
    for (const Rgba& p : flat.pixels())
        if (p.a > 0.0f) {
            ASSERT_NEAR(p.g, 0.2f, 1e-5f);
        }
}

TEST(MarksEffect, AreDeterministicBySeedAndIndependentOfThreads) {
    auto doc = test::sample_document("city", 200, 120);
    const EffectParams params{{"density", 25.0}};
    const Plane<Rgba> one = marks_layer(*doc, params, 3, 1);
    EXPECT_TRUE(one == marks_layer(*doc, params, 3, 1));
    EXPECT_TRUE(one == marks_layer(*doc, params, 3, 4));
    EXPECT_TRUE(one == marks_layer(*doc, params, 3, 0));
    EXPECT_FALSE(one == marks_layer(*doc, params, 4, 1));
}

TEST(MarksEffect, DensityFollowsTheDeclaredMarksPerThousandPixels) {
    for (float density : {1.0f, 10.0f, 50.0f}) {
        const MarkStyle style{.density = density};
        const double count = double(scatter_marks(400, 300, style, 1).size());
        EXPECT_NEAR(count / (400.0 * 300.0 / 1000.0), density, 0.08 * density) << density;
    }
}

TEST(MarksEffect, NoMarksOrZeroStrengthChangeNothing) {
    auto doc = test::sample_document("city", 160, 100);
    const Plane<Rgba> before = doc->canvas();
    doc->apply(test::effect_fill("marks", {{"density", 0.0}}));
    EXPECT_TRUE(doc->canvas() == before);
    doc->apply(test::effect_fill("marks", {{"strength", 0.0}}));
    EXPECT_TRUE(doc->canvas() == before);
    EXPECT_THROW(doc->apply(test::effect_fill("marks", {{"length", 0.0}})), ParameterError);
    EXPECT_THROW(doc->apply(test::effect_fill("marks", {{"clip", std::string("tight")}})),
                 ParameterError);
}

TEST(MarksEffect, MatchesGolden) {
    auto doc = test::sample_document("city", 160, 100);
    doc->apply(test::effect_fill("colour", {}, {1, 1, 1}));
    doc->apply(test::effect_fill("marks", {{"density", 40.0}, {"length", 10.0}}));
    test::expect_matches_golden(doc->canvas(), "effects/marks");
    auto loose = test::sample_document("city", 160, 100);
    loose->apply(test::effect_fill("marks", {{"density", 30.0},
                                             {"clip", std::string("loose")},
                                             {"straightness", 0.3},
                                             {"grain", 0.6}}));
    test::expect_matches_golden(loose->canvas(), "effects/marks_loose");
}
