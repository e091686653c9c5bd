#pragma once
/// The Capriccio desktop application: one window with the canvas view and its panels.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "autosave.h"
#include "background_job.h"
#include "canvas_texture.h"
#include "canvas_view.h"
#include "command.h"
#include "cutout_tool.h"
#include "document_painter.h"
#include "document_source.h"
#include "fill_task.h"
#include "history_panel.h"
#include "imgui_layer.h"
#include "input_event.h"
#include "model_import.h"
#include "panels.h"
#include "screenshot.h"
#include "tablet_input.h"
#include "tool_controller.h"
#include "ui_state.h"
#include "view_transform.h"
#include "window.h"

namespace capriccio::app {

struct AppOptions {
    /// The file to open; without one, the built-in sample `sample`.
    std::optional<std::filesystem::path> file{};
    std::string sample = "city";
    int width = 1280, height = 800; ///< window size, screen units
    bool vsync = true;              ///< off for scripts and tests: frames as fast as they go
    /// The brush palette the toolbox lists; without one, the default palette the project ships.
    std::optional<std::filesystem::path> palette{};
    /// The user's tablet settings; without, tablet::default_pen_settings_path().
    std::optional<std::filesystem::path> tablet_settings{};
};

/// Owns the window, the document and everything shown. Each `frame()` polls the window's input,
/// hands it to the tool controller (or Dear ImGui), carries out the commands, uploads what
/// changed and draws. Loading and deriving geometry run on worker threads; painting runs on the
/// UI thread. The accessors are for scripts and tests.
class App {
public:
    /// Opens the window (throws Error without a display or OpenGL 3.3) and starts opening the
    /// file or the sample.
    explicit App(const AppOptions& options);
    ~App();
    App(const App&) = delete;
    App& operator=(const App&) = delete;

    /// Runs frames until the window is closed.
    void run();
    /// One frame: input, commands, UI, upload, draw, swap.
    void frame();
    /// Runs frames until nothing is loading or deriving, at most `max_frames`; true when idle.
    bool run_until_idle(int max_frames = 3000);
    /// Runs one frame and returns its framebuffer, read before the swap.
    Screenshot capture_frame();
    /// Carries out `command` now, as a shortcut, menu or panel would.
    void execute(const Command& command);
    bool should_close() const noexcept { return m_window.should_close(); }
    bool busy() const noexcept {
        return m_open_job.running() || m_geometry_job.running() || m_fill_job.running() ||
               m_save_job.running() || m_export_job.running() || m_import.running();
    }
    /// A fill is running on its worker thread (the document must not be read meanwhile).
    bool filling() const noexcept { return m_fill_job.running(); }

    GLFWwindow* window_handle() const noexcept { return m_window.handle(); }
    const ViewTransform& view() const noexcept { return m_view; }
    const Layout& layout() const noexcept { return m_layout; }
    /// The open document; null until the first one has loaded.
    const Document* document() const noexcept { return m_document.get(); }
    const DocumentSource& document_source() const noexcept { return m_source; }
    const Geometry* geometry() const noexcept { return m_geometry.get(); }
    UiState& ui() noexcept { return m_ui; }
    const ToolController& tools() const noexcept { return m_tools; }
    const CanvasTexture& canvas_texture() const noexcept { return m_canvas_texture; }
    const CanvasView& canvas_view() const noexcept { return m_canvas_view; }
    /// Draws the whole canvas again on the next frame instead of what changed (tests compare
    /// the two).
    void redraw_canvas() noexcept { m_canvas_view.invalidate(); }
    const CutoutTool& cutout_tool() const noexcept { return m_cutout; }
    const HistoryList& history() const noexcept { return m_history; }
    /// The info bar's text about the pixel under the cursor (empty off the image).
    const std::string& pixel_text() const noexcept { return m_pixel_text; }
    const std::string& status() const noexcept { return m_status; }
    bool status_is_error() const noexcept { return m_status_is_error; }

    /// The document has changes that are not in its file (the title shows " *").
    bool dirty() const noexcept { return m_dirty; }
    /// The document's own file (.capriccio), where Save writes; empty until it has one.
    const std::filesystem::path& save_path() const noexcept { return m_save_path; }
    /// The autosave journal being written beside the document's file, or empty.
    std::filesystem::path journal() const { return m_autosave.path(); }
    bool saving() const noexcept { return m_save_job.running(); }
    /// The window's title: "Capriccio - NAME", " *" with unsaved changes.
    const std::string& title() const noexcept { return m_title; }

