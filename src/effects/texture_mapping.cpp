// Texel coordinates of pixels: one projective map per plane of the geometry, built from the
// camera's rays and the plane equation, so the texture lies exactly on the plane at its world
// size and its footprint comes from the map's derivatives.
#include "texture_mapping.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include <glm/geometric.hpp>

#include "capriccio/core/error.h"
#include "capriccio/geometry/geometry.h"
#include "capriccio/geometry/positions.h"
#include "core/simd_clones.h"
#include "effect_support.h"

namespace capriccio::effects {
namespace {

glm::dvec3 axis_vector(char axis) noexcept {
    return axis == 'x'   ? glm::dvec3(1, 0, 0)
           : axis == 'y' ? glm::dvec3(0, 1, 0)
                         : glm::dvec3(0, 0, 1);
}

/// Floors and roofs (normals within 45° of up) get world-aligned axes.
constexpr double kFloorCosine = 0.7071;

/// A shift of the texture along one of its axes, in tiles (one tile either way covers them all).
ParamSpec offset_param(std::string key, std::string label, std::string help) {
    return {.key = std::move(key),
            .label = std::move(label),
            .min = -1,
            .max = 1,
            .ui_min = -1,
            .ui_max = 1,
            .unit = "tiles",
            .default_value = 0.0,
            .help = std::move(help)};
}

} // namespace

std::vector<ParamSpec> mapping_params(const std::string& default_mapping, double default_size,
                                      double default_scale_px) {
    return {
        {.key = "mapping",
         .label = "Mapping",
         .type = ParamType::Choice,
         .default_value = default_mapping,
         .help = "paper: fixed to the picture; perspective: on each surface's plane, upright on "
                 "walls and world-aligned on floors; projected: along a world axis",
         .choices = {"paper", "perspective", "projected"}},
        {.key = "size",
         .label = "Size",
         .min = 1e-4,
         .max = 1e5,
         .ui_min = 0.05,
         .ui_max = 50,
         .unit = "scene units",
         .default_value = default_size,
         .help = "perspective and projected: the width of one tile of the texture on the surface",
         .logarithmic = true},
        {.key = "scale",
         .label = "Scale",
         .min = 1,
         .max = 1e5,
         .ui_min = 8,
         .ui_max = 1024,
         .unit = "px",
         .default_value = default_scale_px,
         .help = "paper: the width of one tile of the texture in pixels",
         .logarithmic = true},
        {.key = "rotation",
         .label = "Rotation",
         .min = -360,
         .max = 360,
         .ui_min = -180,
         .ui_max = 180,
         .unit = "deg",
         .default_value = 0.0,
         .help = "paper: the texture's rotation on the picture"},
        {.key = "axis",
         .label = "Projection axis",
         .type = ParamType::Choice,
         .default_value = std::string("z"),
         .help = "projected: the world axis the texture is projected along",
         .choices = {"x", "y", "z"}},
        offset_param("offset_u", "Offset across", "shifts the texture across, in tiles"),
        offset_param("offset_v", "Offset down", "shifts the texture down, in tiles"),
    };
}

MappingSettings mapping_settings(const EffectParams& params) {
    const std::string& m = params.text("mapping");
    return {.mapping = m == "paper"         ? TextureMapping::Paper
                       : m == "perspective" ? TextureMapping::Perspective
                                            : TextureMapping::Projected,
            .scale_px = params.number("scale"),
            .rotation_deg = params.number("rotation"),
            .size = params.number("size"),
            .axis = params.text("axis").front(),
            .offset_u = params.number("offset_u"),
            .offset_v = params.number("offset_v")};
}

TextureMapper::TextureMapper(const EffectContext& context, const MappingSettings& settings,
                             int texture_width)
    : m_settings(settings), m_texture_width(texture_width), m_geometry(context.geometry),
      m_depth(&context.depth) {
    const double w = texture_width;
    if (settings.mapping == TextureMapping::Paper) {
        const double k = w / settings.scale_px, a = settings.rotation_deg * M_PI / 180.0;
        const double c = std::cos(a) * k, s = std::sin(a) * k;
        m_planes.push_back({.hu = {float(c), float(s), float(settings.offset_u * w)},
                            .hv = {float(-s), float(c), float(settings.offset_v * w)},
                            .hw = {0, 0, 1}});
        return;
    }
    if (!m_geometry)
        throw ParameterError("texture mapping: perspective and projected mappings need the "
                             "geometry of the image");
    m_texels_per_unit = w / settings.size;
    m_up = context.input.units.up_axis == 'Y' ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
    const Camera& camera = m_geometry->camera;
    auto ray = [&](double px, double py, glm::dvec3& a, glm::dvec3& b) {
        a = camera.world_point({px, py}, 0.0);
        b = camera.world_point({px, py}, 1.0) - a;
    };
    ray(0, 0, m_a0, m_b0);
    ray(1, 0, m_ax, m_bx);
    ray(0, 1, m_ay, m_by);
    m_ax -= m_a0, m_bx -= m_b0, m_ay -= m_a0, m_by -= m_b0;
    m_planes.resize(m_geometry->planes.size());
    for (std::size_t i = 1; i < m_geometry->planes.size(); ++i) {
        const GeometryPlane& p = m_geometry->planes[i];
        m_planes[i] = plane_map(p.normal, p.distance, 0.5 * (p.bounds.x0 + p.bounds.x1),
                                0.5 * (p.bounds.y0 + p.bounds.y1));
    }
}

TextureMapper::Projective TextureMapper::plane_map(const glm::dvec3& normal, double distance,
                                                   double ref_x, double ref_y) const noexcept {
    // The texture's axes on this plane.
    glm::dvec3 eu, ev;
    if (m_settings.mapping == TextureMapping::Projected) {
        const int a = m_settings.axis - 'x';
        eu = axis_vector(char('x' + (a == 0 ? 1 : 0)));
        ev = axis_vector(char('x' + (a == 2 ? 1 : 2)));
    } else if (std::fabs(glm::dot(normal, m_up)) >= kFloorCosine) {
        eu = glm::dvec3(1, 0, 0);
        ev = m_up.z != 0 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, -1);
    } else {
        eu = glm::normalize(glm::cross(m_up, normal));
        ev = m_up;
    }
    // The ray through P is A(P) + t B(P); on the plane t = (distance − n·A) / (n·B), so
    // e·point = [(e·A)(n·B) + (e·B)(distance − n·A)] / (n·B): affine over affine in P for
    // pinhole (A constant) and orthographic (B constant) cameras alike.
    auto at = [&](double px, double py, const glm::dvec3& e, double& num, double& den) {
        const glm::dvec3 a = m_a0 + m_ax * px + m_ay * py, b = m_b0 + m_bx * px + m_by * py;
        den = glm::dot(normal, b);
        num = glm::dot(e, a) * den + glm::dot(e, b) * (distance - glm::dot(normal, a));
    };
    double hu[3], hv[3], hw[3];
    double n0, n1, n2, d0, d1, d2;
    at(0, 0, eu, n0, d0);
    at(1, 0, eu, n1, d1);
    at(0, 1, eu, n2, d2);
    const double k = m_texels_per_unit, w = m_texture_width;
    hw[0] = d1 - d0, hw[1] = d2 - d0, hw[2] = d0;
    hu[0] = k * (n1 - n0), hu[1] = k * (n2 - n0), hu[2] = k * n0;
    at(0, 0, ev, n0, d0);
    at(1, 0, ev, n1, d1);
    at(0, 1, ev, n2, d2);
    // Image rows run down, world up runs up: v is minus the height.
    hv[0] = -k * (n1 - n0), hv[1] = -k * (n2 - n0), hv[2] = -k * n0;
    // The offsets, in tiles, shift u and v by that many texture widths at every point.
    for (int i = 0; i < 3; ++i) {
        hu[i] += m_settings.offset_u * w * hw[i];
        hv[i] += m_settings.offset_v * w * hw[i];
    }
    // Whole tiles do not matter: shift the map so the plane's texels are near zero (float
    // precision), and scale it so that hw is of order one.
    const double ref_w = hw[0] * ref_x + hw[1] * ref_y + hw[2];
    if (std::fabs(ref_w) > 0) {
        const double tu = std::floor((hu[0] * ref_x + hu[1] * ref_y + hu[2]) / ref_w / w) * w;
        const double tv = std::floor((hv[0] * ref_x + hv[1] * ref_y + hv[2]) / ref_w / w) * w;
        for (int i = 0; i < 3; ++i)
            hu[i] -= tu * hw[i], hv[i] -= tv * hw[i];
    }
    const double norm =
        std::max({std::fabs(hw[0]) * ref_x, std::fabs(hw[1]) * ref_y, std::fabs(hw[2]), 1e-300});
    Projective p{};
    for (int i = 0; i < 3; ++i) {
        p.hu[i] = float(hu[i] / norm);
        p.hv[i] = float(hv[i] / norm);
        p.hw[i] = float(hw[i] / norm);
    }
    return p;
}

