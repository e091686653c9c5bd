#include "capriccio/geometry/positions.h"

#include <cassert>

namespace capriccio {

void world_positions_row(const Camera& camera, int x0, int y, std::span<const float> depth,
                         std::span<glm::vec3> out) noexcept {
    assert(depth.size() == out.size());
    const auto& k = camera.intrinsics();
    const auto& m = camera.camera_to_world();
    const bool persp = camera.kind() == ProjectionKind::Perspective;
    const double ry = -(y + 0.5 - k.cy) / k.fy;
    for (std::size_t i = 0; i < depth.size(); ++i) {
        const double z = depth[i];
        const double rx = (double(x0) + double(i) + 0.5 - k.cx) / k.fx;
        const double cx = persp ? rx * z : rx, cy = persp ? ry * z : ry;
        out[i] = glm::vec3(m[0][0] * cx + m[1][0] * cy + m[2][0] * z + m[3][0],
                           m[0][1] * cx + m[1][1] * cy + m[2][1] * z + m[3][1],
                           m[0][2] * cx + m[1][2] * cy + m[2][2] * z + m[3][2]);
    }
}

} // namespace capriccio
