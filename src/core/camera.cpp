#include "capriccio/core/camera.h"

#include "capriccio/core/error.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/matrix.hpp>
#include <string>

namespace capriccio {
namespace {

bool finite(const glm::dmat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r]))
                return false;
    return true;
}

/// World-to-camera for a camera at `eye` looking at `target`, +Z forward, +Y up (left-handed).
glm::dmat4 look_at_matrix(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up) {
    const glm::dvec3 forward = glm::normalize(target - eye);
    glm::dvec3 right = glm::cross(forward, up);
    if (glm::length(right) < 1e-12)
        throw ParameterError("camera: the view direction is parallel to the up vector");
    right = glm::normalize(right);
    const glm::dvec3 true_up = glm::cross(right, forward);
    glm::dmat4 camera_to_world(1.0);
    camera_to_world[0] = glm::dvec4(right, 0);
    camera_to_world[1] = glm::dvec4(true_up, 0);
    camera_to_world[2] = glm::dvec4(forward, 0);
    camera_to_world[3] = glm::dvec4(eye, 1);
    return glm::inverse(camera_to_world);
}

} // namespace

Camera::Camera(const glm::dmat4& world_to_camera, ProjectionKind kind, Intrinsics intrinsics,
               int width, int height, double near, double far)
    : m_world_to_camera(world_to_camera), m_kind(kind), m_intrinsics(intrinsics), m_width(width),
      m_height(height), m_near(near), m_far(far) {
    if (!finite(world_to_camera) || std::abs(glm::determinant(world_to_camera)) < 1e-300)
        throw ParameterError("camera: the world-to-camera matrix is not invertible");
    if (!(std::isfinite(intrinsics.fx) && std::isfinite(intrinsics.fy) &&
          std::isfinite(intrinsics.cx) && std::isfinite(intrinsics.cy)) ||
        intrinsics.fx <= 0 || intrinsics.fy <= 0)
        throw ParameterError("camera: focal lengths must be positive and finite");
    if (width <= 0 || height <= 0)
        throw ParameterError("camera: image size must be positive");
    m_camera_to_world = glm::inverse(world_to_camera);
}

Camera Camera::look_at(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up, double fov_y_deg,
                       int width, int height) {
    if (!(fov_y_deg > 0 && fov_y_deg < 180))
        throw ParameterError("camera: field of view must be between 0 and 180 degrees");
    const double f = 0.5 * height / std::tan(0.5 * fov_y_deg * M_PI / 180.0);
    return Camera(look_at_matrix(eye, target, up), ProjectionKind::Perspective,
                  {.fx = f, .fy = f, .cx = 0.5 * width, .cy = 0.5 * height}, width, height);
}

Camera Camera::look_at_ortho(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up, double view_width,
                             int width, int height) {
    if (!(view_width > 0))
        throw ParameterError("camera: orthographic view width must be positive");
    const double s = width / view_width;
    return Camera(look_at_matrix(eye, target, up), ProjectionKind::Orthographic,
                  {.fx = s, .fy = s, .cx = 0.5 * width, .cy = 0.5 * height}, width, height);
}

