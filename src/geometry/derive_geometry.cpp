// Per-pixel geometry from the z-buffer: the depth becomes s (inverse depth in perspective, depth
// in orthographic), which is affine in pixel coordinates on any plane; so extrapolation from one
// side predicts a neighbour exactly on a plane, and a failed prediction is an edge.
#include "capriccio/core/error.h"
#include "capriccio/core/parallel_for.h"
#include "geometry/geometry_internal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace capriccio {
namespace geometry_detail {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNoPair = -1.0f;

/// Depth to s; NaN where there is no surface (inf, NaN, or not in front of a pinhole).
inline float to_s(float z, bool perspective) noexcept {
    const bool ok = std::isfinite(z) && (!perspective || z > 0.0f);
    return ok ? (perspective ? 1.0f / z : z) : kNaN;
}

/// The smallest step between horizontal neighbours that differ by under 5 %: the quantum of
/// quantised depth, or a tiny float step for renders.
double estimate_quantum(const EPix& e, int threads) {
    const int h = e.height(), w = e.width();
    std::vector<float> row_min(std::size_t(h), kInf);
    parallel_for(
        0, h,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                const float* d = e.depth.row(y).data();
                float m = kInf;
                for (int x = 0; x + 1 < w; ++x) {
                    const float a = d[x], b = d[x + 1];
                    const float step = std::abs(b - a);
                    const bool ok = std::isfinite(a) && std::isfinite(b) && step > 0.0f &&
                                    step < 0.05f * std::abs(a);
                    m = ok ? std::min(m, step) : m;
                }
                row_min[std::size_t(y)] = m;
            }
        },
        threads);
    const float q = *std::min_element(row_min.begin(), row_min.end());
    return std::isfinite(q) ? double(q) : 0.0;
}

/// The 10th-percentile depth of the surface (near surfaces suffer quantisation most).
double near_depth(const EPix& e) {
    std::vector<float> sample;
    const auto px = e.depth.pixels();
    for (std::size_t i = 0; i < px.size(); i += 61)
        if (std::isfinite(px[i]) && px[i] > 0)
            sample.push_back(px[i]);
    if (sample.empty())
        return 1.0;
    auto nth = sample.begin() + std::ptrdiff_t(sample.size() / 10);
    std::nth_element(sample.begin(), nth, sample.end());
    return double(*nth);
}

/// s over `rect`, from the depth, with edge-aware box smoothing of radius setup.radius.
Window<float> make_s(const EPix& e, const Setup& st, Rect rect, int threads) {
    Window<float> s(rect, kNaN);
    const Rect image = Rect::of_size(e.width(), e.height());
    const int r = st.radius;
    if (r == 0) {
        parallel_for(
            rect.y0, rect.y1,
            [&](int y0, int y1) {
                for (int y = y0; y < y1; ++y) {
                    const float* d = e.depth.row(y).data();
                    float* o = s.row(y);
                    for (int x = rect.x0; x < rect.x1; ++x)
                        o[x - rect.x0] = to_s(d[x], st.perspective);
                }
            },
            threads);
        return s;
    }
    // Neighbours within this of the centre (in s) are averaged; beyond it they are another
    // surface. Both passes use the same rule, so the result is a function of the depth alone.
    const float q = st.quantum;
    const bool persp = st.perspective;
    auto tolerance = [q, persp](float c) {
        return persp ? 3.0f * q * c * c + 0.01f * c : 3.0f * q + 0.01f * std::abs(c);
    };
    const Rect hrect = rect.dilated(r).intersected(image);
    Window<float> hs(Rect{rect.x0, hrect.y0, rect.x1, hrect.y1}, kNaN);
    parallel_for(
        hrect.y0, hrect.y1,
        [&](int y0, int y1) {
            std::vector<float> line(static_cast<std::size_t>(hrect.width()));
            for (int y = y0; y < y1; ++y) {
                const float* d = e.depth.row(y).data();
                for (int x = hrect.x0; x < hrect.x1; ++x)
                    line[std::size_t(x - hrect.x0)] = to_s(d[x], persp);
                float* o = hs.row(y);
                for (int x = rect.x0; x < rect.x1; ++x) {
                    const float c = line[std::size_t(x - hrect.x0)];
                    const float tol = tolerance(c);
                    float sum = 0, n = 0;
                    const int a = std::max(hrect.x0, x - r), b = std::min(hrect.x1 - 1, x + r);
                    for (int k = a; k <= b; ++k) {
                        const float v = line[std::size_t(k - hrect.x0)];
                        const bool in = std::abs(v - c) <= tol; // false for NaN
                        sum += in ? v : 0.0f;
                        n += in ? 1.0f : 0.0f;
                    }
                    o[x - rect.x0] = c == c ? sum / n : kNaN;
                }
            }
        },
        threads);
    parallel_for(
        rect.y0, rect.y1,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                float* o = s.row(y);
                const int a = std::max(hrect.y0, y - r), b = std::min(hrect.y1 - 1, y + r);
                for (int x = rect.x0; x < rect.x1; ++x) {
                    const float c = hs.at(x, y);
                    const float tol = tolerance(c);
                    float sum = 0, n = 0;
                    for (int k = a; k <= b; ++k) {
                        const float v = hs.at(x, k);
                        const bool in = std::abs(v - c) <= tol;
                        sum += in ? v : 0.0f;
                        n += in ? 1.0f : 0.0f;
                    }
                    o[x - rect.x0] = c == c ? sum / n : kNaN;
                }
            }
        },
        threads);
    return s;
}

