// Fills on a worker thread: a fill that lands is one undo step; a cancelled fill leaves the canvas
// as it was to the byte and the undo and redo lists as they were (it is no redo step).
#include "brush_state.h"
#include "capriccio/samples/sample_scenes.h"
#include "fill_task.h"

#include <cstring>

#include <gtest/gtest.h>

namespace capriccio::app {
namespace {

bool same_bytes(const Plane<Rgba>& a, const Plane<Rgba>& b) {
    return a.width() == b.width() && a.height() == b.height() &&
           std::memcmp(a.data(), b.data(), a.size() * sizeof(Rgba)) == 0;
}

bool same_bytes(const Plane<float>& a, const Plane<float>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

std::shared_ptr<Document> document_with_history() {
    auto d = std::make_shared<Document>(
        render_sample_scene("boxes", {.width = 160, .height = 100, .threads = 1}));
    BrushState brush;
    brush.brush.radius = 6;
    brush.locks.accumulation = true;
    d->apply(stroke_operation(brush, {{.x = 20, .y = 20}, {.x = 140, .y = 80}}, 1));
    brush.colour = {0, 1, 0};
    d->apply(stroke_operation(brush, {{.x = 20, .y = 80}, {.x = 140, .y = 20}}, 2));
    d->undo(); // a redo step
    return d;
}

Operation a_fill(bool accumulate) {
    BrushState brush;
    brush.colour = {0.2f, 0.1f, 0.9f};
    brush.fill_opacity = 0.6f;
    brush.locks.accumulation = accumulate;
    return fill_operation(brush, 80.5f, 50.5f, 7);
}

std::optional<FillTask::Outcome> finish(FillTask& task) {
    task.wait();
    return task.poll();
}

TEST(FillTask, ACancelledFillLeavesNoTraceInTheCanvasOrTheHistory) {
    for (bool accumulate : {false, true}) {
        const std::shared_ptr<Document> d = document_with_history();
        const Plane<Rgba> canvas = d->canvas();
        const Plane<float> accumulation = d->accumulation();
        const std::vector<Operation> applied = d->operations(), undone = d->undone_operations();
        FillTask task;
        ASSERT_TRUE(task.start(d, a_fill(accumulate)));
        EXPECT_TRUE(task.running());
        task.cancel();
        const auto outcome = finish(task);
        ASSERT_TRUE(outcome);
        EXPECT_FALSE(task.running());
        EXPECT_TRUE(outcome->cancelled);
        EXPECT_EQ(outcome->failure, "");
        EXPECT_EQ(outcome->document, d);
        EXPECT_FALSE(outcome->changed.empty()) << "the restored tiles are reported";
        EXPECT_TRUE(same_bytes(d->canvas(), canvas));
        EXPECT_TRUE(same_bytes(d->accumulation(), accumulation));
        EXPECT_EQ(d->operations(), applied);
        EXPECT_EQ(d->undone_operations(), undone) << "the cancelled fill is no redo step";
        EXPECT_EQ(d->pending(), nullptr);
        // The redo step is still the one that was there.
        ASSERT_TRUE(d->redo());
        EXPECT_EQ(d->operations().back(), undone.front());
        EXPECT_FALSE(task.poll()) << "an outcome is given once";
    }
}

TEST(FillTask, AFillThatLandsIsOneUndoStepAndDropsTheRedoSteps) {
    const std::shared_ptr<Document> d = document_with_history();
    const Plane<Rgba> canvas = d->canvas();
    FillTask task;
    const Operation op = a_fill(false);
    ASSERT_TRUE(task.start(d, op));
    EXPECT_FALSE(task.start(d, op)) << "one fill at a time";
    const auto outcome = finish(task);
    ASSERT_TRUE(outcome);
    EXPECT_FALSE(outcome->cancelled);
    EXPECT_EQ(outcome->failure, "");
    EXPECT_FALSE(outcome->changed.empty());
    ASSERT_EQ(d->operations().size(), 2u);
    EXPECT_EQ(d->operations().back(), op);
    EXPECT_TRUE(d->undone_operations().empty());
    EXPECT_FALSE(same_bytes(d->canvas(), canvas));
    // The landed fill equals the same fill applied at once.
    Document once(d->input());
    for (const Operation& o : d->operations())
        once.apply(o);
    EXPECT_TRUE(same_bytes(once.canvas(), d->canvas()));
    ASSERT_TRUE(d->undo());
    EXPECT_TRUE(same_bytes(d->canvas(), canvas));
}

TEST(FillTask, ARefusedFillSaysWhyAndChangesNothing) {
    const std::shared_ptr<Document> d = document_with_history();
    const Plane<Rgba> canvas = d->canvas();
    BrushState brush;
    brush.locks.plane = true; // no plane ids
    FillTask task;
    ASSERT_TRUE(task.start(d, fill_operation(brush, 10, 10, 1)));
    const auto outcome = finish(task);
    ASSERT_TRUE(outcome);
    EXPECT_NE(outcome->failure.find("plane"), std::string::npos) << outcome->failure;
    EXPECT_TRUE(same_bytes(d->canvas(), canvas));
    EXPECT_EQ(d->operations().size(), 1u);
    EXPECT_EQ(d->undone_operations().size(), 1u);
}

} // namespace
} // namespace capriccio::app