Camera Camera::from_ndc_matrices(const glm::dmat4& world_to_camera, const glm::dmat4& world_to_ndc,
                                 int width, int height, const std::string& what) {
    if (!finite(world_to_camera) || !finite(world_to_ndc) ||
        std::abs(glm::determinant(world_to_camera)) < 1e-300)
        throw FormatError(what, "camera matrices are not finite or not invertible");
    glm::dmat4 w2c = world_to_camera;
    glm::dmat4 c2n = world_to_ndc * glm::inverse(world_to_camera);
    bool identity = true; // Karma writes worldToNDC = worldToCamera: no projection at all
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            identity = identity && std::abs(c2n[c][r] - (c == r ? 1.0 : 0.0)) < 1e-6;
    if (identity)
        throw FormatError(what, "worldToNDC equals worldToCamera, so it records no projection");
    auto row = [&](int r) { return glm::dvec4(c2n[0][r], c2n[1][r], c2n[2][r], c2n[3][r]); };
    const double eps = 1e-6;
    glm::dvec4 w = row(3);
    ProjectionKind kind;
    if (std::abs(w.x) > eps || std::abs(w.y) > eps)
        throw FormatError(what, "worldToNDC is not a pinhole or orthographic projection");
    if (std::abs(w.z) > eps && std::abs(w.w) <= eps * std::abs(w.z)) {
        kind = ProjectionKind::Perspective;
        if (w.z < 0) { // the camera looks down −Z (Houdini/Mantra): flip camera z
            const glm::dmat4 flip_z(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1);
            w2c = flip_z * w2c;
            c2n = c2n * flip_z;
        }
    } else if (std::abs(w.z) <= eps && std::abs(w.w) > eps) {
        kind = ProjectionKind::Orthographic;
    } else {
        throw FormatError(what, "worldToNDC is not a pinhole or orthographic projection");
    }
    // Normalise so that w = z (perspective) or w = 1 (orthographic).
    c2n = (1.0 / (kind == ProjectionKind::Perspective ? row(3).z : row(3).w)) * c2n;
    glm::dvec4 u = row(0), v = row(1);
    const int depth_column = kind == ProjectionKind::Perspective ? 2 : 3;
    const double ax = u[depth_column], ay = v[depth_column]; // where the view axis lands
    // Spec NDC puts the view axis near (0.5, 0.5) with y down; a screen-style matrix puts it
    // near (0, 0) with y up and spans [-1, 1]. Convert the latter.
    if (std::abs(ax) < 0.25 && std::abs(ay) < 0.25 && v.y > 0) {
        u = 0.5 * u;
        v = -0.5 * v;
        u[depth_column] += 0.5;
        v[depth_column] += 0.5;
    }
    if (std::abs(u.y) > eps * std::abs(u.x) || std::abs(v.x) > eps * std::abs(v.y) ||
        (kind == ProjectionKind::Perspective && (std::abs(u.w) > eps || std::abs(v.w) > eps)) ||
        (kind == ProjectionKind::Orthographic && (std::abs(u.z) > eps || std::abs(v.z) > eps)))
        throw FormatError(what, "worldToNDC has skew or shear, which is not supported");
    if (!(u.x > 0 && v.y < 0))
        throw FormatError(what, "worldToNDC mirrors the image, which is not supported");
    const Intrinsics k{.fx = u.x * width,
                       .fy = -v.y * height,
                       .cx = u[depth_column] * width,
                       .cy = v[depth_column] * height};
    return Camera(w2c, kind, k, width, height);
}

glm::dmat4 Camera::camera_to_ndc() const noexcept {
    const double W = m_width, H = m_height;
    const auto& k = m_intrinsics;
    glm::dmat4 m(0.0); // column-major: m[column][row]
    if (m_kind == ProjectionKind::Perspective) {
        m[0][0] = k.fx / W;
        m[2][0] = k.cx / W;
        m[1][1] = -k.fy / H;
        m[2][1] = k.cy / H;
        m[2][2] = 1.0; // keep z so the matrix stays invertible
        m[2][3] = 1.0;
    } else {
        m[0][0] = k.fx / W;
        m[3][0] = k.cx / W;
        m[1][1] = -k.fy / H;
        m[3][1] = k.cy / H;
        m[2][2] = 1.0;
        m[3][3] = 1.0;
    }
    return m;
}

double Camera::fov_y_deg() const noexcept {
    return 2.0 * std::atan(0.5 * m_height / m_intrinsics.fy) * 180.0 / M_PI;
}

glm::dvec3 Camera::camera_point(glm::dvec2 pixel, double depth) const noexcept {
    const auto& k = m_intrinsics;
    if (m_kind == ProjectionKind::Perspective)
        return {(pixel.x - k.cx) * depth / k.fx, -(pixel.y - k.cy) * depth / k.fy, depth};
    return {(pixel.x - k.cx) / k.fx, -(pixel.y - k.cy) / k.fy, depth};
}

glm::dvec3 Camera::world_point(glm::dvec2 pixel, double depth) const noexcept {
    return glm::dvec3(m_camera_to_world * glm::dvec4(camera_point(pixel, depth), 1.0));
}

glm::dvec3 Camera::project(glm::dvec3 world) const noexcept {
    const glm::dvec3 c = glm::dvec3(m_world_to_camera * glm::dvec4(world, 1.0));
    const auto& k = m_intrinsics;
    if (m_kind == ProjectionKind::Perspective)
        return {k.cx + k.fx * c.x / c.z, k.cy - k.fy * c.y / c.z, c.z};
    return {k.cx + k.fx * c.x, k.cy - k.fy * c.y, c.z};
}

glm::dvec3 Camera::ray_direction(glm::dvec2 pixel) const noexcept {
    const glm::dvec3 c =
        m_kind == ProjectionKind::Perspective ? camera_point(pixel, 1.0) : glm::dvec3(0, 0, 1);
    return glm::normalize(glm::dvec3(m_camera_to_world * glm::dvec4(c, 0.0)));
}

glm::dvec3 Camera::ray_origin(glm::dvec2 pixel) const noexcept {
    if (m_kind == ProjectionKind::Perspective)
        return eye();
    return world_point(pixel, 0.0);
}

glm::dvec3 Camera::eye() const noexcept {
    return glm::dvec3(m_camera_to_world[3]);
}

} // namespace capriccio