/// Strength in [0, 1] of the depth discontinuity between p and its neighbour q; kNoPair when
/// neither has a surface, 1 when only one has.
inline float pair_strength(float sm, float sp, float sq, float sn, float f, const Setup& st) {
    const bool vp = sp == sp, vq = sq == sq;
    const float e1 = std::abs(sq - (sm == sm ? 2.0f * sp - sm : sp));
    const float e2 = std::abs(sp - (sn == sn ? 2.0f * sq - sn : sq));
    const float e = std::min(e1, e2);
    const float near_s = std::max(sp, sq);
    const float jump = st.perspective ? e * f / near_s : e * f;
    const float noise = st.perspective ? st.quantum * f * near_s : st.quantum * f;
    const float threshold = std::max(kJumpFootprints, 4.0f * noise);
    const float strength = std::min(1.0f, jump / (2.0f * threshold));
    return vp && vq ? strength : (vp || vq ? 1.0f : kNoPair);
}

inline bool continuous(float strength) noexcept {
    return strength >= 0.0f && strength < 0.5f;
}

/// Gradient of s along one axis at p from its neighbours m1, m2 (before) and p1, p2 (after) and
/// the continuity of the pairs (m2,m1), (m1,p), (p,p1), (p1,p2).
inline float gradient(float m2, float m1, float s, float p1, float p2, bool c_mm, bool c_m,
                      bool c_p, bool c_pp, float tol) noexcept {
    const float e_after = c_p && c_pp ? std::abs(s - 2.0f * p1 + p2) : kInf;
    const float e_before = c_m && c_mm ? std::abs(s - 2.0f * m1 + m2) : kInf;
    const bool central = c_m && c_p && std::max(e_after, e_before) <= tol;
    const bool after = c_p && (!c_m || e_after <= e_before);
    return central ? 0.5f * (p1 - m1) : after ? p1 - s : c_m ? s - m1 : 0.0f;
}

inline glm::vec3 camera_point(const Setup& st, float u, float v, float s) noexcept {
    const float z = st.perspective ? 1.0f / s : s;
    const float rx = (u - st.cx) / st.fx, ry = -(v - st.cy) / st.fy;
    return st.perspective ? glm::vec3(rx * z, ry * z, z) : glm::vec3(rx, ry, z);
}

inline std::uint8_t to_byte(float v) noexcept {
    return std::uint8_t(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
}

} // namespace

