#pragma once
/// The brush the toolbox edits, and the document operation a stroke with it becomes.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "capriccio/core/colour.h"
#include "capriccio/core/rect.h"
#include "capriccio/document/document.h"
#include "capriccio/document/operation.h"
#include "capriccio/document/palette.h"
#include "capriccio/effects/parameter.h"
#include "capriccio/paint/brush.h"
#include "capriccio/paint/lock.h"
#include "capriccio/paint/paint_mode.h"

namespace capriccio::app {

enum class Tool {
    Brush,      ///< strokes with the current effect
    Eraser,     ///< strokes back to the input
    Fill,       ///< a click fills what the locks select there with the current effect
    PickPoint,  ///< a click sets the Point parameter `BrushState::picking`, then the tool returns
    Cutout,     ///< a click places the chosen cut-out (cutout_tool.h)
    DepthBrush, ///< strokes paint depth: the z-buffer brush (`BrushState::depth`)
};

/// Everything a stroke takes from the toolbox. Plain value.
struct BrushState {
    Tool tool = Tool::Brush;
    paint::Brush brush{.radius = 12, .hardness = 0.8f, .opacity = 1, .spacing = 0.1f};
    Rgb colour{0.60f, 0.12f, 0.05f};                   ///< scene-linear
    paint::PaintMode mode = paint::PaintMode::Gouache; ///< for the brush; the eraser erases
    paint::LockSpec locks;
    std::string effect = "colour"; ///< the effect of the brush and the fill
    /// What the user set for each effect (keys left out take their defaults).
    std::map<std::string, effects::EffectParams> effect_params{};
    float fill_opacity = 1;
    /// The paper grain the paint catches (ColourSpec's grain fields; the rest unused).
    ColourSpec grain{};
    std::string picking{}; ///< PickPoint: the parameter a click sets
    Tool tool_before_pick = Tool::Brush;
    /// The z-buffer brush; its plane points are picked by clicks before the strokes.
    model::DepthStrokeSpec depth{};
    bool depth_vertical = false; ///< NewPlane through two ground points, not three points
    bool operator==(const BrushState&) const = default;
};

/// Takes every tool setting of `preset`: effect, parameters, colour, brush, mode, locks, grain.
/// The tool stays (a preset is a way of painting, not a tool), except that the eraser becomes
/// the brush.
void apply_preset(BrushState& state, const ToolPreset& preset);

/// The parameters the user set for the current effect.
const effects::EffectParams& current_params(const BrushState& state);

/// The fill operation of a click at image pixel coordinates (x, y).
Operation fill_operation(const BrushState& state, float x, float y, std::uint64_t seed);

/// The radius step of [ and ].
inline constexpr float kBrushSizeStep = 1.25f;
/// Radius limits in pixels (paper) and scene units (perspective).
inline constexpr float kMinPaperRadius = 0.5f, kMaxPaperRadius = 1000;
inline constexpr float kMinPerspectiveRadius = 0.001f, kMaxPerspectiveRadius = 100;

/// Multiplies the radius by `factor`, within its space's limits.
void scale_brush(BrushState& state, float factor) noexcept;

/// The stroke operation for `samples` with the brush of `state` (a DepthStroke with the
/// z-buffer brush).
Operation stroke_operation(const BrushState& state, std::vector<paint::StrokeSample> samples,
                           std::uint64_t seed);

/// A rectangle holding every pixel `op` may change on `document`'s canvas (clipped to it): the
/// stroke's samples grown by the largest dab for paper strokes, the whole image where the
/// footprint is not known beforehand (perspective strokes, fills), empty for operations that
/// do not paint (checkpoints, releases).
Rect operation_bounds(const Operation& op, int width, int height);

} // namespace capriccio::app
