#pragma once
/// The z-buffer brush: paints depth instead of colour. It extends a plane of the model into the
/// pixels it covers, lays in a new plane, or pushes them back to the background (a ruin).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "capriccio/core/rect.h"
#include "capriccio/model/model_target.h"
#include "capriccio/paint/stroke.h"

namespace capriccio::model {

enum class DepthBrushMode {
    ExtendPlane, ///< the plane under the stroke's first pixel, into every pixel covered
    NewPlane,    ///< the plane through `plane_points`, into every pixel covered
    Background,  ///< depth +inf and material 0: demolition
};

/// The colour of pixels the brush pushes back to the background.
enum class ExposedColour {
    Keep,       ///< left as painted, for the artist to paint over
    Background, ///< the input's background colour (its sky, row by row)
};

struct DepthStrokeSpec {
    DepthBrushMode mode = DepthBrushMode::ExtendPlane;
    float radius = 8; ///< brush radius, picture pixels, > 0 (hard edged: depth is not blended)
    /// NewPlane: three picture pixels on surfaces (the plane through their points), or two on the
    /// ground (the vertical plane through them).
    std::vector<glm::dvec2> plane_points;
    /// The material written: empty takes the extended plane's (ExtendPlane) or "New plane".
    std::string material;
    ExposedColour exposed = ExposedColour::Keep;
    bool operator==(const DepthStrokeSpec&) const = default;
};

/// The name of the material the stroke adds to the table, or empty when it reuses the material
/// under its first pixel (ExtendPlane without a name) or writes none (Background).
std::string depth_stroke_material(const DepthStrokeSpec& spec);

/// The plane the stroke lays in (ExtendPlane, NewPlane). Throws ParameterError for a first pixel
/// with no surface, too few or collinear points, or ground points without a surface.
WorldPlane depth_stroke_plane(const ModelView& target, const DepthStrokeSpec& spec,
                              std::span<const paint::StrokeSample> samples);

/// What a depth stroke writes into every pixel it covers, resolved from its first sample before
/// any pixel changes. Coverage is a union of segments and a covered pixel receives the same
/// values whichever segment covers it, so a stroke applied a piece at a time as its samples
/// arrive (the app's z-buffer brush) writes what the whole stroke writes at once.
struct DepthStrokeFill {
    bool demolish = false;
    WorldPlane plane;
    std::uint32_t material = 0;
    std::vector<Rgba> sky; ///< per row, the colour of exposed background; empty: kept
};

/// Resolves the stroke along `samples` (only its first sample is read): the plane, the material
/// (`material_id`; 0 takes the material under the first pixel for ExtendPlane) and, for
/// ExposedColour::Background, the input's background colours. Throws ParameterError (before
/// anything is written) for a bad spec or no samples.
DepthStrokeFill resolve_depth_stroke(const ModelTarget& target, const EPix& input,
                                     const DepthStrokeSpec& spec,
                                     std::span<const paint::StrokeSample> samples,
                                     std::uint32_t material_id);

/// Writes `fill` into the pixels within the spec's radius of the polyline `samples` (image
/// pixels; one sample is a dot): depth, normal, material and the exposed colour. Returns the
/// rectangle changed. Throws ParameterError (before writing) for no samples or one not finite.
Rect depth_stroke_piece(ModelTarget& target, const DepthStrokeSpec& spec,
                        const DepthStrokeFill& fill, std::span<const paint::StrokeSample> samples);

/// The whole stroke along `samples` at once: resolve_depth_stroke, then depth_stroke_piece.
Rect depth_stroke(ModelTarget& target, const EPix& input, const DepthStrokeSpec& spec,
                  std::span<const paint::StrokeSample> samples, std::uint32_t material_id);

} // namespace capriccio::model
