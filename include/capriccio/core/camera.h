#pragma once
/// The camera that made an EPix: where each pixel centre looks, and where each point lands.
///
/// Conventions (those of OpenEXR's `worldToCamera` / `worldToNDC`, see docs/epix-format.md):
/// - camera space: +X right, +Y up, +Z the viewing direction (points in front have z > 0);
/// - pixel coordinates: x right, y down, in pixels; pixel (i, j) covers [i, i+1) × [j, j+1), so
///   its centre is (i + 0.5, j + 0.5);
/// - depth: camera-space z, i.e. planar distance along the view axis, in scene units.
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <limits>
#include <string>

namespace capriccio {

enum class ProjectionKind { Perspective, Orthographic };

/// The projection in image pixels. Perspective: u = cx + fx·x/z, v = cy − fy·y/z (fx, fy are
/// focal lengths in pixels). Orthographic: u = cx + fx·x, v = cy − fy·y (fx, fy in pixels per
/// scene unit).
struct Intrinsics {
    double fx = 1, fy = 1;
    double cx = 0, cy = 0;
    bool operator==(const Intrinsics&) const = default;
};

/// A pinhole or orthographic camera for an image of `width × height` pixels. Immutable value.
class Camera {
public:
    Camera() = default;
    /// Throws ParameterError when the matrix is not invertible or the intrinsics are degenerate.
    Camera(const glm::dmat4& world_to_camera, ProjectionKind kind, Intrinsics intrinsics, int width,
           int height, double near = 0.0, double far = std::numeric_limits<double>::infinity());

    /// A perspective camera at `eye` looking at `target` with world `up`, and a vertical field of
    /// view in degrees; the principal point is the image centre.
    static Camera look_at(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up, double fov_y_deg,
                          int width, int height);
    /// An orthographic camera looking from `eye` to `target` that shows `view_width` scene units
    /// across the image.
    static Camera look_at_ortho(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up, double view_width,
                                int width, int height);
    /// Builds the camera from OpenEXR-convention matrices (column-vector form, i.e. the transpose
    /// of what the EXR header stores). Accepts the variants renderers write: NDC in [0,1] with y
    /// down (the standard), screen-style [-1,1] with y up, and cameras looking down −Z. Throws
    /// FormatError (with `what` as context) for projections that are neither pinhole nor
    /// orthographic.
    static Camera from_ndc_matrices(const glm::dmat4& world_to_camera,
                                    const glm::dmat4& world_to_ndc, int width, int height,
                                    const std::string& what);

    const glm::dmat4& world_to_camera() const noexcept { return m_world_to_camera; }
    const glm::dmat4& camera_to_world() const noexcept { return m_camera_to_world; }
    /// Camera space to homogeneous OpenEXR NDC ([0,1]², y down, divide by w).
    glm::dmat4 camera_to_ndc() const noexcept;
    glm::dmat4 world_to_ndc() const noexcept { return camera_to_ndc() * m_world_to_camera; }

    ProjectionKind kind() const noexcept { return m_kind; }
    const Intrinsics& intrinsics() const noexcept { return m_intrinsics; }
    int width() const noexcept { return m_width; }
    int height() const noexcept { return m_height; }
    double near_clip() const noexcept { return m_near; }
    double far_clip() const noexcept { return m_far; }
    /// Vertical field of view in degrees (perspective only).
    double fov_y_deg() const noexcept;

    /// Camera-space point seen at pixel coordinates `pixel` with the given planar depth.
    glm::dvec3 camera_point(glm::dvec2 pixel, double depth) const noexcept;
    /// World-space point seen at pixel coordinates `pixel` with the given planar depth.
    glm::dvec3 world_point(glm::dvec2 pixel, double depth) const noexcept;
    /// World point of the centre of pixel (x, y) at `depth`.
    glm::dvec3 pixel_centre_world(int x, int y, double depth) const noexcept {
        return world_point({x + 0.5, y + 0.5}, depth);
    }
    /// Projects a world point: (pixel x, pixel y, planar depth).
    glm::dvec3 project(glm::dvec3 world) const noexcept;
    /// World-space unit direction of the viewing ray through `pixel` (towards the scene).
    glm::dvec3 ray_direction(glm::dvec2 pixel) const noexcept;
    /// World-space origin of the viewing ray through `pixel` (the eye for perspective).
    glm::dvec3 ray_origin(glm::dvec2 pixel) const noexcept;
    /// World position of the eye (perspective) or of the view plane's centre (orthographic).
    glm::dvec3 eye() const noexcept;

    bool operator==(const Camera&) const = default;

private:
    glm::dmat4 m_world_to_camera{1.0};
    glm::dmat4 m_camera_to_world{1.0};
    ProjectionKind m_kind = ProjectionKind::Perspective;
    Intrinsics m_intrinsics;
    int m_width = 0;
    int m_height = 0;
    double m_near = 0.0;
    double m_far = std::numeric_limits<double>::infinity();
};

} // namespace capriccio
