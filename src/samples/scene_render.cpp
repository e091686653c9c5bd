#include "samples/sample_scene.h"
#include "samples/scene_bvh.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

namespace capriccio::samples {
namespace {

/// The scene split into primitives the BVH can bound and unbounded ones (infinite ground).
class Tracer {
public:
    explicit Tracer(const Scene& scene) : m_scene(scene) {
        std::vector<Aabb> boxes;
        for (std::uint32_t i = 0; i < scene.primitives.size(); ++i) {
            const Aabb b = bounds(scene.primitives[i].shape);
            const bool finite = std::isfinite(b.min.x) && std::isfinite(b.min.y) &&
                                std::isfinite(b.max.x) && std::isfinite(b.max.y);
            if (finite) {
                m_bounded.push_back(i);
                boxes.push_back(b);
            } else {
                m_unbounded.push_back(i);
            }
        }
        m_bvh = Bvh(boxes);
    }

    /// Nearest hit; returns the primitive index, or -1 for none. An exact tie goes to the
    /// primitive found first, in an order fixed by the scene, so renders are reproducible.
    int nearest(const Ray& ray, Hit& hit) const {
        int best = -1;
        auto test = [&](std::uint32_t i) {
            if (intersect(m_scene.primitives[i].shape, ray, 0.0, hit))
                best = int(i);
        };
        for (std::uint32_t i : m_unbounded)
            test(i);
        m_bvh.traverse(ray, hit.t, [&](std::uint32_t k) {
            test(m_bounded[k]);
            return false;
        });
        return best;
    }

