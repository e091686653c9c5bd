#include "tool_controller.h"

#include <GLFW/glfw3.h>

#include <cmath>
#include <utility>

#include <fmt/format.h>

namespace capriccio::app {

void ToolController::handle(const InputEvent& e, const UiCapture& capture) {
    switch (e.kind) {
    case InputEventKind::CursorMove:
        on_move(e);
        break;
    case InputEventKind::MouseButton:
        on_button(e, capture);
        break;
    case InputEventKind::Scroll:
        if (!capture.mouse && m_view.viewport().contains(e.cursor))
            m_view.zoom_steps(e.cursor, e.scroll.y);
        break;
    case InputEventKind::Key:
        on_key(e, capture);
        break;
    case InputEventKind::Drop:
        if (!e.paths.empty())
            m_commands.push_back({.kind = CommandKind::Open, .argument = e.paths.front()});
        break;
    case InputEventKind::Focus:
        if (!e.focused) {
            release_all();
            m_space = false;
        }
        break;
    case InputEventKind::Char:
        break;
    }
}

std::vector<Command> ToolController::take_commands() {
    return std::exchange(m_commands, {});
}

void ToolController::release_all() {
    if (m_drag == Drag::Paint)
        m_sink.end_stroke();
    m_drag = Drag::None;
}

paint::StrokeSample ToolController::sample_at(const InputEvent& e) const noexcept {
    const glm::dvec2 p = m_view.screen_to_image(e.cursor);
    // A mouse's events carry full pressure (curves give their 1.0 value); a pen's its own.
    return {
        .x = float(p.x), .y = float(p.y), .pressure = e.pressure, .time = e.time - m_stroke_start};
}

void ToolController::on_button(const InputEvent& e, const UiCapture& capture) {
    if (e.action == KeyAction::Release) {
        if (m_drag != Drag::None && e.button == m_drag_button) {
            if (m_drag == Drag::Paint)
                m_sink.end_stroke();
            if (m_drag == Drag::Train)
                train(e.cursor);
            m_drag = Drag::None;
        }
        return;
    }
    if (m_drag != Drag::None || capture.mouse || !m_view.viewport().contains(e.cursor))
        return;
    m_last = m_drag_start = e.cursor;
    m_drag_button = e.button;
    if (e.button == MouseButton::Middle || (e.button == MouseButton::Left && m_space)) {
        m_drag = Drag::Pan;
    } else if (e.button == MouseButton::Left) {
        m_drag = Drag::Paint;
        m_stroke_start = e.time;
        m_sink.begin_stroke(sample_at(e));
    } else if (e.button == MouseButton::Right) {
        m_drag = Drag::Train;
    }
}

void ToolController::train(glm::dvec2 end) {
    const glm::dvec2 d = end - m_drag_start;
    if (d.x * d.x + d.y * d.y < 16) // a click, not a direction
        return;
    // Counter-clockwise from horizontal as the eye sees it (window y runs down); lines have no
    // sense, so the angle is folded into (-90, 90].
    double angle = std::atan2(-d.y, d.x) * 180.0 / 3.14159265358979323846;
    if (angle > 90)
        angle -= 180;
    if (angle <= -90)
        angle += 180;
    m_commands.push_back(
        {.kind = CommandKind::TrainDirection, .argument = fmt::format("{:.2f}", angle)});
}

void ToolController::on_move(const InputEvent& e) {
    if (m_drag == Drag::Pan)
        m_view.pan_by(e.cursor - m_last);
    else if (m_drag == Drag::Paint)
        m_sink.add_sample(sample_at(e));
    m_last = e.cursor;
}

void ToolController::on_key(const InputEvent& e, const UiCapture& capture) {
    // Space is tracked even while a text field types, so that it is never left stuck down.
    if (e.key == GLFW_KEY_SPACE && e.action != KeyAction::Repeat) {
        m_space = e.action == KeyAction::Press && !capture.keyboard;
        return;
    }
    if (capture.keyboard || e.action == KeyAction::Release)
        return;
    const bool ctrl = (e.mods & kModCtrl) != 0;
    const bool shift = (e.mods & kModShift) != 0;
    const bool repeat = e.action == KeyAction::Repeat;
    auto command = [&](CommandKind kind) { m_commands.push_back({.kind = kind}); };
    if (ctrl) {
        if (repeat && e.key != GLFW_KEY_Z && e.key != GLFW_KEY_Y)
            return;
        // Undo and redo wait for the stroke in progress: they would fight over the document.
        if (m_drag == Drag::Paint && (e.key == GLFW_KEY_Z || e.key == GLFW_KEY_Y))
            return;
        switch (e.key) {
        case GLFW_KEY_Z:
            command(shift ? CommandKind::Redo : CommandKind::Undo);
            break;
        case GLFW_KEY_Y:
            command(CommandKind::Redo);
            break;
        case GLFW_KEY_0:
        case GLFW_KEY_KP_0:
            command(CommandKind::FitView);
            break;
        case GLFW_KEY_1:
        case GLFW_KEY_KP_1:
            command(CommandKind::ActualPixels);
            break;
        case GLFW_KEY_EQUAL:
        case GLFW_KEY_KP_ADD:
            command(CommandKind::ZoomIn);
            break;
        case GLFW_KEY_MINUS:
        case GLFW_KEY_KP_SUBTRACT:
            command(CommandKind::ZoomOut);
            break;
        case GLFW_KEY_O:
            command(CommandKind::ShowOpenDialog);
            break;
        case GLFW_KEY_Q:
            command(CommandKind::Quit);
            break;
        default:
            break;
        }
        return;
    }
    if (e.mods & (kModAlt | kModSuper))
        return;
    switch (e.key) {
    case GLFW_KEY_B:
        if (!repeat)
            command(CommandKind::SelectBrush);
        break;
    case GLFW_KEY_E:
        if (!repeat)
            command(CommandKind::SelectEraser);
        break;
    case GLFW_KEY_F:
        if (!repeat)
            command(CommandKind::SelectFill);
        break;
    case GLFW_KEY_LEFT_BRACKET:
        command(CommandKind::BrushSmaller);
        break;
    case GLFW_KEY_RIGHT_BRACKET:
        command(CommandKind::BrushLarger);
        break;
    default:
        break;
    }
}

} // namespace capriccio::app
