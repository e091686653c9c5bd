// The colour effect: the current colour, the picture's own colour, and blends between them.
#include "effect_test_support.h"

using namespace capriccio;

TEST(ColourEffect, PickUpZeroIsTheCurrentColourAndOneIsThePicture) {
    auto doc = test::sample_document("boxes", 96, 64);
    std::vector<Rgba> row(96);
    auto flat = test::make_source(*doc, "colour", {{"pick_up", 0.0}}, {0.2f, 0.4f, 0.6f});
    flat->colour_row(30, 0, 96, row.data());
    for (const Rgba& p : row)
        EXPECT_EQ(p, (Rgba{0.2f, 0.4f, 0.6f, 1.0f}));
    auto picked = test::make_source(*doc, "colour", {{"pick_up", 1.0}});
    picked->colour_row(30, 0, 96, row.data());
    for (int x = 0; x < 96; ++x) {
        const Rgba in = doc->input().colour.at(x, 30);
        EXPECT_NEAR(row[x].r, in.r / in.a, 1e-6f) << x;
        EXPECT_NEAR(row[x].g, in.g / in.a, 1e-6f) << x;
    }
    // Half way is the mean of the two, channel by channel.
    auto half = test::make_source(*doc, "colour", {{"pick_up", 0.5}}, {0.2f, 0.4f, 0.6f});
    half->colour_row(30, 0, 96, row.data());
    const Rgba in = doc->input().colour.at(10, 30);
    EXPECT_NEAR(row[10].b, 0.5f * (0.6f + in.b / in.a), 1e-6f);
}

TEST(ColourEffect, PickUpOfTheInputOverThePaintedCanvasRestoresIt) {
    auto doc = test::sample_document("boxes", 96, 64);
    doc->apply(test::effect_fill("colour", {}, {1, 0, 0}));
    EXPECT_FALSE(doc->canvas() == doc->input().colour);
    doc->apply(test::effect_fill("colour", {{"pick_up", 1.0}}));
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 96; ++x) {
            const Rgba a = doc->canvas().at(x, y), b = doc->input().colour.at(x, y);
            ASSERT_NEAR(a.g, b.g / b.a, 1e-6f);
        }
}

TEST(ColourEffect, MatchesGolden) {
    auto doc = test::sample_document("city", 160, 100);
    doc->apply(test::effect_fill("colour", {{"pick_up", 0.5}}, {0.9f, 0.5f, 0.1f},
                                 paint::PaintMode::Gouache, {.material = true}, 80, 90));
    test::expect_matches_golden(doc->canvas(), "effects/colour");
}

// The document keeps the last effect it made for the state it was made on (a stroke in progress
// is undone and applied again every frame); a changed canvas below it must make it again.
TEST(ColourEffect, PickUpFromTheCanvasFollowsTheHistoryUnderIt) {
    auto doc = test::sample_document("boxes", 64, 40);
    const Operation pick =
        test::effect_fill("colour", {{"pick_up", 1.0}, {"from", std::string("canvas")}});
    doc->apply(test::effect_fill("colour", {}, {1, 0, 0}));
    doc->apply(pick);
    EXPECT_EQ(doc->canvas().at(10, 10), (Rgba{1, 0, 0, 1}));
    ASSERT_TRUE(doc->undo());
    ASSERT_TRUE(doc->undo());
    doc->apply(test::effect_fill("colour", {}, {0, 0, 1}));
    doc->apply(pick);
    EXPECT_EQ(doc->canvas().at(10, 10), (Rgba{0, 0, 1, 1}));
    // And the same state again gives the same result as a fresh replay.
    ASSERT_TRUE(doc->undo());
    doc->apply(pick);
    EXPECT_EQ(doc->canvas(), doc->replayed().canvas());
}
