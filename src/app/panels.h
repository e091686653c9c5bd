#pragma once
/// The Dear ImGui panels around the canvas: menu bar, toolbox, info bar and the popups.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "capriccio/tablet/pen_mapping.h"
#include "capriccio/tablet/tablet_transport.h"
#include "command.h"
#include "ui_state.h"
#include "view_transform.h"

namespace capriccio::app {

/// The window's layout for one frame, in window coordinates.
struct Layout {
    ScreenRect menu_bar, toolbox, canvas, info_bar;
};

/// Width of the toolbox, screen units.
inline constexpr double kToolboxWidth = 300;

/// Splits a window of `size` around the canvas; `line_height` is ImGui's frame height.
Layout layout_window(glm::dvec2 size, double line_height) noexcept;

/// The main menu bar: File, Edit, View.
void draw_menu_bar(UiState& ui, const PanelContext& context, std::vector<Command>& commands);
/// The toolbox: document, view, tool, brush, locks, history.
void draw_toolbox(const ScreenRect& area, UiState& ui, const PanelContext& context,
                  std::vector<Command>& commands);
/// Remembers where the last ImGui item was drawn, under `label` (UiState::widgets).
void note_widget(UiState& ui, const std::string& label);

/// What a long job's window over the canvas shows (progress_overlay.cpp).
struct ProgressOverlay {
    const char* id;     ///< the ImGui window's id ("##fill progress")
    std::string title;  ///< "Filling with fog: 1.2 s"
    std::string detail; ///< a second, dimmer line (the converter's last), or empty
    double seconds = 0; ///< since the job began: the bar sweeps with it
    bool can_cancel = true;
    const char* cancel_label = "Cancel (Esc)";
    std::string widget; ///< the Cancel button's name for note_widget
};
/// Draws it; true when Cancel was clicked.
bool progress_overlay(UiState& ui, const ScreenRect& canvas, const ProgressOverlay& overlay);
/// The toolbox's effect list and the current effect's parameters.
void effect_section(UiState& ui, std::vector<Command>& commands);
/// The line under the canvas: the pixel under the cursor, then the status message.
void draw_info_bar(const ScreenRect& area, const PanelContext& context);
/// The Open popup and the error popup.
void draw_popups(UiState& ui, const PanelContext& context, std::vector<Command>& commands);
/// File > Save As and Export, the unsaved-changes and the recovery questions (file_popups.cpp).
void draw_file_popups(UiState& ui, const PanelContext& context, std::vector<Command>& commands);
/// True while a popup (menu or modal) is open: the canvas then leaves the mouse alone.
bool popup_open() noexcept;

/// What the Tablet window shows about the tablets (tablet_panel.cpp).
struct TabletPanelInfo {
    std::vector<std::pair<tablet::TabletDeviceInfo, tablet::PenCapabilities>> tablets{};
    std::string situation{};           ///< the tablets' last news: why none is in use...
    std::string udev_rule{};           ///< the shipped rule that gives access to tablets
    std::optional<float> pen_pressure; ///< the pen's pressure now, before the curve
    std::string settings_file{};       ///< where the settings are saved
    std::string settings_problem{};    ///< why they could not be read or saved, or empty
};
/// How the Tablet window changed the settings this frame.
enum class TabletEdit {
    None,
    Live, ///< a point is being dragged: apply, save when it is let go
    Done, ///< apply and save
};
/// Edit > Tablet, while ui.show_tablet_panel: the tablet in use, the pressure curve editor, the
/// side buttons' bindings and the aspect ratio, editing `settings`.
TabletEdit draw_tablet_panel(UiState& ui, const TabletPanelInfo& info,
                             tablet::PenMappingSettings& settings);
/// True when `cursor` is over the Tablet window (the canvas then leaves the mouse alone).
bool over_tablet_panel(const UiState& ui, glm::dvec2 cursor) noexcept;

} // namespace capriccio::app
