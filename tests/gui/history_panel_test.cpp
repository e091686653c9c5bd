// The history panel's lines: each operation named with its key parameters, and the list kept in
// step with undo and redo (the Document lists only what is applied).
#include "brush_state.h"
#include "capriccio/samples/sample_scenes.h"
#include "history_panel.h"

#include <gtest/gtest.h>

namespace capriccio::app {
namespace {

Operation stroke(float radius, int samples) {
    BrushState b;
    b.brush.radius = radius;
    std::vector<paint::StrokeSample> s;
    for (int i = 0; i < samples; ++i)
        s.push_back({.x = 20.0f + float(i) * 4, .y = 30, .pressure = 1});
    return stroke_operation(b, s, 1);
}

TEST(HistoryPanel, DescribesEachOperationWithItsKeyParameters) {
    EXPECT_EQ(describe_operation(stroke(12, 5)), "Stroke: colour, gouache, 12 px, 5 samples");
    BrushState eraser;
    eraser.tool = Tool::Eraser;
    eraser.brush.radius = 30;
    EXPECT_EQ(describe_operation(stroke_operation(eraser, {{.x = 1, .y = 2}}, 1)),
              "Eraser: 30 px, 1 samples");
    BrushState fill;
    fill.effect = "hatching";
    EXPECT_EQ(describe_operation(fill_operation(fill, 100.4f, 50.6f, 1)),
              "Fill: hatching, gouache, at 100,51");
    Operation cut;
    cut.kind = OperationKind::PlaceCutout;
    cut.cutout.name = "Tree";
    cut.cutout.height_m = 8;
    cut.placement = {
        .x = 10, .y = 20, .stance = model::CutoutStance::Wall, .scale = 0.5, .rotation_deg = 30};
    EXPECT_EQ(describe_operation(cut), "Cut-out Tree: on the wall, 4.00 m, at 10,20, 30 deg");
    BrushState z;
    z.tool = Tool::DepthBrush;
    z.depth.mode = model::DepthBrushMode::Background;
    z.depth.radius = 6;
    EXPECT_EQ(describe_operation(stroke_operation(z, {{.x = 1, .y = 2}, {.x = 3, .y = 2}}, 1)),
              "Z-brush: push back to background, 6 px, 2 samples");
}

TEST(HistoryPanel, UndoneOperationsWaitForRedoUntilANewOneDropsThem) {
    Document d(render_sample_scene("boxes", {.width = 96, .height = 60}));
    HistoryList h;
    std::uint64_t revision = 0;
    h.sync(&d, revision);
    EXPECT_TRUE(h.applied().empty());
    d.apply(stroke(3, 2));
    d.apply(stroke(4, 3));
    d.apply(stroke(5, 4));
    h.sync(&d, ++revision);
    ASSERT_EQ(h.applied().size(), 3u);
    EXPECT_EQ(h.applied()[1], "Stroke: colour, gouache, 4 px, 3 samples");
    // The same revision: nothing is read again, even though the document changed.
    d.undo();
    h.sync(&d, revision);
    EXPECT_EQ(h.applied().size(), 3u);
    h.sync(&d, ++revision);
    d.undo();
    h.sync(&d, ++revision);
    ASSERT_EQ(h.applied().size(), 1u);
    ASSERT_EQ(h.undone().size(), 2u);
    EXPECT_EQ(h.undone()[0], "Stroke: colour, gouache, 4 px, 3 samples"); // the next redo
    EXPECT_EQ(h.undone()[1], "Stroke: colour, gouache, 5 px, 4 samples");
    d.redo();
    h.sync(&d, ++revision);
    ASSERT_EQ(h.applied().size(), 2u);
    ASSERT_EQ(h.undone().size(), 1u);
    EXPECT_EQ(h.undone()[0], "Stroke: colour, gouache, 5 px, 4 samples");
    d.apply(stroke(9, 2));
    h.sync(&d, ++revision);
    EXPECT_EQ(h.applied().size(), 3u);
    EXPECT_TRUE(h.undone().empty());
    h.sync(nullptr, ++revision);
    EXPECT_TRUE(h.applied().empty());
}

} // namespace
} // namespace capriccio::app
