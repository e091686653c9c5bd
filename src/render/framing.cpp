// Cameras for a model: the automatic view, the ones stored in the file, and the sun.
#include "capriccio/core/error.h"
#include "capriccio/render/render_model.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace capriccio::render {
namespace {

constexpr double kDegree = M_PI / 180.0;
constexpr glm::dvec3 kUp{0.0, 0.0, 1.0};

/// Unit vector at compass `azimuth` (clockwise from +Y) and `elevation` above the XY plane.
glm::dvec3 compass(double azimuth_deg, double elevation_deg) noexcept {
    const double a = azimuth_deg * kDegree, e = elevation_deg * kDegree;
    return {std::sin(a) * std::cos(e), std::cos(a) * std::cos(e), std::sin(e)};
}

} // namespace

glm::dvec3 sun_direction(const Lighting& lighting) noexcept {
    return compass(lighting.sun_azimuth_deg, lighting.sun_elevation_deg);
}

Camera frame_model(const Model& model, int width, int height, double fov_y_deg,
                   std::optional<double> ortho_width) {
    const glm::dvec3 centre = 0.5 * (model.bounds_min + model.bounds_max);
    const glm::dvec3 half = 0.5 * (model.bounds_max - model.bounds_min);
    // From the south-west and above, as an architect's first perspective: three faces show.
    const glm::dvec3 back = compass(225.0, 28.0); // from the centre towards the eye
    const glm::dvec3 forward = -back;
    const glm::dvec3 right = glm::normalize(glm::cross(forward, kUp));
    const glm::dvec3 up = glm::cross(right, forward);
    const double aspect = double(width) / height;
    const double radius = std::max(glm::length(half), 1e-6);

    double reach_x = 0, reach_y = 0, need = 0;
    const double tan_y = std::tan(0.5 * fov_y_deg * kDegree) * 0.95; // a 5% margin
    const double tan_x = tan_y * aspect;
    for (int i = 0; i < 8; ++i) {
        const glm::dvec3 c{(i & 1) ? half.x : -half.x, (i & 2) ? half.y : -half.y,
                           (i & 4) ? half.z : -half.z};
        const double x = std::abs(glm::dot(c, right)), y = std::abs(glm::dot(c, up));
        const double z = glm::dot(c, forward);
        reach_x = std::max(reach_x, x);
        reach_y = std::max(reach_y, y);
        // The corner is inside the frustum when |x| ≤ tan_x · (d + z), and likewise for y.
        need = std::max({need, x / tan_x - z, y / tan_y - z});
    }
    if (ortho_width) {
        const double view =
            *ortho_width > 0 ? *ortho_width : 2.0 * std::max(reach_x, reach_y * aspect) / 0.95;
        return Camera::look_at_ortho(centre + back * (2.0 * radius), centre, kUp, view, width,
                                     height);
    }
    return Camera::look_at(centre + back * std::max(need, 1e-6), centre, kUp, fov_y_deg, width,
                           height);
}

Camera model_camera(const Model& model, const std::string& name, int width, int height) {
    auto it = std::find_if(model.cameras.begin(), model.cameras.end(),
                           [&](const ModelCamera& c) { return c.name == name; });
    if (it == model.cameras.end()) {
        std::string names;
        for (const ModelCamera& c : model.cameras)
            names += (names.empty() ? "" : ", ") + c.name;
        throw ParameterError("render: the model has no camera called '" + name + "' (" +
                             (names.empty() ? "it has no cameras" : "it has: " + names) + ")");
    }
    // The stored horizontal angle spans the requested image's width.
    const double tan_x = std::tan(0.5 * it->fov_x_deg * kDegree);
    const double fov_y = 2.0 * std::atan(tan_x * height / width) / kDegree;
    // Assimp's up vector is not in world space for every format (a 3DS camera keeps its roll
    // apart, and its up comes out lying on its side): keep it only when it is near the world's
    // up, else the camera stands level, as architectural views do.
    glm::dvec3 up = it->up;
    const glm::dvec3 forward = glm::normalize(it->target - it->eye);
    if (!(glm::dot(up, kUp) > 0.5) || glm::length(glm::cross(forward, up)) < 1e-9)
        up = std::abs(forward.z) < 0.99 ? kUp : glm::dvec3(0.0, 1.0, 0.0);
    return Camera::look_at(it->eye, it->target, up, fov_y, width, height);
}

} // namespace capriccio::render
