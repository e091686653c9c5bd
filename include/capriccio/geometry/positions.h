#pragma once
/// Pixel positions from the depth: the inverse projection of each pixel centre.
#include <span>

#include <glm/vec3.hpp>

#include "capriccio/core/camera.h"

namespace capriccio {

/// Camera-space point (scene units; +X right, +Y up, +Z forward) of the centre of pixel (x, y)
/// at planar depth `depth`.
inline glm::dvec3 camera_position(const Camera& camera, int x, int y, double depth) noexcept {
    return camera.camera_point({x + 0.5, y + 0.5}, depth);
}
/// World-space point (scene units) of the centre of pixel (x, y) at planar depth `depth`.
inline glm::dvec3 world_position(const Camera& camera, int x, int y, double depth) noexcept {
    return camera.pixel_centre_world(x, y, depth);
}

/// World positions of pixels (x0 + i, y) for the depths `depth[i]`, into `out[i]` (same size);
/// non-finite depths give non-finite positions. A plain loop for kernels that need a row.
void world_positions_row(const Camera& camera, int x0, int y, std::span<const float> depth,
                         std::span<glm::vec3> out) noexcept;

} // namespace capriccio