    /// Reads the palette the toolbox lists; a missing or broken one leaves the toolbox without
    /// presets and says why.
    void load_palette(const std::filesystem::path& path);
    /// Reads the tablet settings from `path` (where the Tablet panel saves them from then on);
    /// a broken file says why, once, and leaves the defaults (tablet_settings.cpp).
    void load_tablet_settings(const std::filesystem::path& path);
    const std::filesystem::path& tablet_settings_path() const noexcept { return m_tablet_file; }
    /// The pens (tests give it a mock bus).
    TabletInput& tablet() noexcept { return m_tablet; }

private:
    struct DerivedGeometry {
        std::shared_ptr<Document> document;
        Geometry geometry;
    };
    void start_open(DocumentSource source);
    void poll_jobs();
    void install(OpenedDocument opened);
    /// Sets the current effect's angle (or direction) to `degrees`, from a right drag.
    void train_direction(double degrees);
    /// Sets the Point parameter being picked to the surface under `at`, and restores the tool.
    void pick_point(const paint::StrokeSample& at);
    void set_status(std::string message, bool error);
    void update_pixel_text();
    void update_inspection();
    void draw_brush_cursor(); ///< brush_cursor.cpp
    // The modelling tools (model_tools.cpp).
    /// Gives `e` to the cut-out tool or the z-buffer brush's point picking; true when taken.
    bool model_tool_event(const InputEvent& e, const UiCapture& capture);
    void execute_model_command(const Command& command);
    /// Brings the cut-out preview up to date after the canvas changed in `changed`; returns the
    /// rectangle of the texture to upload again.
    Rect update_cutout_preview(const Rect& changed);
    void load_cutout_library();
    // Fills on a worker thread, with progress and Cancel (fill_job.cpp).
    void start_fill(glm::dvec2 image_point);
    void cancel_fill();
    void poll_fill();
    void draw_fill_progress();
    // Models rendered by the converter, then opened (import_job.cpp).
    void execute_import_command(const Command& command);
    void poll_import();
    void draw_import_progress();
    // Save, export, autosave and recovery (document_files.cpp).
    /// File shortcuts (Ctrl+S, Ctrl+Shift+S, Ctrl+Shift+E); keys while a file question is
    /// asked. True when taken.
    bool file_event(const InputEvent& e, const UiCapture& capture);
    /// Asks Save / Discard / Cancel before `command` (quit, open) loses unsaved changes; true
    /// when it was held back to ask.
    bool hold_for_unsaved(const Command& command);
    /// The window was asked to close: true when it may (else the close is taken back and the
    /// question asked).
    bool may_close();
    void execute_file_command(const Command& command);
    /// Once a frame: finished saves, the journal, the title, the save's progress, the dialogs.
    void file_frame();
    /// A document was installed: its journal (or the recovery question), its saved state.
    void start_autosave(OpenedDocument& opened);
    void begin_journal();
    void sync_journal();
    void start_save(const std::filesystem::path& path);
    void poll_save();
    void draw_save_progress();
    void export_to(const std::filesystem::path& path);
    void poll_export();
    void answer_unsaved(const std::string& answer);
    void answer_recovery(bool recover);
    /// The app closes: the journal goes when nothing is unsaved, else stays to be recovered.
    void close_autosave() noexcept;
    /// The document's name for the title and the toolbox, " *" when it has unsaved changes.
    std::string document_title() const;
    void show_file_error(const std::string& title, const std::string& message,
                         const std::string& note);
    /// Edit > Tablet: draws it, applies its edits and saves them (tablet_settings.cpp).
    void tablet_frame();
    void save_tablet_settings();
    void run_frame(bool capture);
    PanelContext panel_context() const;

    InputQueue m_input; ///< before the window: its callbacks point here until the window is gone
    Window m_window;
    ImGuiLayer m_imgui;
    CanvasView m_canvas_view;
    CanvasTexture m_canvas_texture;
    CanvasTexture m_inspection_texture;
    std::optional<ViewMode> m_inspection_shown; ///< what m_inspection_texture holds
    std::uint64_t m_inspection_revision = 0;    ///< the painter's revision it was made at

    UiState m_ui;
    ViewTransform m_view;
    Layout m_layout;
    DocumentPainter m_painter{m_ui.brush};
    ToolController m_tools{m_view, m_painter};
    TabletInput m_tablet;                ///< pens push into m_input, as the mouse does
    std::filesystem::path m_tablet_file; ///< the tablet settings' file
    std::string m_tablet_problem;        ///< why it could not be read or written, or empty

    std::shared_ptr<Document> m_document;
    DocumentSource m_source;
    std::shared_ptr<const Geometry> m_geometry;
    bool m_geometry_wanted = false;
    BackgroundJob<OpenedDocument> m_open_job;
    ModelImport m_import;
    double m_import_started = 0;
    BackgroundJob<DerivedGeometry> m_geometry_job;
    std::string m_opening_label;

    std::string m_pixel_text;
    std::string m_status;
    bool m_status_is_error = false;
    double m_last_frame_time = 0;
    double m_frame_ms = 0;
    Screenshot m_capture;

    CutoutTool m_cutout;
    bool m_cutout_dragging = false;
    glm::dvec2 m_cutout_drag_last{0.0};
    Rect m_cutout_hidden; ///< where the preview was shown and the canvas must come back
    HistoryList m_history;

    FillTask m_fill_job;
    std::uint64_t m_fill_seed = 0;
    double m_fill_started = 0;

    Autosave m_autosave;
    std::filesystem::path m_save_path;
    HistoryLine m_saved;            ///< the history as the document's file (or input) has it
    std::string m_saved_generation; ///< the file's generation (a journal's base)
    bool m_dirty = false;           ///< the applied history differs from m_saved
    std::uint64_t m_synced_revision = ~std::uint64_t(0);
    std::optional<Command> m_after_unsaved; ///< held back for the answer (and the save)
    bool m_unsaved_answered = false;        ///< the held command goes ahead without asking
    bool m_close_confirmed = false;         ///< quitting: unsaved changes may go
    std::optional<Command> m_deferred;      ///< a save or export asked for mid-stroke
    BackgroundJob<std::string> m_save_job;  ///< the new file's generation
    std::shared_ptr<Document> m_saving_document;
    std::filesystem::path m_saving_to;
    HistoryLine m_saving_line;
    JournalMark m_saving_mark;
    double m_save_started = 0;
    BackgroundJob<void> m_export_job; ///< writes a snapshot while painting goes on
    std::filesystem::path m_exporting_to;
    double m_export_started = 0;
    std::shared_ptr<Document> m_recovered; ///< the journal's work, while the question is asked
    std::string m_title;
};

} // namespace capriccio::app
