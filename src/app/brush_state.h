#pragma once
/// The brush the toolbox edits, and the document operation a stroke with it becomes.
#include <cstdint>
#include <vector>

#include "capriccio/core/colour.h"
#include "capriccio/core/rect.h"
#include "capriccio/document/document.h"
#include "capriccio/document/operation.h"
#include "capriccio/paint/brush.h"
#include "capriccio/paint/lock.h"
#include "capriccio/paint/paint_mode.h"

namespace capriccio::app {

enum class Tool { Brush, Eraser };

/// Everything a stroke takes from the toolbox. Plain value.
struct BrushState {
    Tool tool = Tool::Brush;
    paint::Brush brush{.radius = 12, .hardness = 0.8f, .opacity = 1, .spacing = 0.1f};
    Rgb colour{0.60f, 0.12f, 0.05f};                   ///< scene-linear
    paint::PaintMode mode = paint::PaintMode::Gouache; ///< for the brush; the eraser erases
    paint::LockSpec locks;
    bool operator==(const BrushState&) const = default;
};

/// The radius step of [ and ].
inline constexpr float kBrushSizeStep = 1.25f;
/// Radius limits in pixels (paper) and scene units (perspective).
inline constexpr float kMinPaperRadius = 0.5f, kMaxPaperRadius = 1000;
inline constexpr float kMinPerspectiveRadius = 0.001f, kMaxPerspectiveRadius = 100;

/// Multiplies the radius by `factor`, within its space's limits.
void scale_brush(BrushState& state, float factor) noexcept;

/// The stroke operation for `samples` with the brush of `state`.
Operation stroke_operation(const BrushState& state, std::vector<paint::StrokeSample> samples,
                           std::uint64_t seed);

/// A rectangle holding every pixel `op` may change on `document`'s canvas (clipped to it): the
/// stroke's samples grown by the largest dab for paper strokes, the whole image where the
/// footprint is not known beforehand (perspective strokes, fills), empty for operations that
/// do not paint (checkpoints, releases).
Rect operation_bounds(const Operation& op, int width, int height);

} // namespace capriccio::app