Setup make_setup(const EPix& e, const GeometryOptions& o) {
    Setup st;
    const Camera& c = e.camera;
    st.perspective = c.kind() == ProjectionKind::Perspective;
    st.fx = float(c.intrinsics().fx);
    st.fy = float(c.intrinsics().fy);
    st.cx = float(c.intrinsics().cx);
    st.cy = float(c.intrinsics().cy);
    const glm::dmat3 c2w(c.camera_to_world());
    st.camera_to_world = glm::mat3(c2w);
    st.normal_to_world = glm::mat3(glm::transpose(glm::inverse(c2w)));
    st.quantum = float(o.depth_quantum);
    // Quantisation noise in footprints at the near surfaces: the slope error of one pixel.
    const double f = 0.5 * (c.intrinsics().fx + c.intrinsics().fy);
    const double sigma =
        st.perspective ? o.depth_quantum * f / o.reference_depth : o.depth_quantum * f;
    st.radius = o.smoothing_radius >= 0
                    ? o.smoothing_radius
                    : (sigma < 0.02 ? 0 : std::min(12, int(std::ceil(4.0 * std::sqrt(sigma)))));
    const double residual = sigma / std::pow(1.0 + st.radius, 1.5);
    st.noise_deg = float(std::atan(residual) * 180.0 / M_PI);
    return st;
}