    /// True when anything lies on the ray within (t_min, t_max).
    bool occluded(const Ray& ray, double t_min, double t_max) const {
        auto blocks = [&](std::uint32_t i) {
            Hit h;
            h.t = t_max;
            return intersect(m_scene.primitives[i].shape, ray, t_min, h);
        };
        for (std::uint32_t i : m_unbounded)
            if (blocks(i))
                return true;
        bool found = false;
        m_bvh.traverse(ray, t_max, [&](std::uint32_t k) { return found = blocks(m_bounded[k]); });
        return found;
    }

private:
    const Scene& m_scene;
    std::vector<std::uint32_t> m_bounded, m_unbounded;
    Bvh m_bvh;
};

double fract(double v) noexcept {
    return v - std::floor(v);
}

/// True where a vertical box face has a window pane: a grid of bays by storeys, with a solid
/// parapet above the top storey.
bool in_window(const MaterialRule& rule, const Box& box, const Hit& hit) noexcept {
    const bool faces_x = std::abs(hit.normal.x) > 0.5;
    const int u_axis = faces_x ? 1 : 0;
    const double width = box.max[u_axis] - box.min[u_axis];
    const double height = box.max.z - box.min.z;
    const double bays = std::max(1.0, std::round(width / rule.bay_width));
    const double storeys = std::floor((height - 0.8) / rule.floor_height);
    const double u = (hit.point[u_axis] - box.min[u_axis]) * bays / width;
    const double v = (hit.point.z - box.min.z) / rule.floor_height;
    return v < storeys && fract(v) > 0.3 && fract(v) < 0.85 && fract(u) > 0.2 && fract(u) < 0.8;
}

std::uint32_t material_at(const Primitive& prim, const Hit& hit) noexcept {
    const MaterialRule& rule = prim.material;
    if (hit.normal.z > 0.5) {
        for (const Zone& z : rule.zones)
            if (hit.point.x >= z.min.x && hit.point.x <= z.max.x && hit.point.y >= z.min.y &&
                hit.point.y <= z.max.y)
                return z.material;
        if (rule.top != 0 && hit.normal.z > 0.999)
            return rule.top;
    }
    if (rule.glass != 0 && std::abs(hit.normal.z) < 0.5)
        if (const Box* box = std::get_if<Box>(&prim.shape); box && in_window(rule, *box, hit))
            return rule.glass;
    return rule.base;
}

Rgb mix(Rgb a, Rgb b, double t) noexcept {
    const auto f = float(t);
    return {a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f};
}

/// The painted sky: horizon to zenith by elevation, `t` in [0, 1].
Rgb sky(const Lighting& light, double t) noexcept {
    return mix(light.sky_horizon, light.sky_zenith, std::sqrt(std::clamp(t, 0.0, 1.0)));
}

Rgb shade(const Scene& scene, const Tracer& tracer, const Ray& ray, const Hit& hit,
          std::uint32_t material) {
    const Lighting& light = scene.lighting;
    const Look& look = scene.looks[material];
    double lambert = std::max(0.0, glm::dot(hit.normal, light.sun_direction));
    if (lambert > 0) {
        // Start the shadow ray just off the surface so it cannot find the surface itself.
        const double offset = 1e-7 * (1.0 + glm::length(hit.point));
        const Ray shadow{hit.point + offset * hit.normal, light.sun_direction};
        if (tracer.occluded(shadow, 0.0, kInf))
            lambert = 0;
    }
    const double sky_view = 0.75 + 0.25 * hit.normal.z; // walls see half the sky, roofs all
    auto channel = [&](float albedo, float sun, float ambient) {
        return float(albedo * (sun * lambert + ambient * sky_view));
    };
    Rgb c{channel(look.albedo.r, light.sun.r, light.ambient.r),
          channel(look.albedo.g, light.sun.g, light.ambient.g),
          channel(look.albedo.b, light.sun.b, light.ambient.b)};
    if (look.reflection > 0) {
        const glm::dvec3 r = glm::reflect(ray.direction, hit.normal);
        const Rgb s = sky(light, r.z);
        c = {c.r + look.reflection * s.r, c.g + look.reflection * s.g, c.b + look.reflection * s.b};
    }
    if (scene.camera.kind() == ProjectionKind::Perspective && std::isfinite(light.haze_distance))
        c = mix(c, light.sky_horizon, 1.0 - std::exp(-hit.t / light.haze_distance));
    return c;
}

/// The stored normal: the analytic one in float, nudged towards the viewer when rounding would
/// make a grazing normal face away.
glm::vec3 stored_normal(glm::dvec3 n, glm::dvec3 d) noexcept {
    glm::vec3 f(n);
    if (glm::dot(glm::dvec3(f), d) >= 0)
        f = glm::vec3(glm::normalize(n - 1e-6 * d));
    return f;
}

void render_row(const Scene& scene, const Tracer& tracer, EPix& epix, int y) {
    const Camera& cam = scene.camera;
    const glm::dmat4& w2c = cam.world_to_camera();
    for (int x = 0; x < cam.width(); ++x) {
        const glm::dvec2 pixel{x + 0.5, y + 0.5};
        const Ray ray{cam.ray_origin(pixel), cam.ray_direction(pixel)};
        Hit hit;
        const int index = tracer.nearest(ray, hit);
        if (index < 0) {
            const double t = cam.kind() == ProjectionKind::Perspective
                                 ? ray.direction.z
                                 : 1.0 - pixel.y / cam.height(); // parallel rays: by height
            const Rgb s = sky(scene.lighting, t);
            epix.colour.at(x, y) = {s.r, s.g, s.b, 1.0f};
            continue;
        }
        const Primitive& prim = scene.primitives[std::size_t(index)];
        const std::uint32_t material = material_at(prim, hit);
        const Rgb c = shade(scene, tracer, ray, hit, material);
        epix.colour.at(x, y) = {c.r, c.g, c.b, 1.0f};
        epix.depth.at(x, y) = float((w2c * glm::dvec4(hit.point, 1.0)).z);
        epix.material.at(x, y) = material;
        epix.object->at(x, y) = std::uint32_t(index + 1);
        epix.normal->at(x, y) = stored_normal(hit.normal, ray.direction);
    }
}

} // namespace

EPix render_scene(const Scene& scene, int threads) {
    EPix epix(scene.camera);
    epix.materials = scene.materials;
    epix.objects = scene.objects;
    epix.object.emplace(scene.camera.width(), scene.camera.height(), 0u);
    epix.normal.emplace(scene.camera.width(), scene.camera.height(), glm::vec3(0.0f));
    epix.units = {1.0, 'Z'};

    const Tracer tracer(scene);
    const int height = scene.camera.height();
    if (threads <= 0)
        threads = int(std::max(1u, std::thread::hardware_concurrency()));
    threads = std::min(threads, height);
    // Rows are handed out one at a time; each pixel depends only on its own ray, so the
    // image is the same for any thread count.
    std::atomic<int> next_row{0};
    auto work = [&] {
        for (int y = next_row++; y < height; y = next_row++)
            render_row(scene, tracer, epix, y);
    };
    std::vector<std::thread> pool;
    for (int i = 1; i < threads; ++i)
        pool.emplace_back(work);
    work();
    for (std::thread& t : pool)
        t.join();
    return epix;
}

} // namespace capriccio::samples
