#include "capriccio/model/model_target.h"

#include "capriccio/core/error.h"
#include "capriccio/geometry/geometry.h"

#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <limits>

namespace capriccio::model {

glm::dvec3 up_vector(const SceneUnits& units) noexcept {
    return units.up_axis == 'Y' ? glm::dvec3{0, 1, 0} : glm::dvec3{0, 0, 1};
}

double plane_depth(const Camera& camera, const WorldPlane& plane, int x, int y) noexcept {
    const glm::dvec2 pixel{x + 0.5, y + 0.5};
    const glm::dvec3 o = camera.ray_origin(pixel), r = camera.ray_direction(pixel);
    const double along = glm::dot(plane.normal, r);
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (std::abs(along) < 1e-12)
        return inf;
    const double t = (plane.distance - glm::dot(plane.normal, o)) / along;
    if (!(t > 0))
        return inf;
    const double z = camera.project(o + t * r).z;
    return z > 0 && std::isfinite(z) ? z : inf;
}

WorldPlane surface_plane(const ModelView& target, int x, int y, const char* what) {
    if (!target.depth.contains(x, y))
        throw ParameterError(fmt::format("{}: pixel {},{} is outside the picture", what, x, y));
    const float d = target.depth.at(x, y);
    if (!(std::isfinite(d) && d > 0))
        throw ParameterError(
            fmt::format("{}: pixel {},{} has no surface (it is background)", what, x, y));
    const glm::dvec3 p = target.camera.pixel_centre_world(x, y, d);
    if (target.geometry) {
        const Geometry& g = *target.geometry;
        const std::uint32_t id = g.plane_id.at(x, y);
        if (id != 0 && id < g.planes.size())
            return {g.planes[id].normal, g.planes[id].distance};
        const glm::dvec3 n = g.normal.at(x, y);
        if (glm::dot(n, n) > 0.5)
            return {glm::normalize(n), glm::dot(glm::normalize(n), p)};
    }
    if (target.normal) {
        const glm::dvec3 n = target.normal->at(x, y);
        if (glm::dot(n, n) > 0.5)
            return {glm::normalize(n), glm::dot(glm::normalize(n), p)};
    }
    throw ParameterError(fmt::format(
        "{}: no plane is known at pixel {},{} (derive the geometry first)", what, x, y));
}

} // namespace capriccio::model