void derive_pixels(Geometry& g, const EPix& e, const Setup& st, Rect out) {
    const Rect image = Rect::of_size(e.width(), e.height());
    out = out.intersected(image);
    if (out.empty())
        return;
    const int threads = g.options.threads;
    const Rect srect = out.dilated(kHalo).intersected(image);
    const Window<float> s = make_s(e, st, srect, threads);
    auto s_at = [&](int x, int y) { return srect.contains(x, y) ? s.at(x, y) : kNaN; };

    // Pass A: discontinuity strength of the pairs (p, p + x) and (p, p + y).
    const Rect arect = out.dilated(3).intersected(image);
    Window<float> jr(arect.dilated(3), kNoPair), jd(arect.dilated(3), kNoPair);
    parallel_for(
        arect.y0, arect.y1,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y)
                for (int x = arect.x0; x < arect.x1; ++x) {
                    const float sp = s_at(x, y);
                    jr.at(x, y) = x + 1 < image.x1
                                      ? pair_strength(s_at(x - 1, y), sp, s_at(x + 1, y),
                                                      s_at(x + 2, y), st.fx, st)
                                      : kNoPair;
                    jd.at(x, y) = y + 1 < image.y1
                                      ? pair_strength(s_at(x, y - 1), sp, s_at(x, y + 1),
                                                      s_at(x, y + 2), st.fy, st)
                                      : kNoPair;
                }
        },
        threads);

    // Pass B: normals from the depth, and the final normals (imported where asked and present).
    const Rect nrect = out.dilated(1).intersected(image);
    Window<glm::vec3> nd(nrect.dilated(1), glm::vec3(0.0f)), nf(nrect.dilated(1), glm::vec3(0.0f));
    const bool imported = g.options.normal_source == NormalSource::Auto && e.normal.has_value();
    const float tol_fp = 0.02f + st.quantum * 0.5f * (st.fx + st.fy);
    parallel_for(
        nrect.y0, nrect.y1,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y)
                for (int x = nrect.x0; x < nrect.x1; ++x) {
                    const float sp = s.at(x, y);
                    const float tol = st.perspective ? tol_fp * sp / st.fx : tol_fp / st.fx;
                    const float gu =
                        gradient(s_at(x - 2, y), s_at(x - 1, y), sp, s_at(x + 1, y), s_at(x + 2, y),
                                 continuous(jr.at(x - 2, y)), continuous(jr.at(x - 1, y)),
                                 continuous(jr.at(x, y)), continuous(jr.at(x + 1, y)), tol);
                    const float gv =
                        gradient(s_at(x, y - 2), s_at(x, y - 1), sp, s_at(x, y + 1), s_at(x, y + 2),
                                 continuous(jd.at(x, y - 2)), continuous(jd.at(x, y - 1)),
                                 continuous(jd.at(x, y)), continuous(jd.at(x, y + 1)), tol);
                    const float u = float(x) + 0.5f, v = float(y) + 0.5f;
                    const glm::vec3 ncam =
                        st.perspective ? -glm::vec3(gu * st.fx, -gv * st.fy,
                                                    sp - gu * (u - st.cx) - gv * (v - st.cy))
                                       : glm::vec3(gu * st.fx, -gv * st.fy, -1.0f);
                    const glm::vec3 nw = st.normal_to_world * ncam;
                    const float len2 = glm::dot(nw, nw);
                    const bool valid = sp == sp && len2 > 0.0f;
                    const glm::vec3 n = valid ? nw / std::sqrt(len2) : glm::vec3(0.0f);
                    nd.at(x, y) = n;
                    glm::vec3 m = imported ? e.normal->at(x, y) : glm::vec3(0.0f);
                    const float ml2 = glm::dot(m, m);
                    m = ml2 > 0.25f ? m / std::sqrt(ml2) : n;
                    nf.at(x, y) = valid ? m : glm::vec3(0.0f);
                }
        },
        threads);

    // Pass C: the stored buffers inside `out`.
    const float cos_curv = 1.0f - std::cos(float(20.0 * M_PI / 180.0));
    const float cos_disagree = float(std::cos(kNormalDisagreementDeg * M_PI / 180.0));
    parallel_for(
        out.y0, out.y1,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y)
                for (int x = out.x0; x < out.x1; ++x) {
                    const float sp = s.at(x, y);
                    const bool valid = sp == sp;
                    const glm::vec3 n = nf.at(x, y);
                    const float j[4] = {jr.at(x, y), jr.at(x - 1, y), jd.at(x, y), jd.at(x, y - 1)};
                    const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
                    float sil = 0, crease = 0;
                    const glm::vec3 pc = camera_point(st, float(x) + 0.5f, float(y) + 0.5f, sp);
                    float kappa[2] = {0, 0};
                    bool ok[4];
                    glm::vec3 nq[4], dp[4];
                    for (int k = 0; k < 4; ++k) {
                        const int qx = x + dx[k], qy = y + dy[k];
                        sil = std::max(sil, j[k]);
                        const bool cont = continuous(j[k]);
                        nq[k] = cont ? nf.at(qx, qy) : n;
                        const float c = 1.0f - glm::dot(n, nq[k]);
                        crease = std::max(crease, cont ? c : 0.0f);
                        ok[k] = cont && c < cos_curv;
                        const float sq = cont ? s.at(qx, qy) : sp;
                        dp[k] = st.camera_to_world *
                                (camera_point(st, float(qx) + 0.5f, float(qy) + 0.5f, sq) - pc);
                    }
                    for (int a = 0; a < 2; ++a) {
                        const int f = 2 * a, b = 2 * a + 1; // forward, backward neighbour
                        const glm::vec3 dn = ok[f] && ok[b] ? nq[f] - nq[b]
                                             : ok[f]        ? nq[f] - n
                                                            : n - nq[b];
                        const glm::vec3 dpos = ok[f] && ok[b] ? dp[f] - dp[b]
                                               : ok[f]        ? dp[f]
                                                              : -dp[b];
                        const float l2 = glm::dot(dpos, dpos);
                        kappa[a] = (ok[f] || ok[b]) && l2 > 0.0f ? glm::dot(dn, dpos) / l2 : 0.0f;
                    }
                    const int axes = int(ok[0] || ok[1]) + int(ok[2] || ok[3]);
                    g.curvature.at(x, y) =
                        valid && axes > 0 ? (kappa[0] + kappa[1]) / float(axes) : 0.0f;
                    g.normal.at(x, y) = n;
                    g.silhouette.at(x, y) = valid ? to_byte(sil) : 0;
                    const std::uint8_t cr = valid ? to_byte(std::sqrt(std::max(crease, 0.0f))) : 0;
                    g.crease.at(x, y) = cr;
                    const std::uint32_t mat = e.material.at(x, y);
                    bool mat_edge = false;
                    for (int k = 0; k < 4; ++k) {
                        const int qx = x + dx[k], qy = y + dy[k];
                        mat_edge =
                            mat_edge || (image.contains(qx, qy) && e.material.at(qx, qy) != mat);
                    }
                    g.material_edge.at(x, y) = mat_edge ? 255 : 0;
                    if (imported)
                        g.normal_disagrees.at(x, y) = valid && sil < 0.5f && cr < 77 &&
                                                      glm::dot(n, nd.at(x, y)) < cos_disagree;
                }
        },
        threads);
}

} // namespace geometry_detail

