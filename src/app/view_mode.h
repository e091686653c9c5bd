#pragma once
/// What the canvas view shows: the colour being painted, or a picture of what the pixels know.
#include <array>
#include <string_view>

#include "capriccio/core/colour.h"
#include "capriccio/core/epix.h"
#include "capriccio/core/plane.h"
#include "capriccio/geometry/geometry.h"

namespace capriccio::app {

enum class ViewMode { Colour, Depth, Materials, Normals, Planes, Orientations, Edges };

inline constexpr std::array kViewModes = {
    ViewMode::Colour, ViewMode::Depth,        ViewMode::Materials, ViewMode::Normals,
    ViewMode::Planes, ViewMode::Orientations, ViewMode::Edges};

/// "Colour", "Depth", ... for the toolbox.
std::string_view view_mode_label(ViewMode mode) noexcept;
/// A one-line legend of the picture ("near yellow → far blue; sky black").
std::string_view view_mode_legend(ViewMode mode) noexcept;
/// True for the views drawn from the derived Geometry (normals, planes, orientations, edges).
bool needs_geometry(ViewMode mode) noexcept;

/// The inspection picture of `mode` for `epix` (with the current `depth` and `material`
/// planes): display-referred sRGB values in [0, 1], alpha 1, shown without the transfer
/// function. `geometry` is required for the views that need it. Colour has no picture: empty.
Plane<Rgba> view_mode_image(ViewMode mode, const EPix& epix, const Plane<float>& depth,
                            const Plane<std::uint32_t>& material, const Geometry* geometry);

/// The false colour of depth: t = 0 nearest (yellow) to t = 1 farthest (deep blue), sRGB.
Rgb depth_false_colour(float t) noexcept;

} // namespace capriccio::app
