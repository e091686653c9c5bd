#pragma once
// The analytic primitives of the sample scenes and their exact ray intersections. Internal to
// the samples module (and its tests); all coordinates are world space in metres, Z up.
#include <limits>
#include <variant>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace capriccio::samples {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// A ray `origin + t·direction`, t ≥ 0; `direction` is a unit vector.
struct Ray {
    glm::dvec3 origin{0.0};
    glm::dvec3 direction{0.0, 0.0, 1.0};
};

/// The nearest intersection found so far: ray parameter, world point and unit normal (facing
/// the ray, i.e. dot(normal, direction) <= 0).
struct Hit {
    double t = kInf;
    glm::dvec3 point{0.0};
    glm::dvec3 normal{0.0};
};

/// Axis-aligned bounds in world space; may be infinite.
struct Aabb {
    glm::dvec3 min{kInf};
    glm::dvec3 max{-kInf};
};

/// The horizontal plane z = `z`, limited to the rectangle [min, max] in x and y (which may be
/// infinite).
struct GroundPlane {
    double z = 0.0;
    glm::dvec2 min{-kInf};
    glm::dvec2 max{kInf};
};

/// An axis-aligned solid box [min, max].
struct Box {
    glm::dvec3 min{0.0};
    glm::dvec3 max{0.0};
};

/// A solid sphere.
struct Sphere {
    glm::dvec3 centre{0.0};
    double radius = 1.0;
};

/// A solid vertical cylinder with flat caps at z_min and z_max, its axis through `centre` (x, y).
struct Cylinder {
    glm::dvec2 centre{0.0};
    double radius = 1.0;
    double z_min = 0.0;
    double z_max = 1.0;
};

using Shape = std::variant<GroundPlane, Box, Sphere, Cylinder>;

/// Bounds of a shape; infinite for an unbounded plane.
Aabb bounds(const Shape& shape) noexcept;

/// Intersects `ray` with the surface of `shape` for t in (t_min, hit.t); on a hit, overwrites
/// `hit` and returns true. Flat faces put the hit point exactly on their plane.
bool intersect(const Shape& shape, const Ray& ray, double t_min, Hit& hit) noexcept;

} // namespace capriccio::samples
