// Strokes through the app's painter: re-applying a growing stroke each frame ends exactly where
// one application of the whole stroke does; undo and redo report what they change.
#include "capriccio/samples/sample_scenes.h"
#include "document_painter.h"

#include <algorithm>

#include <gtest/gtest.h>

namespace capriccio::app {
namespace {

Document small_document() {
    return Document(render_sample_scene("boxes", {.width = 160, .height = 100, .threads = 1}));
}

std::vector<paint::StrokeSample> line(float x0, float y0, float x1, float y1, int n) {
    std::vector<paint::StrokeSample> s;
    for (int i = 0; i <= n; ++i) {
        const float t = float(i) / float(n);
        s.push_back({.x = x0 + (x1 - x0) * t, .y = y0 + (y1 - y0) * t, .time = 0.01 * i});
    }
    return s;
}

TEST(DocumentPainter, FrameByFrameEqualsOneStroke) {
    BrushState brush;
    brush.brush.radius = 5;
    brush.colour = {1, 0, 0};
    const auto samples = line(20, 30, 120, 60, 12);

    Document live = small_document();
    DocumentPainter painter(brush);
    painter.set_document(&live);
    painter.begin_stroke(samples[0]);
    for (std::size_t i = 1; i < samples.size(); ++i) {
        painter.add_sample(samples[i]);
        if (i % 3 == 0)
            painter.flush(); // a frame
    }
    painter.end_stroke();

    Document once = small_document();
    once.apply(stroke_operation(brush, samples, 1));
    EXPECT_EQ(live.canvas(), once.canvas());
    EXPECT_EQ(live.operations().size(), 1u);
    EXPECT_NE(live.canvas(), live.input().colour);

    // The tiles the dabs wrote: every changed pixel is in one, and the tile below the stroke's
    // start, which no dab reaches, is not among them.
    const std::vector<Rect> changed = painter.take_changed_rects();
    auto reported = [&](int x, int y) {
        return std::any_of(changed.begin(), changed.end(),
                           [&](const Rect& r) { return r.contains(x, y); });
    };
    EXPECT_TRUE(reported(20, 30) && reported(120, 60));
    EXPECT_FALSE(reported(5, 90));
    for (int y = 0; y < live.canvas().height(); ++y)
        for (int x = 0; x < live.canvas().width(); ++x) {
            if (!reported(x, y)) {
                ASSERT_EQ(live.canvas().at(x, y), live.input().colour.at(x, y)) << x << "," << y;
            }
        }

    EXPECT_TRUE(painter.undo());
    EXPECT_EQ(live.canvas(), live.input().colour);
    EXPECT_TRUE(painter.take_changed().contains(70, 45));
    EXPECT_TRUE(painter.redo());
    EXPECT_EQ(live.canvas(), once.canvas());
}

TEST(DocumentPainter, CancelTakesTheStrokeBack) {
    BrushState brush;
    Document d = small_document();
    DocumentPainter painter(brush);
    painter.set_document(&d);
    const auto samples = line(10, 10, 60, 60, 5);
    painter.begin_stroke(samples[0]);
    painter.add_sample(samples[1]);
    painter.flush();
    EXPECT_NE(d.canvas(), d.input().colour);
    painter.cancel_stroke();
    EXPECT_EQ(d.canvas(), d.input().colour);
    EXPECT_FALSE(d.can_undo());
}

TEST(DocumentPainter, EachFrameOfALongStrokeReportsOnlyTheTilesOfItsNewDabs) {
    BrushState brush;
    brush.brush.radius = 4;
    brush.brush.spacing = 0.2f;
    Document d(render_sample_scene("boxes", {.width = 640, .height = 400, .threads = 1}));
    DocumentPainter painter(brush);
    painter.set_document(&d);
    // Back and forth across the picture: a long stroke.
    const auto samples = line(10, 30, 630, 370, 400);
    painter.begin_stroke(samples[0]);
    for (std::size_t i = 1; i < 300; ++i) {
        painter.add_sample(samples[i]);
        if (i % 4 == 0)
            painter.flush();
    }
    painter.flush();
    (void)painter.take_changed_rects();
    const Plane<Rgba> before = d.canvas();
    for (std::size_t i = 300; i < 304; ++i)
        painter.add_sample(samples[i]);
    painter.flush(); // one frame late in the stroke
    const std::vector<Rect> rects = painter.take_changed_rects();
    ASSERT_FALSE(rects.empty());
    EXPECT_LE(rects.size(), 4u) << "a few tiles, not the stroke's length";
    for (const Rect& r : rects) {
        EXPECT_LE(r.width(), 64);
        EXPECT_LE(r.height(), 64);
        // Near the frame's samples (radius 4, 2 px of spacing carried over).
        EXPECT_FALSE(r.intersected(Rect{.x0 = int(samples[299].x) - 8,
                                        .y0 = int(samples[299].y) - 8,
                                        .x1 = int(samples[303].x) + 9,
                                        .y1 = int(samples[303].y) + 9})
                         .empty());
    }
    for (int y = 0; y < 400; ++y)
        for (int x = 0; x < 640; ++x)
            if (!(before.at(x, y) == d.canvas().at(x, y))) {
                ASSERT_TRUE(std::any_of(rects.begin(), rects.end(),
                                        [&](const Rect& r) { return r.contains(x, y); }))
                    << x << "," << y;
            }
    for (std::size_t i = 304; i < samples.size(); ++i)
        painter.add_sample(samples[i]);
    painter.end_stroke();
    ASSERT_EQ(d.operations().size(), 1u);
    Document once(d.input());
    once.apply(stroke_operation(brush, samples, 1));
    EXPECT_EQ(d.canvas(), once.canvas());
}

TEST(DocumentPainter, ACancelledStrokeKeepsTheRedoSteps) {
    BrushState brush;
    Document d = small_document();
    DocumentPainter painter(brush);
    painter.set_document(&d);
    d.apply(stroke_operation(brush, line(10, 80, 150, 80, 4), 9));
    ASSERT_TRUE(painter.undo());
    const auto samples = line(10, 10, 60, 60, 5);
    painter.begin_stroke(samples[0]);
    painter.add_sample(samples[1]);
    painter.flush();
    (void)painter.take_changed();
    painter.cancel_stroke();
    EXPECT_EQ(d.canvas(), d.input().colour);
    EXPECT_FALSE(d.can_undo());
    EXPECT_TRUE(d.can_redo());
    EXPECT_FALSE(painter.take_changed_rects().empty()) << "the restored tiles are uploaded";
}

TEST(DocumentPainter, ARefusedStrokeLeavesAMessageAndNoTrace) {
    BrushState brush;
    brush.locks.plane = true; // the document has no plane ids
    Document d = small_document();
    DocumentPainter painter(brush);
    painter.set_document(&d);
    painter.begin_stroke({.x = 50, .y = 50});
    painter.flush();
    EXPECT_FALSE(painter.stroking());
    const auto message = painter.take_error();
    ASSERT_TRUE(message);
    EXPECT_NE(message->find("plane"), std::string::npos) << *message;
    EXPECT_EQ(d.canvas(), d.input().colour);
}

TEST(BrushState, BoundsOfOperations) {
    BrushState b;
    b.brush.radius = 4;
    const Operation op = stroke_operation(b, {{.x = 10, .y = 10}, {.x = 20, .y = 12}}, 1);
    const Rect r = operation_bounds(op, 100, 100);
    EXPECT_LE(r.x0, 6);
    EXPECT_LE(r.y0, 6);
    EXPECT_GE(r.x1, 25);
    EXPECT_GE(r.y1, 17);
    EXPECT_LE(r.x1, 30);
    Operation other;
    other.kind = OperationKind::Checkpoint;
    EXPECT_EQ(operation_bounds(other, 100, 100), Rect{});
    other.kind = OperationKind::Fill;
    EXPECT_EQ(operation_bounds(other, 100, 50), Rect::of_size(100, 50));
    b.brush.space = paint::BrushSpace::Perspective;
    EXPECT_EQ(operation_bounds(stroke_operation(b, op.samples, 1), 100, 50),
              Rect::of_size(100, 50));
}

TEST(BrushState, SizeStepsStayInRange) {
    BrushState b;
    for (int i = 0; i < 100; ++i)
        scale_brush(b, kBrushSizeStep);
    EXPECT_EQ(b.brush.radius, kMaxPaperRadius);
    for (int i = 0; i < 100; ++i)
        scale_brush(b, 1 / kBrushSizeStep);
    EXPECT_EQ(b.brush.radius, kMinPaperRadius);
}

TEST(BrushState, TheEraserErases) {
    BrushState b;
    b.tool = Tool::Eraser;
    EXPECT_EQ(stroke_operation(b, {}, 1).paint.mode, paint::PaintMode::Erase);
}

TEST(BrushState, OperationsCarryTheEffectAndItsParameters) {
    BrushState b;
    b.effect = "colour";
    b.effect_params["colour"].set("pick_up", 0.25);
    b.effect_params["other"].set("x", 1.0);
    const Operation stroke = stroke_operation(b, {}, 3);
    EXPECT_EQ(stroke.colour.kind, ColourKind::Effect);
    EXPECT_EQ(stroke.colour.effect, "colour");
    EXPECT_EQ(stroke.colour.params.number("pick_up"), 0.25);
    EXPECT_FALSE(stroke.colour.params.has("x"));
    b.fill_opacity = 0.5f;
    const Operation fill = fill_operation(b, 10.5f, 20.5f, 4);
    EXPECT_EQ(fill.kind, OperationKind::Fill);
    EXPECT_EQ(fill.fill_opacity, 0.5f);
    EXPECT_EQ(fill.fill_x, 10.5f);
    EXPECT_EQ(fill.colour.params, stroke.colour.params);
}

TEST(BrushState, APresetSetsEveryToolSettingAndItsGrainReachesTheOperations) {
    ToolPreset p;
    p.name = "Charcoal";
    p.effect = "colour";
    p.params.set("pick_up", 1.0);
    p.colour = {0.1f, 0.1f, 0.1f};
    p.brush = {.space = paint::BrushSpace::Perspective, .radius = 0.3f, .opacity = 0.6f};
    p.paint = {.mode = paint::PaintMode::Darken, .locks = {.plane = true}};
    p.grain.grain = "paper";
    p.grain.grain_strength = 0.7f;
    BrushState b;
    b.tool = Tool::Eraser;
    apply_preset(b, p);
    EXPECT_EQ(b.tool, Tool::Brush);
    EXPECT_EQ(b.mode, paint::PaintMode::Darken);
    EXPECT_TRUE(b.locks.plane);
    EXPECT_EQ(b.brush, p.brush);
    EXPECT_EQ(b.fill_opacity, 0.6f);
    const Operation op = stroke_operation(b, {}, 1);
    EXPECT_EQ(op.colour.effect, "colour");
    EXPECT_EQ(op.colour.params.number("pick_up"), 1.0);
    EXPECT_EQ(op.colour.grain, "paper");
    EXPECT_EQ(op.colour.grain_strength, 0.7f);
    EXPECT_EQ(op.colour.flat, (Rgba{0.1f, 0.1f, 0.1f, 1}));
}

TEST(DocumentPainter, AFillClickFillsWhatTheLocksSelectAsOneOperation) {
    BrushState brush;
    brush.tool = Tool::Fill;
    brush.colour = {0, 0, 1};
    brush.locks.material = true;
    Document doc = small_document();
    DocumentPainter painter(brush);
    painter.set_document(&doc);
    painter.begin_stroke({.x = 80.5f, .y = 95.5f}); // the ground under the boxes
    painter.end_stroke();
    ASSERT_EQ(doc.operations().size(), 1u);
    EXPECT_EQ(doc.operations()[0].kind, OperationKind::Fill);
    const std::uint32_t ground = doc.material().at(80, 95);
    for (int y = 0; y < 100; ++y)
        for (int x = 0; x < 160; ++x) {
            const bool changed = !(doc.canvas().at(x, y) == doc.input().colour.at(x, y));
            if (doc.material().at(x, y) != ground) {
                ASSERT_FALSE(changed) << x << "," << y;
            }
        }
    EXPECT_EQ(doc.canvas().at(80, 95), (Rgba{0, 0, 1, 1}));
    EXPECT_FALSE(painter.take_changed().empty());
}

TEST(DocumentPainter, APickClickOnlyRecordsWhere) {
    BrushState brush;
    brush.tool = Tool::PickPoint;
    Document doc = small_document();
    DocumentPainter painter(brush);
    painter.set_document(&doc);
    painter.begin_stroke({.x = 40.5f, .y = 50.5f});
    painter.end_stroke();
    EXPECT_TRUE(doc.operations().empty());
    const auto pick = painter.take_pick();
    ASSERT_TRUE(pick);
    EXPECT_EQ(pick->x, 40.5f);
    EXPECT_FALSE(painter.take_pick());
}

} // namespace
} // namespace capriccio::app
