// The App's side of the modelling tools: the cut-out tool's clicks, drags, wheel and keys, its
// live preview in the canvas texture, and the z-buffer brush's plane points.
#include "app.h"
#include "capriccio/core/error.h"
#include "model_panels.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

namespace capriccio::app {
namespace {

constexpr float kWheelScaleStep = 1.1f; ///< per wheel step over the preview
constexpr float kRotateStep = 5;        ///< degrees per R
constexpr float kSlideStep = 0.25f;     ///< metres per arrow key on a wall

} // namespace

void App::load_cutout_library() {
    const std::filesystem::path folder =
        std::filesystem::path(CAPRICCIO_DATA_DIR) / "samples" / "cutouts";
    try {
        m_ui.cutout.library = read_cutout_index(folder);
        m_ui.cutout.library_label = fmt::format("{} cut-outs", m_ui.cutout.library.size());
    } catch (const Error& e) {
        m_ui.cutout.library.clear();
        m_ui.cutout.library_label = "No cut-outs: " + std::string(e.what());
    }
}

bool App::model_tool_event(const InputEvent& e, const UiCapture& capture) {
    const Tool tool = m_ui.brush.tool;
    const bool plain_key = e.kind == InputEventKind::Key && e.action == KeyAction::Press &&
                           !capture.keyboard && (e.mods & (kModCtrl | kModAlt | kModSuper)) == 0;
    if (plain_key && e.key == GLFW_KEY_C) {
        execute({.kind = CommandKind::SelectCutout});
        return true;
    }
    if (plain_key && e.key == GLFW_KEY_D) {
        execute({.kind = CommandKind::SelectDepthBrush});
        return true;
    }
    const bool on_canvas = m_document && !capture.mouse && m_view.viewport().contains(e.cursor) &&
                           !m_tools.space_held() && !m_tools.panning();
    const bool left_press = e.kind == InputEventKind::MouseButton &&
                            e.button == MouseButton::Left && e.action == KeyAction::Press;

    // While a fill runs the canvas takes no clicks, and Esc cancels it.
    if (m_fill_job.running()) {
        if (e.kind == InputEventKind::Key && e.key == GLFW_KEY_ESCAPE &&
            e.action == KeyAction::Press) {
            cancel_fill();
            return true;
        }
        if (left_press && on_canvas) {
            set_status("Wait for the fill to finish, or cancel it (Esc)", true);
            return true;
        }
    }
    if (tool == Tool::Fill && left_press && on_canvas) {
        start_fill(m_view.screen_to_image(e.cursor));
        return true;
    }
    if (tool == Tool::DepthBrush && left_press && on_canvas &&
        m_ui.brush.depth.plane_points.size() < depth_points_needed(m_ui.brush)) {
        const glm::dvec2 p = m_view.screen_to_image(e.cursor);
        m_ui.brush.depth.plane_points.push_back(p);
        const std::size_t need = depth_points_needed(m_ui.brush);
        const std::size_t have = m_ui.brush.depth.plane_points.size();
        set_status(have < need
                       ? fmt::format("Plane point {} of {} at {:.0f},{:.0f}", have, need, p.x, p.y)
                       : "The new plane is set: paint it in",
                   false);
        return true;
    }
    // [ and ] size the z-buffer brush (its radius is its own, in pixels).
    if (tool == Tool::DepthBrush && e.kind == InputEventKind::Key &&
        e.action != KeyAction::Release && !capture.keyboard &&
        (e.key == GLFW_KEY_LEFT_BRACKET || e.key == GLFW_KEY_RIGHT_BRACKET)) {
        float& r = m_ui.brush.depth.radius;
        r = std::clamp(e.key == GLFW_KEY_RIGHT_BRACKET ? r * kBrushSizeStep : r / kBrushSizeStep,
                       1.0f, 500.0f);
        return true;
    }
    if (tool != Tool::Cutout)
        return false;

    CutoutSettings& settings = m_ui.cutout;
    switch (e.kind) {
    case InputEventKind::MouseButton:
        if (e.button != MouseButton::Left)
            return false;
        if (e.action == KeyAction::Release) {
            const bool was = m_cutout_dragging;
            m_cutout_dragging = false;
            return was;
        }
        if (!on_canvas)
            return false;
        m_cutout_drag_last = m_view.screen_to_image(e.cursor);
        if (!m_cutout.active()) {
            std::string error;
            if (!m_cutout.begin(*m_document, m_cutout_drag_last, settings, error)) {
                set_status(error, true);
                return true;
            }
            set_status("Drag to move, wheel to scale, R to rotate; Enter commits, Esc cancels",
                       false);
        }
        m_cutout_dragging = true;
        return true;
    case InputEventKind::CursorMove:
        if (m_cutout_dragging) {
            const glm::dvec2 p = m_view.screen_to_image(e.cursor);
            m_cutout.move_by(p - m_cutout_drag_last);
            m_cutout_drag_last = p;
        }
        return false;
    case InputEventKind::Scroll: {
        if (!m_cutout.active() || capture.mouse)
            return false;
        // Over the preview the wheel scales it; elsewhere it zooms as ever.
        const Rect b = m_cutout.bounds();
        const glm::dvec2 p = m_view.screen_to_image(e.cursor);
        if (!(p.x >= b.x0 && p.x < b.x1 && p.y >= b.y0 && p.y < b.y1))
            return false;
        settings.scale =
            std::clamp(settings.scale * std::pow(kWheelScaleStep, float(e.scroll.y)), 0.05f, 20.0f);
        return true;
    }
    case InputEventKind::Key: {
        if (capture.keyboard || e.action == KeyAction::Release ||
            (e.mods & (kModCtrl | kModAlt | kModSuper)) != 0)
            return false;
        const bool shift = (e.mods & kModShift) != 0;
        switch (e.key) {
        case GLFW_KEY_ENTER:
        case GLFW_KEY_KP_ENTER:
            execute({.kind = CommandKind::CommitCutout});
            return true;
        case GLFW_KEY_ESCAPE:
            execute({.kind = CommandKind::CancelCutout});
            return true;
        case GLFW_KEY_R:
            settings.rotation_deg += shift ? -kRotateStep : kRotateStep;
            settings.rotation_deg = std::remainder(settings.rotation_deg, 360.0f);
            return true;
        case GLFW_KEY_LEFT:
        case GLFW_KEY_RIGHT: {
            const float sign = e.key == GLFW_KEY_RIGHT ? 1.0f : -1.0f;
            if (settings.stance == model::CutoutStance::Wall)
                settings.slide_m += sign * kSlideStep;
            else
                m_cutout.move_by({sign, 0});
            return true;
        }
        case GLFW_KEY_UP:
        case GLFW_KEY_DOWN:
            m_cutout.move_by({0, e.key == GLFW_KEY_DOWN ? 1.0 : -1.0});
            return true;
        default:
            return false;
        }
    }
    default:
        return false;
    }
}

void App::execute_model_command(const Command& command) {
    switch (command.kind) {
    case CommandKind::SelectCutout:
        m_ui.brush.tool = Tool::Cutout;
        if (!m_cutout.cutout())
            set_status("Choose a cut-out in the toolbox, then click where it stands", false);
        break;
    case CommandKind::SelectDepthBrush:
        m_ui.brush.tool = Tool::DepthBrush;
        break;
    case CommandKind::LoadCutout:
        try {
            m_cutout.set_cutout(load_cutout_file(command.argument, m_ui.cutout.open_height_m));
            m_ui.cutout.loaded = m_cutout.cutout()->name;
            m_ui.brush.tool = Tool::Cutout;
            set_status(fmt::format("Cut-out {} ({:.2f} m): click where it stands",
                                   m_cutout.cutout()->name, m_cutout.cutout()->height_m),
                       false);
        } catch (const Error& e) {
            set_status(e.what(), true);
        }
        break;
    case CommandKind::CommitCutout:
        if (m_cutout.active() && m_document) {
            m_cutout_hidden = m_cutout_hidden.united(m_cutout.bounds());
            const std::string name = m_cutout.cutout()->name;
            m_painter.apply(m_cutout.commit(m_ui.brush.colour));
            m_cutout_dragging = false;
            set_status("Placed " + name + " (Ctrl+Z takes it back)", false);
        }
        break;
    case CommandKind::CancelCutout:
        if (m_cutout.active()) {
            m_cutout_hidden = m_cutout_hidden.united(m_cutout.cancel());
            m_cutout_dragging = false;
            set_status("Cut-out cancelled", false);
        }
        break;
    case CommandKind::HistoryGoTo: {
        const std::size_t target = std::stoul(command.argument);
        // Each step is one undo or redo, so the panel's list stays in step.
        while (m_history.applied().size() > target && m_painter.undo())
            m_history.sync(m_document.get(), m_painter.revision());
        while (m_history.applied().size() < target && m_painter.redo())
            m_history.sync(m_document.get(), m_painter.revision());
        break;
    }
    default:
        break;
    }
}

Rect App::update_cutout_preview(const Rect& changed) {
    // The list comes back when the settings were reset (a test, a new UiState).
    if (m_ui.cutout.library.empty() && m_ui.cutout.library_label.empty())
        load_cutout_library();
    m_ui.cutout.loaded = m_cutout.cutout() ? m_cutout.cutout()->name : std::string();
    Rect upload = std::exchange(m_cutout_hidden, Rect{});
    if (m_cutout.active() && (m_ui.brush.tool != Tool::Cutout || !m_document))
        upload = upload.united(m_cutout.cancel());
    m_ui.cutout.previewing = m_cutout.active();
    if (!m_cutout.active())
        return upload;
    m_cutout.canvas_changed(*m_document, changed);
    std::string error;
    upload = upload.united(m_cutout.update(*m_document, m_ui.cutout, m_ui.brush.colour, error));
    if (!error.empty())
        set_status(error, true);
    return upload;
}

} // namespace capriccio::app
