#include "capriccio/geometry/normal_at.h"

#include <cmath>
#include <glm/geometric.hpp>

namespace capriccio {
namespace {

/// World-space step to the neighbour on one axis with the closer depth; empty when neither has
/// a surface.
std::optional<glm::dvec3> step(const EPix& e, int x, int y, int dx, int dy, glm::dvec3 centre) {
    const float d = e.depth.at(x, y);
    std::optional<glm::dvec3> best;
    double best_gap = INFINITY;
    for (int s : {1, -1}) {
        const int nx = x + s * dx, ny = y + s * dy;
        if (!e.depth.contains(nx, ny) || !e.has_surface(nx, ny))
            continue;
        const double gap = std::abs(double(e.depth.at(nx, ny)) - d);
        if (gap < best_gap) {
            best_gap = gap;
            best = double(s) * (e.camera.pixel_centre_world(nx, ny, e.depth.at(nx, ny)) - centre);
        }
    }
    return best;
}

} // namespace

std::optional<glm::dvec3> normal_at(const EPix& e, int x, int y) {
    if (!e.depth.contains(x, y) || !e.has_surface(x, y))
        return std::nullopt;
    const glm::dvec3 towards_eye = -e.camera.ray_direction({x + 0.5, y + 0.5});
    if (e.normal) {
        const glm::dvec3 n = glm::dvec3(e.normal->at(x, y));
        if (glm::length(n) > 0.5)
            return glm::normalize(n);
    }
    const glm::dvec3 centre = e.camera.pixel_centre_world(x, y, e.depth.at(x, y));
    const auto sx = step(e, x, y, 1, 0, centre), sy = step(e, x, y, 0, 1, centre);
    if (!sx || !sy)
        return std::nullopt;
    glm::dvec3 n = glm::cross(*sx, *sy);
    if (glm::length(n) == 0)
        return std::nullopt;
    n = glm::normalize(n);
    return glm::dot(n, towards_eye) < 0 ? -n : n;
}

} // namespace capriccio
