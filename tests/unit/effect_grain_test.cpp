// Grain: strength 0 changes nothing; with grain, how much paint takes follows the paper, and
// light pressure catches only its peaks.
#include "capriccio/core/error.h"
#include "capriccio/effects/grain.h"
#include "texture_test_support.h"

using namespace capriccio;

namespace {

/// The flat colour source's `a` after grain, with the paper height under each pixel.
void grained(float amount, const effects::GrainSettings& s, std::vector<float>& a,
             std::vector<float>& height) {
    auto paper = effects::find_texture("paper");
    auto source = effects::with_grain(
        std::make_unique<paint::FlatColour>(Rgba{0.3f, 0.2f, 0.1f, amount}), paper, s);
    std::vector<Rgba> row(200);
    a.clear();
    height.clear();
    for (int y = 0; y < 100; ++y) {
        source->colour_row(y, 0, 200, row.data());
        for (int x = 0; x < 200; ++x) {
            a.push_back(row[std::size_t(x)].a);
            const float k = 1.0f / s.scale;
            height.push_back(paper->sample_grey((float(x) + 0.5f) * k, (float(y) + 0.5f) * k, k));
            EXPECT_EQ(row[std::size_t(x)].r, 0.3f); // the colour is the effect's
        }
    }
}

} // namespace

TEST(Grain, StrengthZeroChangesNothing) {
    auto inner = std::make_unique<paint::FlatColour>(Rgba{0.3f, 0.2f, 0.1f, 0.6f});
    const paint::ColourSource* raw = inner.get();
    auto same = effects::with_grain(std::move(inner), effects::find_texture("paper"), {});
    EXPECT_EQ(same.get(), raw);
    // Through a document: a fill with grain of strength 0 equals one without.
    auto a = test::sample_document("city", 160, 100), b = test::sample_document("city", 160, 100);
    Operation op = test::effect_fill("colour", {}, {0.9f, 0.2f, 0.1f});
    op.fill_opacity = 0.5f;
    a->apply(op);
    op.colour.grain = "paper";
    op.colour.grain_strength = 0;
    b->apply(op);
    EXPECT_TRUE(a->canvas() == b->canvas());
}

TEST(Grain, ThePaintedAmountFollowsThePaper) {
    std::vector<float> a, h;
    grained(0.5f, {.strength = 1, .scale = 2, .contrast = 4}, a, h);
    double sa = 0, sh = 0, saa = 0, shh = 0, sah = 0;
    const double n = double(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        sa += a[i], sh += h[i], saa += a[i] * a[i], shh += h[i] * h[i], sah += a[i] * h[i];
        // a = 0.5 takes more than half where the paper stands above the middle.
        if (std::fabs(h[i] - 0.5f) > 1e-4f) {
            EXPECT_EQ(a[i] > 0.25f, h[i] > 0.5f) << i;
        }
    }
    const double cov = sah / n - sa / n * sh / n;
    const double correlation =
        cov / std::sqrt((saa / n - sa * sa / n / n) * (shh / n - sh * sh / n / n));
    EXPECT_GT(correlation, 0.9);
}

// Light pressure catches only the peaks: with a = 0.1 paint takes only where the paper is
// higher than 1 − a − 1 / (2 contrast); full pressure covers all but the deepest valleys.
TEST(Grain, LightPressureCatchesOnlyThePeaks) {
    std::vector<float> a, h;
    const effects::GrainSettings s{.strength = 1, .scale = 1, .contrast = 4};
    grained(0.1f, s, a, h);
    std::size_t caught = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i] > 0) {
            ++caught;
            EXPECT_GT(h[i], 1.0f - 0.1f - 0.5f / 4 - 1e-5f);
        }
    EXPECT_GT(caught, 0u);
    EXPECT_LT(double(caught) / double(a.size()), 0.3);
    grained(1.0f, s, a, h);
    double total = 0;
    for (float v : a) {
        EXPECT_GE(v, 0.5f);
        total += v;
    }
    EXPECT_GT(total / double(a.size()), 0.9);
    // Half strength is half way between the effect and the grain's response.
    std::vector<float> half, full;
    grained(0.5f, {.strength = 0.5f, .scale = 1, .contrast = 4}, half, h);
    grained(0.5f, s, full, h);
    for (std::size_t i = 0; i < half.size(); ++i)
        ASSERT_NEAR(half[i], 0.5f * (0.5f + full[i]), 1e-6f);
}

TEST(Grain, BadSettingsAreRefused) {
    auto flat = [] { return std::make_unique<paint::FlatColour>(Rgba{1, 1, 1, 1}); };
    auto paper = effects::find_texture("paper");
    EXPECT_THROW(effects::with_grain(flat(), paper, {.strength = 1.5f}), ParameterError);
    EXPECT_THROW(effects::with_grain(flat(), paper, {.strength = 0.5f, .scale = 0}),
                 ParameterError);
    EXPECT_THROW(effects::with_grain(flat(), paper, {.strength = 0.5f, .contrast = -1}),
                 ParameterError);
    auto doc = test::sample_document("boxes", 64, 40);
    Operation op = test::effect_fill("colour");
    op.colour.grain = "no-such-paper";
    op.colour.grain_strength = 0.5f;
    EXPECT_THROW(doc->apply(op), ParameterError);
    EXPECT_FALSE(doc->can_undo());
}

// A fill through the document with grain leaves the paper's pattern in the paint: black
// covers the paper's peaks and half-fills its deepest valleys.
TEST(Grain, FillsThroughTheDocumentCatchTheGrain) {
    auto doc = test::sample_document("boxes", 128, 80);
    Operation op = test::effect_fill("colour", {}, {0, 0, 0});
    op.colour.grain = "paper";
    op.colour.grain_strength = 1;
    op.colour.grain_scale = 1.5f;
    doc->apply(op);
    auto paper = effects::find_texture("paper");
    double high = 0, low = 0;
    int nh = 0, nl = 0;
    for (int y = 0; y < 80; ++y)
        for (int x = 0; x < 128; ++x) {
            const float k = 1.0f / 1.5f;
            const float g = paper->sample_grey((float(x) + 0.5f) * k, (float(y) + 0.5f) * k, k);
            const Rgba in = doc->input().colour.at(x, y), out = doc->canvas().at(x, y);
            if (in.a < 1 || in.g < 0.05f)
                continue;
            const double kept = out.g / in.g; // how much of the input shows through
            if (g > 0.5f)
                high += kept, ++nh;
            else if (g < 0.05f)
                low += kept, ++nl;
        }
    ASSERT_GT(nh, 100);
    ASSERT_GT(nl, 20);
    EXPECT_LT(high / nh, 1e-4);
    EXPECT_GT(low / nl, 0.2);
}
