#pragma once
/// What the panels edit and show. Plain values; the App owns them.
#include <cstddef>
#include <map>
#include <optional>
#include <string>

#include "brush_state.h"
#include "capriccio/document/document.h"
#include "capriccio/geometry/geometry.h"
#include "cutout_tool.h"
#include "view_mode.h"
#include "view_transform.h"

namespace capriccio::app {

class HistoryList;

/// What the user set in the UI.
struct UiState {
    BrushState brush;
    ViewMode view_mode = ViewMode::Colour;
    bool show_open_dialog = false;  ///< opens the File > Open popup on the next frame
    std::string open_path{};        ///< the Open popup's text field
    std::string error_popup{};      ///< a message waiting to be shown in the error popup
    bool error_popup_shown = false; ///< the error popup was drawn in the last frame
    std::string error_title = "Could not open"; ///< the error popup's title
    std::string error_note{}; ///< its second line (default: the current document is unchanged)
    // The file dialogs and questions (file_popups.cpp).
    bool show_save_dialog = false;   ///< opens File > Save As on the next frame
    std::string save_path{};         ///< its text field
    bool show_export_dialog = false; ///< opens File > Export on the next frame
    std::string export_path{};       ///< its text field
    int export_bits = 8;             ///< PNG and TIFF: 8 or 16 bits per channel
    std::string unsaved_question{};  ///< non-empty: asks Save / Discard / Cancel with this text
    std::string recovery_question{}; ///< non-empty: asks Recover / Discard with this text
    bool file_popup_open = false;    ///< one of these was open in the last frame
    // File > Import model (import_job.cpp).
    bool show_import_dialog = false; ///< opens it on the next frame
    std::string import_path{};       ///< the model file
    int import_size[2] = {1920, 1080};
    bool import_shadows = false;
    /// Where some toolbox controls were drawn in the last frame, by label ("100%", "Fit",
    /// "Brush (B)", "Eraser (E)", "Fill (F)", "Undo", "Redo", "effect:NAME"): for tests that
    /// click them.
    std::map<std::string, ScreenRect> widgets{};
    Palette palette{};           ///< the presets the toolbox lists
    std::string palette_label{}; ///< where they came from, or why there are none
    CutoutSettings cutout{};     ///< the cut-out tool
    /// How far the toolbox could scroll in the last frame (0: everything shows).
    double toolbox_overflow = 0;
    // Edit > Tablet (tablet_panel.cpp).
    bool show_tablet_panel = false;
    std::optional<std::size_t> tablet_curve_drag{}; ///< the curve point being dragged
    ScreenRect tablet_panel_rect{};                 ///< where its window was drawn last
};

/// What the panels show about the application this frame.
struct PanelContext {
    const Document* document = nullptr;
    const Geometry* geometry = nullptr;
    std::string document_label{}; ///< the document's name, with " *" when it has unsaved changes
    bool dirty = false;           ///< it has changes not saved
    bool saving = false;          ///< a save is being written
    bool opening = false;         ///< a document is loading
    bool importing = false;       ///< a model is being rendered by the converter
    bool deriving = false;        ///< the geometry is being derived
    double zoom = 1;
    double frame_ms = 0;
    std::string pixel_text{}; ///< the pixel under the cursor, or empty
    std::string status{};     ///< the last message, shown in the info bar
    bool status_is_error = false;
    const HistoryList* history = nullptr; ///< the history panel's list
};

} // namespace capriccio::app
