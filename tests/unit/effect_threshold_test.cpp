// The threshold effect: a step gives exactly two colours, a sigmoid is monotone in tone, and a
// darker picture takes more ink.
#include "capriccio/core/error.h"
#include "texture_test_support.h"

#include <set>

using namespace capriccio;

namespace {

/// The city at `size` with every surface pixel replaced by grey `level` (display level).
std::unique_ptr<Document> grey_city(float level) {
    EPix e = render_sample_scene("city", {.width = 160, .height = 100});
    const float l = srgb_to_linear(level);
    for (Rgba& p : e.colour.pixels())
        p = {l * p.a, l * p.a, l * p.a, p.a};
    auto doc = std::make_unique<Document>(std::move(e));
    attach_geometry(*doc);
    return doc;
}

/// The ink (`a`, paper not painted) of every surface pixel.
std::vector<float> ink(const Document& doc, effects::EffectParams params) {
    params.set("paint_paper", false);
    auto source = test::make_source(doc, "threshold", params, {0, 0, 0});
    std::vector<float> out;
    std::vector<Rgba> row(std::size_t(doc.input().width()));
    for (int y = 0; y < doc.input().height(); ++y) {
        source->colour_row(y, 0, doc.input().width(), row.data());
        for (int x = 0; x < doc.input().width(); ++x)
            if (doc.input().colour.at(x, y).a >= 1.0f)
                out.push_back(row[std::size_t(x)].a);
    }
    return out;
}

double mean(const std::vector<float>& v) {
    double s = 0;
    for (float x : v)
        s += x;
    return s / double(v.size());
}

} // namespace

TEST(ThresholdEffect, StepGivesExactlyTwoColours) {
    for (const char* mapping : {"paper", "perspective"}) {
        auto doc = test::sample_document("city", 320, 200);
        doc->apply(test::effect_fill("threshold",
                                     {{"mapping", std::string(mapping)}, {"size", 16.0}},
                                     {0.02f, 0.03f, 0.05f}));
        std::set<std::tuple<float, float, float, float>> values;
        for (const Rgba& p : doc->canvas().pixels())
            values.insert({p.r, p.g, p.b, p.a});
        ASSERT_EQ(values.size(), 2u) << mapping;
        // The ink (to float rounding through the paint mode) and the paper.
        const auto ink_value = *values.begin();
        EXPECT_NEAR(std::get<0>(ink_value), 0.02f, 1e-6f) << mapping;
        EXPECT_NEAR(std::get<1>(ink_value), 0.03f, 1e-6f) << mapping;
        EXPECT_NEAR(std::get<2>(ink_value), 0.05f, 1e-6f) << mapping;
        EXPECT_TRUE(values.count({1.0f, 1.0f, 1.0f, 1.0f})) << mapping;
    }
}

// Pixel by pixel, a lighter picture never takes more ink than a darker one, with a step or a
// sigmoid; and on average, darker means strictly more ink.
TEST(ThresholdEffect, DarkerInputGivesMoreInkAndTheSigmoidIsMonotone) {
    const effects::EffectParams sigmoid{{"texture", std::string("engraving")},
                                        {"function", std::string("sigmoid")},
                                        {"softness", 0.08},
                                        {"scale", 512.0}};
    const effects::EffectParams step{{"texture", std::string("hatching")}, {"scale", 512.0}};
    std::vector<float> previous_sigmoid, previous_step;
    double previous_mean = 2;
    for (float level : {0.1f, 0.3f, 0.5f, 0.7f, 0.9f}) {
        auto doc = grey_city(level);
        const auto s = ink(*doc, sigmoid), t = ink(*doc, step);
        if (!previous_sigmoid.empty()) {
            ASSERT_EQ(s.size(), previous_sigmoid.size());
            std::size_t rising = 0;
            for (std::size_t i = 0; i < s.size(); ++i)
                rising += s[i] > previous_sigmoid[i] + 1e-6f || t[i] > previous_step[i];
            EXPECT_EQ(rising, 0u) << "at level " << level;
        }
        for (float v : t)
            ASSERT_TRUE(v == 0.0f || v == 1.0f);
        const double m = mean(s);
        EXPECT_LT(m, previous_mean - 0.05) << "at level " << level;
        previous_mean = m;
        previous_sigmoid = s;
        previous_step = t;
    }
}

// The engraving screen's values are spread evenly: thresholded at darkness d, the step inks
// about a fraction d of the paper.
TEST(ThresholdEffect, EngravingInkFollowsTheDarkness) {
    for (float level : {0.25f, 0.5f, 0.75f}) {
        auto doc = grey_city(level);
        const auto t = ink(*doc, {{"texture", std::string("engraving")}, {"scale", 512.0}});
        EXPECT_NEAR(mean(t), 1.0 - level, 0.05) << level;
    }
}

TEST(ThresholdEffect, ToneFromTheCanvas) {
    auto doc = test::sample_document("city", 160, 100);
    doc->apply(test::effect_fill("colour", {}, {0, 0, 0})); // a black canvas
    auto from_canvas = ink(*doc, {{"tone", std::string("canvas")}});
    auto from_input = ink(*doc, {{"tone", std::string("input")}});
    EXPECT_GT(mean(from_canvas), 0.97);
    EXPECT_LT(mean(from_input), mean(from_canvas) - 0.1);
}

TEST(ThresholdEffect, MatchesGolden) {
    auto doc = test::sample_document("city", 320, 200);
    doc->apply(test::effect_fill("threshold", {{"texture", std::string("hatching")}},
                                 {0.02f, 0.02f, 0.03f}));
    test::expect_matches_golden(doc->canvas(), "effects/threshold", 0.5, 0.002);
}

TEST(ThresholdEffect, EngravingMatchesGolden) {
    auto doc = test::sample_document("city", 320, 200);
    doc->apply(test::effect_fill("threshold",
                                 {{"texture", std::string("engraving")},
                                  {"mapping", std::string("perspective")},
                                  {"size", 16.0},
                                  {"function", std::string("sigmoid")},
                                  {"softness", 0.04}},
                                 {0.05f, 0.03f, 0.02f}));
    test::expect_matches_golden(doc->canvas(), "effects/threshold_engraving", 0.5, 0.002);
}
