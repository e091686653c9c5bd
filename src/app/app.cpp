#include "app.h"

#include "capriccio/core/error.h"
#include "capriccio/document/document_geometry.h"
#include "capriccio/effects/effect.h"
#include "capriccio/tablet/pen_settings_file.h"
#include "gl.h"
#include "glfw_callbacks.h"
#include "pixel_info.h"

#include <algorithm>
#include <cmath>
#include <new>
#include <utility>

#include <GLFW/glfw3.h>
#include <fmt/format.h>
#include <imgui.h>

namespace capriccio::app {
namespace {

Operation release_operation() {
    Operation op;
    op.kind = OperationKind::ReleaseAccumulation;
    return op;
}

} // namespace

App::App(const AppOptions& options)
    : m_window(options.width, options.height, "Capriccio", options.vsync),
      m_imgui(m_window.handle()) {
    install_input_callbacks(m_window.handle(), m_input);
    m_last_frame_time = glfwGetTime();
    load_cutout_library();
    load_palette(options.palette ? *options.palette
                                 : std::filesystem::path(CAPRICCIO_DATA_DIR) / "brushes" /
                                       "default.palette.json");
    load_tablet_settings(options.tablet_settings ? *options.tablet_settings
                                                 : tablet::default_pen_settings_path());
    if (options.file)
        start_open({.path = *options.file});
    else
        start_open({.sample = options.sample});
}

App::~App() {
    // Workers may still hold the document; let them finish before the GL objects go.
    m_fill_job.wait();
    m_open_job.wait();
    m_geometry_job.wait();
    m_save_job.wait();
    m_export_job.wait();
    close_autosave();
}

void App::run() {
    while (!should_close())
        frame();
}

bool App::run_until_idle(int max_frames) {
    // The first frame handles the queued input, which may start a job.
    frame();
    for (int i = 0; i < max_frames && (busy() || m_geometry_wanted); ++i)
        frame();
    // One more, so that what the jobs delivered is drawn.
    frame();
    return !busy();
}

Screenshot App::capture_frame() {
    run_frame(true);
    return std::exchange(m_capture, {});
}

void App::frame() {
    run_frame(false);
}

void App::run_frame(bool capture) {
    glfwPollEvents();
    for (const Command& c : m_tablet.pump(m_input, m_window.size()))
        execute(c);
    if (auto message = m_tablet.take_message())
        set_status(*message, false);
    poll_jobs();
    poll_fill();
    poll_import();
    const glm::dvec2 window = m_window.size();
    const glm::ivec2 framebuffer = m_window.framebuffer_size();
    m_imgui.begin_frame(m_input.state());
    m_input.end_frame();
    m_layout = layout_window(window, ImGui::GetFrameHeight());
    m_view.set_viewport(m_layout.canvas);

    const UiCapture capture_state{.mouse = popup_open() || ImGui::IsAnyItemActive(),
                                  .keyboard = ImGui::GetIO().WantTextInput};
    for (const InputEvent& e : m_input.take()) {
        // The Tablet window floats over the canvas: a press on it is not a stroke.
        const UiCapture capture_here{.mouse =
                                         capture_state.mouse || over_tablet_panel(m_ui, e.cursor),
                                     .keyboard = capture_state.keyboard};
        if (!file_event(e, capture_here) && !model_tool_event(e, capture_here))
            m_tools.handle(e, capture_here);
    }
    for (const Command& c : m_tools.take_commands())
        execute(c);
    m_painter.flush();
    if (const auto pick = m_painter.take_pick())
        pick_point(*pick);
    const bool filling = m_fill_job.running(); // the document is the worker's meanwhile
    if (!filling) {
        update_pixel_text();
        m_history.sync(m_document.get(), m_painter.revision());
    }

    std::vector<Command> commands;
    const PanelContext context = panel_context();
    draw_menu_bar(m_ui, context, commands);
    draw_toolbox(m_layout.toolbox, m_ui, context, commands);
    draw_info_bar(m_layout.info_bar, context);
    draw_popups(m_ui, context, commands);
    tablet_frame();
    draw_fill_progress();
    draw_import_progress();
    draw_brush_cursor();
    for (const Command& c : commands)
        execute(c);
    file_frame();

    if (auto message = m_painter.take_error())
        set_status(*message, true);
    if (m_document && !m_fill_job.running()) {
        // Only the tiles that changed are uploaded (a stroke's: those its new dabs wrote).
        Rect changed;
        for (const Rect& r : m_painter.take_changed_rects()) {
            changed = changed.united(r);
            m_canvas_texture.mark_dirty(r);
        }
        m_canvas_texture.mark_dirty(update_cutout_preview(changed));
        m_canvas_texture.upload(m_cutout.active() ? m_cutout.preview() : m_document->canvas());
    }
    if (!m_fill_job.running())
        update_inspection();
    const bool inspecting = m_ui.view_mode != ViewMode::Colour && m_inspection_shown;
    CanvasTexture& shown = inspecting ? m_inspection_texture : m_canvas_texture;
    m_canvas_view.draw(shown, m_view, window, framebuffer, inspecting);
    m_imgui.end_frame();
    if (capture)
        m_capture = read_framebuffer(framebuffer.x, framebuffer.y);
    m_window.swap_buffers();

    const double now = glfwGetTime();
    m_frame_ms = 0.9 * m_frame_ms + 0.1 * (now - m_last_frame_time) * 1000.0;
    m_last_frame_time = now;
}

void App::execute(const Command& command) {
    if (hold_for_unsaved(command))
        return;
    switch (command.kind) {
    case CommandKind::Undo:
        m_painter.undo();
        break;
    case CommandKind::Redo:
        m_painter.redo();
        break;
    case CommandKind::FitView:
        m_view.fit();
        break;
    case CommandKind::ActualPixels:
        m_view.actual_pixels();
        break;
    case CommandKind::ZoomIn:
        m_view.zoom_steps(m_view.viewport().centre(), 2);
        break;
    case CommandKind::ZoomOut:
        m_view.zoom_steps(m_view.viewport().centre(), -2);
        break;
    case CommandKind::SelectBrush:
        m_ui.brush.tool = Tool::Brush;
        break;
    case CommandKind::SelectEraser:
        m_ui.brush.tool = Tool::Eraser;
        break;
    case CommandKind::SelectFill:
        m_ui.brush.tool = Tool::Fill;
        break;
    case CommandKind::TrainDirection:
        train_direction(std::stod(command.argument));
        break;
    case CommandKind::PickPoint:
        if (m_ui.brush.tool != Tool::PickPoint)
            m_ui.brush.tool_before_pick = m_ui.brush.tool;
        m_ui.brush.tool = Tool::PickPoint;
        m_ui.brush.picking = command.argument;
        set_status("Click the surface for " + command.argument, false);
        break;
    case CommandKind::BrushSmaller:
        scale_brush(m_ui.brush, 1 / kBrushSizeStep);
        break;
    case CommandKind::BrushLarger:
        scale_brush(m_ui.brush, kBrushSizeStep);
        break;
    case CommandKind::Open:
        start_open({.path = command.argument});
        break;
    case CommandKind::OpenSample:
        start_open({.sample = command.argument});
        break;
    case CommandKind::ShowOpenDialog:
        m_ui.show_open_dialog = true;
        break;
    case CommandKind::ShowImportDialog:
    case CommandKind::ImportModel:
    case CommandKind::CancelImport:
        execute_import_command(command);
        break;
    case CommandKind::ReleaseAccumulation:
        m_painter.apply(release_operation());
        break;
    case CommandKind::Quit:
        m_window.request_close();
        break;
    case CommandKind::SelectCutout:
    case CommandKind::SelectDepthBrush:
    case CommandKind::LoadCutout:
    case CommandKind::CommitCutout:
    case CommandKind::CancelCutout:
    case CommandKind::HistoryGoTo:
        execute_model_command(command);
        break;
    case CommandKind::Save:
    case CommandKind::ShowSaveAsDialog:
    case CommandKind::SaveAs:
    case CommandKind::ShowExportDialog:
    case CommandKind::Export:
    case CommandKind::AnswerUnsaved:
    case CommandKind::AnswerRecovery:
        execute_file_command(command);
        break;
    }
}

void App::start_open(DocumentSource source) {
    if (m_open_job.running()) {
        set_status("Still opening " + m_opening_label + "; try again when it is open", true);
        return;
    }
    m_opening_label = source.label();
    set_status("Opening " + m_opening_label + "...", false);
    m_open_job.start([source = std::move(source)] { return open_document(source); });
}

void App::poll_jobs() {
    if (m_open_job.ready()) {
        std::optional<OpenedDocument> opened;
        const auto failure = error_of([&] { opened = m_open_job.take(); });
        if (failure) {
            m_ui.error_popup = *failure;
            set_status(*failure, true);
        } else if (const auto refused = error_of([&] { install(std::move(*opened)); })) {
            m_ui.error_popup = *refused;
            set_status(*refused, true);
        }
    }
    if (m_geometry_job.ready()) {
        std::optional<DerivedGeometry> derived;
        if (const auto failure = error_of([&] { derived = m_geometry_job.take(); }))
            set_status("Geometry: " + *failure, true);
        else if (derived->document == m_document) {
            m_geometry = std::make_shared<const Geometry>(std::move(derived->geometry));
            attach_geometry(*m_document, m_geometry);
            m_inspection_shown.reset();
            if (!m_status_is_error)
                set_status("Opened " + m_source.label(), false);
        }
    }
    if (m_geometry_wanted && !m_geometry_job.running() && m_document) {
        m_geometry_wanted = false;
        m_geometry_job.start([document = m_document] {
            return DerivedGeometry{document, derive_document_geometry(*document)};
        });
    }
}

void App::load_palette(const std::filesystem::path& path) {
    try {
        PaletteRead read = read_palette(path);
        m_ui.palette = std::move(read.palette);
        m_ui.palette_label =
            fmt::format("{} ({} presets)",
                        m_ui.palette.name.empty() ? path.filename().string() : m_ui.palette.name,
                        m_ui.palette.presets.size());
        if (!read.warnings.empty())
            set_status(read.warnings.front(), true);
    } catch (const Error& e) {
        // The app works without presets; the reason is shown where they would be.
        m_ui.palette = {};
        m_ui.palette_label = "No presets: " + std::string(e.what());
        set_status(e.what(), true);
    }
}

void App::train_direction(double degrees) {
    BrushState& b = m_ui.brush;
    const effects::EffectInfo* effect = effects::find_effect(b.effect);
    for (const char* key : {"angle", "direction"})
        for (const effects::ParamSpec& spec :
             effect ? effect->params : std::vector<effects::ParamSpec>{})
            if (spec.key == key && spec.type == effects::ParamType::Number) {
                b.effect_params[b.effect].set(spec.key, std::clamp(degrees, spec.min, spec.max));
                set_status(fmt::format("Trained {} {}: {:.1f} deg", b.effect, spec.key, degrees),
                           false);
                return;
            }
    set_status("The " + b.effect + " effect has no direction to train", false);
}

void App::pick_point(const paint::StrokeSample& at) {
    BrushState& b = m_ui.brush;
    b.tool = b.tool_before_pick;
    const int x = int(std::floor(at.x)), y = int(std::floor(at.y));
    const Plane<float>& depth = m_document->depth();
    if (x < 0 || y < 0 || x >= depth.width() || y >= depth.height() ||
        !std::isfinite(depth.at(x, y))) {
        set_status("No surface there to pick for " + b.picking, true);
        return;
    }
    const glm::dvec3 p = m_document->input().camera.pixel_centre_world(x, y, depth.at(x, y));
    b.effect_params[b.effect].set(b.picking, p);
    set_status(
        fmt::format("{} = {:.3f}, {:.3f}, {:.3f} (pixel {}, {})", b.picking, p.x, p.y, p.z, x, y),
        false);
}

void App::install(OpenedDocument opened) {
    const int w = opened.document->canvas().width(), h = opened.document->canvas().height();
    // The texture first: an image too large for this OpenGL leaves the current document open.
    CanvasTexture texture;
    texture.allocate(w, h);
    m_tools.release_all();
    m_cutout.cancel();
    m_cutout_hidden = {};
    m_canvas_texture = std::move(texture);
    m_document = std::move(opened.document);
    m_source = std::move(opened.source);
    m_painter.set_document(m_document.get());
    m_geometry.reset();
    // A document file comes with its geometry, as its history modelled it.
    m_geometry_wanted = !m_document->geometry();
    m_inspection_shown.reset();
    if (needs_geometry(m_ui.view_mode))
        m_ui.view_mode = ViewMode::Colour;
    m_view.set_image_size(w, h);
    // The title says when the document is fully ready (scripts driving the window wait for it):
    // file_frame() sets it.
    std::string message =
        "Opened " + m_source.label() + (m_geometry_wanted ? "; deriving geometry..." : "");
    if (!opened.warnings.empty())
        message += " (" + opened.warnings.front() +
                   (opened.warnings.size() > 1 ? " and more warnings)" : ")");
    set_status(std::move(message), false);
    start_autosave(opened);
}

void App::set_status(std::string message, bool error) {
    m_status = std::move(message);
    m_status_is_error = error;
}

void App::update_pixel_text() {
    m_pixel_text.clear();
    const glm::dvec2 cursor = m_input.state().cursor;
    if (!m_document || !m_view.viewport().contains(cursor) || over_tablet_panel(m_ui, cursor))
        return;
    if (const auto info =
            pixel_info(*m_document, m_document->geometry(), m_view.screen_to_image(cursor)))
        m_pixel_text = format_pixel_info(*info);
}

void App::update_inspection() {
    const ViewMode mode = m_ui.view_mode;
    // A step of the history (a modelling operation changes depth, materials and geometry; undo
    // takes one back) remakes the view.
    if (mode == ViewMode::Colour || !m_document ||
        (m_inspection_shown == mode && m_inspection_revision == m_painter.revision()))
        return;
    if (needs_geometry(mode) && !m_document->geometry()) {
        m_inspection_shown.reset();
        return;
    }
    const auto failure = error_of([&] {
        const Plane<Rgba> image = view_mode_image(mode, m_document->input(), m_document->depth(),
                                                  m_document->material(), m_document->geometry());
        if (m_inspection_texture.width() != image.width() ||
            m_inspection_texture.height() != image.height())
            m_inspection_texture.allocate(image.width(), image.height());
        m_inspection_texture.mark_all_dirty();
        m_inspection_texture.upload(image);
        m_inspection_shown = mode;
        m_inspection_revision = m_painter.revision();
    });
    if (failure) {
        set_status(*failure, true);
        m_ui.view_mode = ViewMode::Colour;
    }
}

PanelContext App::panel_context() const {
    return {.document = m_fill_job.running() ? nullptr : m_document.get(),
            .geometry = m_document ? m_document->geometry() : nullptr,
            .document_label = document_title(),
            .dirty = m_dirty,
            .saving = m_save_job.running(),
            .opening = m_open_job.running(),
            .importing = m_import.running(),
            .deriving = m_geometry_job.running() || m_geometry_wanted,
            .zoom = m_view.zoom(),
            .frame_ms = m_frame_ms,
            .pixel_text = m_pixel_text,
            .status = m_status,
            .status_is_error = m_status_is_error,
            .history = &m_history};
}

} // namespace capriccio::app
