#pragma once
/// The surface normal at one pixel, from the imported normal pass or from the depth.
#include <optional>

#include <glm/vec3.hpp>

#include "capriccio/core/epix.h"

namespace capriccio {

/// Unit world-space normal at pixel (x, y), facing the camera: the imported normal when the
/// EPix has one, else from the z-buffer by one-sided differences that take, on each axis, the
/// neighbour whose depth is closer (so a silhouette does not smear the normal). Empty for
/// background pixels, or when no neighbour has a surface.
std::optional<glm::dvec3> normal_at(const EPix& epix, int x, int y);

} // namespace capriccio
