#include "capriccio/paint/dab_footprint.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec4.hpp>

#include "core/simd_clones.h"

namespace capriccio::paint {
namespace {

constexpr float kFar = 1e30f; // q for pixels whose ray misses the disc's plane

double focal(const Camera& camera) noexcept {
    return std::sqrt(camera.intrinsics().fx * camera.intrinsics().fy);
}

/// Camera-space unit normal at (x, y): the imported normal, else one from the depth by one-sided
/// differences that take, on each axis, the closer neighbour (so a silhouette does not smear it).
glm::dvec3 camera_normal(const Camera& camera, const Plane<float>& depth,
                         const Plane<glm::vec3>* normals, int x, int y) noexcept {
    const glm::dmat3 rot(camera.world_to_camera());
    if (normals) {
        const glm::dvec3 n(normals->at(x, y));
        if (glm::dot(n, n) > 0.5)
            return glm::normalize(rot * n);
    }
    auto point = [&](int i, int j) {
        return camera.camera_point({i + 0.5, j + 0.5}, double(depth.at(i, j)));
    };
    auto closer = [&](int ax, int ay, int bx, int by) {
        const bool a_ok = depth.contains(ax, ay) && std::isfinite(depth.at(ax, ay));
        const bool b_ok = depth.contains(bx, by) && std::isfinite(depth.at(bx, by));
        const double c = depth.at(x, y);
        if (a_ok && (!b_ok || std::abs(depth.at(ax, ay) - c) <= std::abs(depth.at(bx, by) - c)))
            return point(ax, ay) - point(x, y);
        if (b_ok)
            return point(x, y) - point(bx, by);
        return glm::dvec3(0);
    };
    const glm::dvec3 dx = closer(x + 1, y, x - 1, y);
    const glm::dvec3 dy = closer(x, y + 1, x, y - 1);
    const glm::dvec3 n = glm::cross(dx, dy);
    return glm::dot(n, n) > 0 ? glm::normalize(n) : glm::dvec3(0, 0, -1);
}

void set_edge(DabFootprint& f, float hardness) noexcept {
    // A one-pixel anti-aliased edge centred on the radius, widened by softness.
    const float aa = 1.0f / std::max(f.radius_px, 0.5f);
    const float soft = std::max(1.0f - hardness, aa);
    f.edge = 1.0f + 0.5f * aa;
    f.inv_soft = 1.0f / soft;
}

/// Coverage from q; NaN-safe (std::max(0, NaN) is 0) and branch-free.
inline float coverage(float q, float edge, float inv_soft) noexcept {
    return std::min(std::max(0.0f, (edge - std::sqrt(q)) * inv_soft), 1.0f);
}

Rect image_rect(const Plane<float>& depth) noexcept {
    return {0, 0, depth.width(), depth.height()};
}

} // namespace

float pixels_per_unit(const Camera& camera, const Plane<float>& depth, int x, int y) noexcept {
    if (!depth.contains(x, y))
        return 0;
    const float d = depth.at(x, y);
    if (!std::isfinite(d) || d <= 0)
        return 0;
    return camera.kind() == ProjectionKind::Perspective ? float(focal(camera) / double(d))
                                                        : float(focal(camera));
}

DabFootprint dab_footprint(const Dab& dab, const Camera& camera, const Plane<float>& depth,
                           const Plane<glm::vec3>* normals) {
    DabFootprint f;
    f.cx = dab.x;
    f.cy = dab.y;
    if (dab.space == BrushSpace::Paper) {
        f.radius_px = std::max(dab.radius, 1e-3f);
        f.inv_r2 = 1.0f / (f.radius_px * f.radius_px);
        set_edge(f, dab.hardness);
        const float reach = f.radius_px * f.edge + 1;
        f.bounds = Rect{int(std::floor(dab.x - reach)), int(std::floor(dab.y - reach)),
                        int(std::ceil(dab.x + reach)), int(std::ceil(dab.y + reach))}
                       .intersected(image_rect(depth));
        f.valid = !f.bounds.empty() && dab.radius > 0;
        return f;
    }

    const int ix = int(std::floor(dab.x)), iy = int(std::floor(dab.y));
    if (!depth.contains(ix, iy) || !std::isfinite(depth.at(ix, iy)) || dab.radius <= 0)
        return f; // no surface under the centre: a perspective dab has nothing to lie on
    f.perspective = true;
    const double d = depth.at(ix, iy);
    glm::dvec3 n = camera_normal(camera, depth, normals, ix, iy);
    const glm::dvec3 on_surface = camera.camera_point({ix + 0.5, iy + 0.5}, d);

    // The camera-space ray through pixel coordinates p: origin + s · direction.
    auto origin = [&](double u, double v) { return camera.camera_point({u, v}, 0.0); };
    auto direction = [&](double u, double v) {
        return camera.camera_point({u, v}, 1.0) - origin(u, v);
    };
    // The disc's centre: where the ray through the exact dab centre meets the tangent plane of
    // the pixel under it (exact on planes, where the pixel centre and the dab centre differ).
    const glm::dvec3 o = origin(dab.x, dab.y), dir = direction(dab.x, dab.y);
    const double den = glm::dot(n, dir);
    const glm::dvec3 centre =
        std::abs(den) > 1e-9 ? o + (glm::dot(n, on_surface - o) / den) * dir : on_surface;

    f.n = glm::vec3(n);
    f.o0 = glm::vec3(origin(0, 0) - centre);
    f.ou = glm::vec3(origin(1, 0) - origin(0, 0));
    f.ov = glm::vec3(origin(0, 1) - origin(0, 0));
    f.d0 = glm::vec3(direction(0, 0));
    f.du = glm::vec3(direction(1, 0) - direction(0, 0));
    f.dv = glm::vec3(direction(0, 1) - direction(0, 0));
    const double r = dab.radius;
    f.inv_r2 = float(1.0 / (r * r));
    const double ppu =
        camera.kind() == ProjectionKind::Perspective ? focal(camera) / centre.z : focal(camera);
    f.radius_px = float(r * ppu);
    set_edge(f, dab.hardness);

    // Bounds: project the rim of the disc (slightly enlarged) and add a margin.
    const glm::dvec3 helper = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 e1 = glm::normalize(glm::cross(n, helper));
    const glm::dvec3 e2 = glm::cross(n, e1);
    const glm::dmat4& to_world = camera.camera_to_world();
    const double rim = r * double(f.edge) * 1.02;
    double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
    bool behind = false;
    constexpr int kRim = 64;
    for (int k = 0; k < kRim; ++k) {
        const double a = 6.283185307179586 * k / kRim;
        const glm::dvec3 p = centre + rim * (std::cos(a) * e1 + std::sin(a) * e2);
        const glm::dvec3 q = camera.project(glm::dvec3(to_world * glm::dvec4(p, 1.0)));
        behind = behind || (camera.kind() == ProjectionKind::Perspective && q.z <= 1e-6 * d);
        lo_x = std::min(lo_x, q.x);
        lo_y = std::min(lo_y, q.y);
        hi_x = std::max(hi_x, q.x);
        hi_y = std::max(hi_y, q.y);
    }
    const Rect image = image_rect(depth);
    if (behind) {
        f.bounds = image; // the disc reaches behind the eye: its image is unbounded
    } else {
        auto clampi = [](double v) { return int(std::clamp(v, -1e8, 1e8)); };
        f.bounds = Rect{clampi(std::floor(lo_x)) - 2, clampi(std::floor(lo_y)) - 2,
                        clampi(std::ceil(hi_x)) + 2, clampi(std::ceil(hi_y)) + 2}
                       .intersected(image);
    }
    f.valid = !f.bounds.empty();
    return f;
}

CAPRICCIO_SIMD_CLONES
void dab_coverage_row(const DabFootprint& f, int y, int x0, int x1, float* out) noexcept {
    const int n = x1 - x0;
    const float v = float(y) + 0.5f;
    const float edge = f.edge, inv_soft = f.inv_soft, inv_r2 = f.inv_r2;
    if (!f.perspective) {
        const float dy = v - f.cy;
        const float dy2 = dy * dy;
        const float u0 = float(x0) + 0.5f - f.cx;
        for (int i = 0; i < n; ++i) {
            const float dx = u0 + float(i);
            const float q = (dx * dx + dy2) * inv_r2;
            out[i] = coverage(q, edge, inv_soft);
        }
        return;
    }
    // Along a row the ray's origin and direction are affine in u; so are n·O and n·D.
    const glm::vec3 ov = f.o0 + v * f.ov, dv = f.d0 + v * f.dv;
    const glm::vec3 nrm = f.n;
    const float no_v = glm::dot(nrm, ov), no_u = glm::dot(nrm, f.ou);
    const float nd_v = glm::dot(nrm, dv), nd_u = glm::dot(nrm, f.du);
    for (int i = 0; i < n; ++i) {
        const float u = float(x0 + i) + 0.5f;
        const float s = -(no_v + u * no_u) / (nd_v + u * nd_u);
        const float px = ov.x + u * f.ou.x + s * (dv.x + u * f.du.x);
        const float py = ov.y + u * f.ou.y + s * (dv.y + u * f.du.y);
        const float pz = ov.z + u * f.ou.z + s * (dv.z + u * f.du.z);
        // Rays that meet the plane behind the eye (or never) are pushed out; NaN gives 0 below.
        const float q0 = (px * px + py * py + pz * pz) * inv_r2;
        // `s > 0 ? q0 : kFar` as a bit select, which GCC vectorises (the ternary it does not).
        const std::uint32_t front = 0u - std::uint32_t(s > 0.0f);
        const float q = std::bit_cast<float>((std::bit_cast<std::uint32_t>(q0) & front) |
                                             (std::bit_cast<std::uint32_t>(kFar) & ~front));
        out[i] = coverage(q, edge, inv_soft);
    }
}

} // namespace capriccio::paint