namespace {

/// Evaluates a projective map at pixel centre (px, py) into footprint i.
inline void evaluate(const TextureMapper::Projective& h, float px, float py,
                     TextureMapper::Footprints& f, int i) noexcept {
    const float w = h.hw[0] * px + h.hw[1] * py + h.hw[2];
    const float inv = 1.0f / w;
    const float u = (h.hu[0] * px + h.hu[1] * py + h.hu[2]) * inv;
    const float v = (h.hv[0] * px + h.hv[1] * py + h.hv[2]) * inv;
    // The derivatives of (u, v) along x and y: the pixel's footprint is the parallelogram they
    // span; its major axis is the longer, its minor width the area over that length.
    const float ux = (h.hu[0] - u * h.hw[0]) * inv, uy = (h.hu[1] - u * h.hw[1]) * inv;
    const float vx = (h.hv[0] - v * h.hw[0]) * inv, vy = (h.hv[1] - v * h.hw[1]) * inv;
    const float lx = ux * ux + vx * vx, ly = uy * uy + vy * vy;
    const bool along_x = lx >= ly;
    const float major = std::sqrt(along_x ? lx : ly);
    f.u[i] = u, f.v[i] = v;
    f.au[i] = along_x ? ux : uy, f.av[i] = along_x ? vx : vy;
    f.minor[i] = major > 0.0f ? std::fabs(ux * vy - uy * vx) / major : 0.0f;
}

/// The bits of a float: comparisons written on integers, which GCC vectorises (it will not
/// if-convert a float comparison that may trap).
inline std::int32_t bits_of(float v) noexcept {
    return std::bit_cast<std::int32_t>(v);
}

/// evaluate() for footprints [i0, i0 + n) of pixels x0 + i0, ... on one plane, in a loop that
/// vectorises: the same operations in the same order, so the same values.
CAPRICCIO_SIMD_CLONES
void evaluate_run(const TextureMapper::Projective& h, int x0, float py,
                  TextureMapper::Footprints& f, int i0, int n) noexcept {
    const float hw0 = h.hw[0], hw1 = h.hw[1], hw2 = h.hw[2];
    const float hu0 = h.hu[0], hu1 = h.hu[1], hu2 = h.hu[2];
    const float hv0 = h.hv[0], hv1 = h.hv[1], hv2 = h.hv[2];
    for (int i = i0; i < i0 + n; ++i) {
        const float px = float(x0 + i) + 0.5f;
        const float w = hw0 * px + hw1 * py + hw2;
        const float inv = 1.0f / w;
        const float u = (hu0 * px + hu1 * py + hu2) * inv;
        const float v = (hv0 * px + hv1 * py + hv2) * inv;
        const float ux = (hu0 - u * hw0) * inv, uy = (hu1 - u * hw1) * inv;
        const float vx = (hv0 - v * hw0) * inv, vy = (hv1 - v * hw1) * inv;
        const float lx = ux * ux + vx * vx, ly = uy * uy + vy * vy;
        // Both are sums of squares: as non-negative floats they order as their bits.
        const bool along_x = bits_of(lx) >= bits_of(ly);
        const float major = std::sqrt(pick(along_x, lx, ly));
        f.u[i] = u, f.v[i] = v;
        f.au[i] = pick(along_x, ux, uy), f.av[i] = pick(along_x, vx, vy);
        const float minor = std::fabs(ux * vy - uy * vx) / major;
        f.minor[i] = pick(bits_of(major) > 0, minor, 0.0f);
    }
}

inline void no_surface(TextureMapper::Footprints& f, int i) noexcept {
    f.u[i] = f.v[i] = f.au[i] = f.av[i] = 0.0f, f.minor[i] = -1.0f;
}

/// key[x − x0] = the plane whose map pixel x takes, 0 for none (background, curved surface), in
/// a loop that vectorises.
CAPRICCIO_SIMD_CLONES
void plane_keys(const float* depth, const std::uint32_t* ids, std::uint32_t planes, int x0, int x1,
                std::uint32_t* key) noexcept {
    for (int x = x0; x < x1; ++x) {
        const float d = depth[x];
        const std::uint32_t id = ids[x];
        const bool mapped = (d > 0.0f) & (d < INFINITY) & (id != 0) & (id < planes);
        key[x - x0] = mapped ? id : 0u;
    }
}

} // namespace

