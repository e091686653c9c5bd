#pragma once
/// Turns input events over the canvas into navigation, strokes and commands.
#include <vector>

#include "command.h"
#include "input_event.h"
#include "stroke_sink.h"
#include "view_transform.h"

namespace capriccio::app {

/// What the UI holds this frame, so that the canvas leaves those events alone.
struct UiCapture {
    bool mouse = false;    ///< a popup is open or a widget is being dragged
    bool keyboard = false; ///< a text field has the keyboard
};

/// The canvas's input handling (one per window). Mouse presses inside the view's viewport start a
/// drag that keeps every move and the release, wherever they go:
/// - left: a stroke (to the StrokeSink); with space held, a pan;
/// - middle: a pan; wheel: zoom about the cursor; right: "trains" the tool: the drag's direction
///   becomes the current effect's angle (hatching lines, marks), as in Piranesi.
/// Shortcuts (Photoshop / Krita): Ctrl+Z undo, Ctrl+Shift+Z and Ctrl+Y redo, Ctrl+0 fit, Ctrl+1
/// 100 %, Ctrl+= / Ctrl+- zoom, Ctrl+O open, Ctrl+Q quit, B brush, E eraser, F fill, [ and ] brush
/// size. A file dropped on the window is opened.
class ToolController {
public:
    /// `view` and `sink` must outlive the controller.
    ToolController(ViewTransform& view, StrokeSink& sink) : m_view(view), m_sink(sink) {}

    /// Handles one event; `capture` says what the UI holds.
    void handle(const InputEvent& event, const UiCapture& capture);
    /// The commands produced since the last call, in order.
    std::vector<Command> take_commands();
    /// Ends a drag (committing a stroke), as when the window loses focus.
    void release_all();

    bool painting() const noexcept { return m_drag == Drag::Paint; }
    bool panning() const noexcept { return m_drag == Drag::Pan; }
    bool space_held() const noexcept { return m_space; }

private:
    enum class Drag { None, Pan, Paint, Train };
    void on_button(const InputEvent& e, const UiCapture& capture);
    void on_move(const InputEvent& e);
    void on_key(const InputEvent& e, const UiCapture& capture);
    paint::StrokeSample sample_at(const InputEvent& e) const noexcept;
    /// A right drag ended at `end`: its direction trains the tool.
    void train(glm::dvec2 end);

    ViewTransform& m_view;
    StrokeSink& m_sink;
    std::vector<Command> m_commands;
    Drag m_drag = Drag::None;
    MouseButton m_drag_button = MouseButton::Left;
    glm::dvec2 m_last{0.0};
    glm::dvec2 m_drag_start{0.0};
    double m_stroke_start = 0;
    bool m_space = false;
};

} // namespace capriccio::app
