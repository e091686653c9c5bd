#pragma once
/// What a modelling operation (a cut-out, the z-buffer brush) reads and writes: the document's
/// current colour, depth, material and normals, with the camera and geometry that explain them.
#include <cstdint>

#include <glm/vec3.hpp>

#include "capriccio/core/camera.h"
#include "capriccio/core/colour.h"
#include "capriccio/core/epix.h"
#include "capriccio/core/plane.h"
#include "capriccio/paint/surface.h"

namespace capriccio {
struct Geometry;
}

namespace capriccio::model {

/// What a modelling operation reads: the document's current planes, read only. Every plane has
/// the camera's size; `normal` and `geometry` may be null.
struct ModelView {
    const Camera& camera;
    SceneUnits units;
    const Plane<Rgba>& canvas;
    const Plane<float>& depth;
    const Plane<std::uint32_t>& material;
    const Plane<glm::vec3>* normal = nullptr;
    const Geometry* geometry = nullptr;
};

/// The planes a modelling operation changes. Every plane has the camera's size; `normal` and
/// `geometry` may be null. `observer`, when given, is told before each row span is written.
struct ModelTarget {
    const Camera& camera;
    SceneUnits units;
    Plane<Rgba>& canvas;
    Plane<float>& depth;
    Plane<std::uint32_t>& material;
    Plane<glm::vec3>* normal = nullptr;
    const Geometry* geometry = nullptr;
    paint::WriteObserver* observer = nullptr;
    ModelView view() const noexcept {
        return {camera, units, canvas, depth, material, normal, geometry};
    }
};

/// A world plane `normal · p = distance`, with `normal` of unit length.
struct WorldPlane {
    glm::dvec3 normal{0, 0, 1};
    double distance = 0;
};

/// The world up direction of `units` (+Z or +Y).
glm::dvec3 up_vector(const SceneUnits& units) noexcept;

/// The planar depth at which the viewing ray through the centre of pixel (x, y) meets `plane`,
/// or +inf when it meets it behind the camera or not at all.
double plane_depth(const Camera& camera, const WorldPlane& plane, int x, int y) noexcept;

/// The plane the surface at pixel (x, y) lies on: its segmented plane when the geometry has one
/// there, else the tangent plane of the pixel's normal (from the geometry, else `normal`).
/// Throws ParameterError when the pixel has no surface or no normal is known.
WorldPlane surface_plane(const ModelView& view, int x, int y, const char* what);

} // namespace capriccio::model