// (Not multiversioned itself: Clang cannot multiversion a member declared without the
// attribute; the kernels it calls are.)
void TextureMapper::map_row(int y, int x0, int x1, Footprints& f) const noexcept {
    const float py = float(y) + 0.5f;
    if (m_settings.mapping == TextureMapping::Paper) {
        evaluate_run(m_planes[0], x0, py, f, 0, x1 - x0);
        return;
    }
    const float* depth = m_depth->row(y).data();
    const std::uint32_t* ids = m_geometry->plane_id.row(y).data();
    // The runs of equal planes are found on the keys alone.
    std::uint32_t key[kMaxRow];
    plane_keys(depth, ids, std::uint32_t(m_planes.size()), x0, x1, key);
    for (int x = x0; x < x1; ++x) {
        const int i = x - x0;
        const float d = depth[x];
        const std::uint32_t id = key[i];
        if (id != 0) {
            // The run of pixels on this plane, mapped at once.
            int end = i + 1;
            while (end < x1 - x0 && key[end] == id)
                ++end;
            evaluate_run(m_planes[id], x0, py, f, i, end - i);
            x = x0 + end - 1;
        } else if (!(d > 0.0f && d < INFINITY)) {
            no_surface(f, i);
        } else {
            // A curved surface: the plane tangent at this pixel.
            const glm::dvec3 n = m_geometry->normal.at(x, y);
            if (glm::dot(n, n) < 0.5) {
                no_surface(f, i);
                continue;
            }
            const glm::dvec3 p = world_position(m_geometry->camera, x, y, d);
            const Projective h = plane_map(n, glm::dot(n, p), x + 0.5, y + 0.5);
            evaluate(h, float(x) + 0.5f, py, f, i);
        }
    }
}

} // namespace capriccio::effects