using namespace geometry_detail;

namespace {

void check_input(const EPix& e) {
    if (e.depth.width() != e.camera.width() || e.depth.height() != e.camera.height() ||
        e.depth.empty())
        throw ParameterError("geometry: the EPix has no depth of its camera's size");
    if (e.material.width() != e.depth.width() || e.material.height() != e.depth.height())
        throw ParameterError("geometry: the EPix's material plane is not of its depth's size");
}

/// Counts the normal check over the whole image (cheap beside the derivation).
void count_normal_check(Geometry& g) {
    if (!g.normal_check.imported)
        return;
    std::size_t compared = 0, disagreeing = 0;
    for (int y = 0; y < g.height(); ++y)
        for (int x = 0; x < g.width(); ++x) {
            const bool surface = g.normal.at(x, y) != glm::vec3(0.0f);
            const bool edge = g.silhouette.at(x, y) >= kEdgeThreshold || g.crease.at(x, y) >= 77;
            compared += surface && !edge;
            disagreeing += g.normal_disagrees.at(x, y);
        }
    g.normal_check.compared = compared;
    g.normal_check.disagreeing = disagreeing;
}

} // namespace

Geometry derive_geometry(const EPix& e, const GeometryOptions& options) {
    check_input(e);
    Geometry g;
    g.camera = e.camera;
    g.options = options;
    if (!(g.options.depth_quantum > 0))
        g.options.depth_quantum = estimate_quantum(e, options.threads);
    if (!(g.options.reference_depth > 0))
        g.options.reference_depth = near_depth(e);
    const Setup st = make_setup(e, g.options);
    g.options.smoothing_radius = st.radius;
    const int w = e.width(), h = e.height();
    g.normal = Plane<glm::vec3>(w, h);
    g.curvature = Plane<float>(w, h);
    g.silhouette = Plane<std::uint8_t>(w, h);
    g.crease = Plane<std::uint8_t>(w, h);
    g.material_edge = Plane<std::uint8_t>(w, h);
    g.plane_id = Plane<std::uint32_t>(w, h);
    g.orientation_id = Plane<std::uint16_t>(w, h);
    g.normal_check.imported = options.normal_source == NormalSource::Auto && e.normal.has_value();
    if (g.normal_check.imported)
        g.normal_disagrees = Plane<std::uint8_t>(w, h);
    derive_pixels(g, e, st, Rect::of_size(w, h));
    count_normal_check(g);
    segment_planes(g, e, st);
    return g;
}

void update_geometry(Geometry& g, const EPix& e, Rect region) {
    check_input(e);
    if (e.width() != g.width() || e.height() != g.height() || !(e.camera == g.camera))
        throw ParameterError("geometry: update with an EPix of another size or camera");
    const bool imported = g.options.normal_source == NormalSource::Auto && e.normal.has_value();
    if (imported != g.normal_check.imported) {
        g = derive_geometry(e, g.options);
        return;
    }
    const Setup st = make_setup(e, g.options);
    derive_pixels(g, e, st, region.dilated(kHalo + st.radius));
    count_normal_check(g);
    segment_planes(g, e, st);
}

} // namespace capriccio
