#include "samples/scene_primitives.h"

#include <cmath>

#include <glm/geometric.hpp>

namespace capriccio::samples {
namespace {

/// Normal turned to face the incoming ray (rays that start inside a solid see its inside).
glm::dvec3 facing(glm::dvec3 normal, glm::dvec3 direction) noexcept {
    return glm::dot(normal, direction) > 0 ? -normal : normal;
}

/// Accepts the candidate t when it lies in (t_min, hit.t).
bool in_range(double t, double t_min, const Hit& hit) noexcept {
    return t > t_min && t < hit.t;
}

bool intersect_plane(const GroundPlane& g, const Ray& ray, double t_min, Hit& hit) noexcept {
    const glm::dvec3 o = ray.origin, d = ray.direction;
    if (d.z == 0)
        return false;
    const double t = (g.z - o.z) / d.z;
    if (!in_range(t, t_min, hit))
        return false;
    const glm::dvec3 p{o.x + t * d.x, o.y + t * d.y, g.z};
    if (p.x < g.min.x || p.x > g.max.x || p.y < g.min.y || p.y > g.max.y)
        return false;
    hit = {t, p, {0.0, 0.0, d.z < 0 ? 1.0 : -1.0}};
    return true;
}

bool intersect_box(const Box& b, const Ray& ray, double t_min, Hit& hit) noexcept {
    const glm::dvec3 o = ray.origin, d = ray.direction;
    double t_near = -kInf, t_far = kInf;
    int near_axis = -1, far_axis = -1;
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0) {
            // Parallel to this slab: inside it for every t, or never.
            if (o[a] < b.min[a] || o[a] > b.max[a])
                return false;
            continue;
        }
        double t0 = (b.min[a] - o[a]) / d[a];
        double t1 = (b.max[a] - o[a]) / d[a];
        if (t0 > t1)
            std::swap(t0, t1);
        if (t0 > t_near) {
            t_near = t0;
            near_axis = a;
        }
        if (t1 < t_far) {
            t_far = t1;
            far_axis = a;
        }
    }
    if (t_near > t_far)
        return false;
    int axis;
    double t;
    bool entering;
    if (in_range(t_near, t_min, hit)) {
        t = t_near;
        axis = near_axis;
        entering = true;
    } else if (t_near <= t_min && in_range(t_far, t_min, hit)) {
        t = t_far; // the ray starts inside: it leaves through the far face
        axis = far_axis;
        entering = false;
    } else {
        return false;
    }
    glm::dvec3 p = o + t * d;
    glm::dvec3 n{0.0};
    n[axis] = d[axis] < 0 ? 1.0 : -1.0;
    // Snap onto the face so its points lie exactly on the face plane.
    p[axis] = (d[axis] < 0) == entering ? b.max[axis] : b.min[axis];
    hit = {t, p, n};
    return true;
}

/// Both roots of t² + 2bt + c = 0 given the discriminant b² − c >= 0, in increasing order,
/// computed without cancellation.
void stable_roots(double b, double c, double disc, double& t0, double& t1) noexcept {
    const double q = -(b + std::copysign(std::sqrt(disc), b));
    t0 = q;
    t1 = q != 0 ? c / q : 0.0;
    if (t0 > t1)
        std::swap(t0, t1);
}

bool intersect_sphere(const Sphere& s, const Ray& ray, double t_min, Hit& hit) noexcept {
    const glm::dvec3 oc = ray.origin - s.centre, d = ray.direction;
    const double b = glm::dot(oc, d);
    // r² − |perpendicular offset|² is far more accurate than b² − c for distant spheres.
    const glm::dvec3 perp = oc - b * d;
    const double disc = s.radius * s.radius - glm::dot(perp, perp);
    if (disc < 0)
        return false;
    double t0, t1;
    stable_roots(b, glm::dot(oc, oc) - s.radius * s.radius, disc, t0, t1);
    const double t = in_range(t0, t_min, hit) ? t0 : t1;
    if (!in_range(t, t_min, hit))
        return false;
    const glm::dvec3 p = ray.origin + t * d;
    hit = {t, p, facing(glm::normalize(p - s.centre), d)};
    return true;
}

bool intersect_cylinder(const Cylinder& c, const Ray& ray, double t_min, Hit& hit) noexcept {
    const glm::dvec3 o = ray.origin, d = ray.direction;
    bool found = false;
    // The side: |(o + t·d).xy − centre| = radius, within the caps.
    const glm::dvec2 oc = glm::dvec2(o) - c.centre, dxy = glm::dvec2(d);
    const double a = glm::dot(dxy, dxy);
    if (a > 0) {
        const double b = glm::dot(oc, dxy) / a;
        const glm::dvec2 perp = oc - b * dxy;
        const double disc = (c.radius * c.radius - glm::dot(perp, perp)) / a;
        if (disc >= 0) {
            double t0, t1;
            stable_roots(b, (glm::dot(oc, oc) - c.radius * c.radius) / a, disc, t0, t1);
            for (double t : {t0, t1}) {
                const double z = o.z + t * d.z;
                if (in_range(t, t_min, hit) && z >= c.z_min && z <= c.z_max) {
                    const glm::dvec3 p = o + t * d;
                    const glm::dvec2 radial = glm::normalize(glm::dvec2(p) - c.centre);
                    hit = {t, p, facing({radial, 0.0}, d)};
                    found = true;
                    break;
                }
            }
        }
    }
    // The caps.
    if (d.z != 0) {
        for (double z : {c.z_min, c.z_max}) {
            const double t = (z - o.z) / d.z;
            if (!in_range(t, t_min, hit))
                continue;
            const glm::dvec3 p{o.x + t * d.x, o.y + t * d.y, z};
            const glm::dvec2 r = glm::dvec2(p) - c.centre;
            if (glm::dot(r, r) <= c.radius * c.radius) {
                hit = {t, p, {0.0, 0.0, d.z < 0 ? 1.0 : -1.0}};
                found = true;
            }
        }
    }
    return found;
}

} // namespace

Aabb bounds(const Shape& shape) noexcept {
    struct Visitor {
        Aabb operator()(const GroundPlane& g) const noexcept {
            return {{g.min, g.z}, {g.max, g.z}};
        }
        Aabb operator()(const Box& b) const noexcept { return {b.min, b.max}; }
        Aabb operator()(const Sphere& s) const noexcept {
            return {s.centre - s.radius, s.centre + s.radius};
        }
        Aabb operator()(const Cylinder& c) const noexcept {
            return {{c.centre - c.radius, c.z_min}, {c.centre + c.radius, c.z_max}};
        }
    };
    return std::visit(Visitor{}, shape);
}

bool intersect(const Shape& shape, const Ray& ray, double t_min, Hit& hit) noexcept {
    struct Visitor {
        const Ray& ray;
        double t_min;
        Hit& hit;
        bool operator()(const GroundPlane& g) const noexcept {
            return intersect_plane(g, ray, t_min, hit);
        }
        bool operator()(const Box& b) const noexcept { return intersect_box(b, ray, t_min, hit); }
        bool operator()(const Sphere& s) const noexcept {
            return intersect_sphere(s, ray, t_min, hit);
        }
        bool operator()(const Cylinder& c) const noexcept {
            return intersect_cylinder(c, ray, t_min, hit);
        }
    };
    return std::visit(Visitor{ray, t_min, hit}, shape);
}

} // namespace capriccio::samples
