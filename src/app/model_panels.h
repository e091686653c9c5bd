#pragma once
/// The toolbox sections of the modelling tools: the cut-out tool and the z-buffer brush.
#include <vector>

#include "command.h"
#include "ui_state.h"

namespace capriccio::app {

/// The radio buttons "Cut-out (C)" and "Z-brush (D)", beside the painting tools.
void model_tool_buttons(UiState& ui, std::vector<Command>& commands);
/// The cut-out tool: the project's cut-outs, Open file, stance, colour, size, rotation, slide,
/// shadow, and Commit / Cancel for the placement being previewed.
void cutout_section(UiState& ui, std::vector<Command>& commands);
/// The z-buffer brush: mode, radius, the plane points picked, material, exposed colour.
void depth_brush_section(UiState& ui, const PanelContext& context);

/// The number of plane points the z-buffer brush needs before it strokes (0 unless NewPlane).
std::size_t depth_points_needed(const BrushState& brush) noexcept;

} // namespace capriccio::app
