// The canvas's input handling: which events become strokes, pans, zooms and commands.
#include "tool_controller.h"

#include <GLFW/glfw3.h>
#include <cmath>
#include <gtest/gtest.h>

namespace capriccio::app {
namespace {

struct RecordingSink final : StrokeSink {
    std::vector<paint::StrokeSample> samples;
    int begun = 0, ended = 0, cancelled = 0;
    void begin_stroke(const paint::StrokeSample& s) override {
        ++begun;
        samples = {s};
    }
    void add_sample(const paint::StrokeSample& s) override { samples.push_back(s); }
    void end_stroke() override { ++ended; }
    void cancel_stroke() override { ++cancelled; }
};

struct ToolControllerTest : ::testing::Test {
    ViewTransform view;
    RecordingSink sink;
    ToolController tools{view, sink};
    UiCapture free_ui;
    ToolControllerTest() {
        view.set_viewport({300, 20, 980, 740});
        view.set_image_size(490, 370); // fit zoom 2
    }
    void move(double x, double y) {
        tools.handle({.kind = InputEventKind::CursorMove, .cursor = {x, y}}, free_ui);
    }
    void button(MouseButton b, KeyAction a, glm::dvec2 at, const UiCapture& c = {}) {
        tools.handle({.kind = InputEventKind::MouseButton, .cursor = at, .button = b, .action = a},
                     c);
    }
    void key(int k, int mods, KeyAction a = KeyAction::Press, const UiCapture& c = {}) {
        tools.handle({.kind = InputEventKind::Key, .action = a, .key = k, .mods = mods}, c);
    }
};

TEST_F(ToolControllerTest, LeftDragIsAStrokeInImagePixels) {
    ASSERT_DOUBLE_EQ(view.zoom(), 2.0);
    const glm::dvec2 a = view.image_to_screen({10.5, 20.5}), b = view.image_to_screen({30, 40});
    button(MouseButton::Left, KeyAction::Press, a);
    EXPECT_TRUE(tools.painting());
    move(b.x, b.y);
    move(2000, 2000); // outside the view: the stroke keeps it
    button(MouseButton::Left, KeyAction::Release, {2000, 2000});
    EXPECT_EQ(sink.begun, 1);
    EXPECT_EQ(sink.ended, 1);
    ASSERT_EQ(sink.samples.size(), 3u);
    EXPECT_FLOAT_EQ(sink.samples[0].x, 10.5f);
    EXPECT_FLOAT_EQ(sink.samples[0].y, 20.5f);
    EXPECT_FLOAT_EQ(sink.samples[1].x, 30.0f);
    EXPECT_FLOAT_EQ(sink.samples[0].pressure, 1.0f);
    EXPECT_FALSE(tools.painting());
}

TEST_F(ToolControllerTest, ARightDragTrainsTheDirectionAndAClickDoesNot) {
    button(MouseButton::Right, KeyAction::Press, {600, 300});
    move(650, 250);
    button(MouseButton::Right, KeyAction::Release, {650, 250}); // up and to the right: 45 deg
    button(MouseButton::Right, KeyAction::Press, {600, 300});
    button(MouseButton::Right, KeyAction::Release, {580, 280}); // up-left: the line at -45
    button(MouseButton::Right, KeyAction::Press, {600, 300});
    button(MouseButton::Right, KeyAction::Release, {601, 301}); // a click
    const std::vector<Command> c = tools.take_commands();
    ASSERT_EQ(c.size(), 2u);
    EXPECT_EQ(c[0].kind, CommandKind::TrainDirection);
    EXPECT_DOUBLE_EQ(std::stod(c[0].argument), 45.0);
    EXPECT_DOUBLE_EQ(std::stod(c[1].argument), -45.0);
    EXPECT_EQ(sink.begun, 0) << "training paints nothing";
}

TEST_F(ToolControllerTest, PressesOutsideTheCanvasOrUnderAPopupAreLeftAlone) {
    button(MouseButton::Left, KeyAction::Press, {100, 100}); // over the toolbox
    button(MouseButton::Left, KeyAction::Release, {100, 100});
    button(MouseButton::Left, KeyAction::Press, {600, 300}, {.mouse = true});
    EXPECT_EQ(sink.begun, 0);
}

TEST_F(ToolControllerTest, MiddleDragAndSpaceDragPan) {
    const glm::dvec2 o = view.origin();
    button(MouseButton::Middle, KeyAction::Press, {600, 300});
    move(630, 290);
    button(MouseButton::Middle, KeyAction::Release, {630, 290});
    EXPECT_EQ(view.origin(), o + glm::dvec2(30, -10));
    key(GLFW_KEY_SPACE, 0);
    button(MouseButton::Left, KeyAction::Press, {630, 290});
    EXPECT_TRUE(tools.panning());
    move(600, 300);
    button(MouseButton::Left, KeyAction::Release, {600, 300});
    key(GLFW_KEY_SPACE, 0, KeyAction::Release);
    EXPECT_EQ(view.origin(), o);
    EXPECT_EQ(sink.begun, 0);
}

TEST_F(ToolControllerTest, WheelZoomsAboutTheCursor) {
    const glm::dvec2 at{700, 400};
    const glm::dvec2 before = view.screen_to_image(at);
    tools.handle({.kind = InputEventKind::Scroll, .cursor = at, .scroll = {0, 2}}, free_ui);
    EXPECT_NEAR(view.zoom(), 2.0 * std::sqrt(2.0), 1e-12);
    EXPECT_NEAR(view.screen_to_image(at).x, before.x, 1e-9);
    EXPECT_NEAR(view.screen_to_image(at).y, before.y, 1e-9);
}

TEST_F(ToolControllerTest, ShortcutsBecomeCommands) {
    key(GLFW_KEY_Z, kModCtrl);
    key(GLFW_KEY_Z, kModCtrl | kModShift);
    key(GLFW_KEY_Y, kModCtrl);
    key(GLFW_KEY_0, kModCtrl);
    key(GLFW_KEY_1, kModCtrl);
    key(GLFW_KEY_B, 0);
    key(GLFW_KEY_E, 0);
    key(GLFW_KEY_LEFT_BRACKET, 0);
    key(GLFW_KEY_RIGHT_BRACKET, 0, KeyAction::Repeat);
    key(GLFW_KEY_Z, 0);                                              // no command
    key(GLFW_KEY_Z, kModCtrl, KeyAction::Press, {.keyboard = true}); // typing in a field
    const std::vector<Command> expected = {
        {CommandKind::Undo},         {CommandKind::Redo},         {CommandKind::Redo},
        {CommandKind::FitView},      {CommandKind::ActualPixels}, {CommandKind::SelectBrush},
        {CommandKind::SelectEraser}, {CommandKind::BrushSmaller}, {CommandKind::BrushLarger}};
    EXPECT_EQ(tools.take_commands(), expected);
    EXPECT_TRUE(tools.take_commands().empty());
}

TEST_F(ToolControllerTest, UndoWaitsForTheStrokeAndFocusLossCommitsIt) {
    button(MouseButton::Left, KeyAction::Press, {600, 300});
    key(GLFW_KEY_Z, kModCtrl);
    EXPECT_TRUE(tools.take_commands().empty());
    tools.handle({.kind = InputEventKind::Focus, .focused = false}, free_ui);
    EXPECT_EQ(sink.ended, 1);
    EXPECT_FALSE(tools.painting());
}

TEST_F(ToolControllerTest, ADroppedFileIsOpened) {
    tools.handle({.kind = InputEventKind::Drop, .paths = {"/tmp/a.exr", "/tmp/b.exr"}}, free_ui);
    const std::vector<Command> expected = {{CommandKind::Open, "/tmp/a.exr"}};
    EXPECT_EQ(tools.take_commands(), expected);
}

} // namespace
} // namespace capriccio::app
