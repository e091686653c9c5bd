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

/// s over `rect` into `s` (whose rect contains `rect`), from the depth, with edge-aware box
/// smoothing of radius setup.radius.
void make_s(const EPix& e, const Setup& st, Rect rect, int threads, Window<float>& s) {
    const Rect image = Rect::of_size(e.width(), e.height());
    const int r = st.radius;
    const int off = rect.x0 - s.rect().x0;
    const bool persp = st.perspective;
    if (r == 0) {
        parallel_for(
            rect.y0, rect.y1,
            [&](int y0, int y1) {
                for (int y = y0; y < y1; ++y) {
                    const float* d = e.depth.row(y).data() + rect.x0;
                    float* o = s.row(y) + off;
                    const int n = rect.width();
                    for (int i = 0; i < n; ++i)
                        o[i] = to_s(d[i], persp);
                }
            },
            threads);
        return;
    }
    // Neighbours within this of the centre (in s) are averaged; beyond it they are another
    // surface. Both passes use the same rule, so the result is a function of the depth alone.
    const float q = st.quantum;
    auto tolerance = [q, persp](float c) {
        return persp ? 3.0f * q * c * c + 0.01f * c : 3.0f * q + 0.01f * std::abs(c);
    };
    const Rect hrect = rect.dilated(r).intersected(image);
    Window<float> hs(Rect{rect.x0, hrect.y0, rect.x1, hrect.y1}, kNaN);
    parallel_for(
        hrect.y0, hrect.y1,
        [&](int y0, int y1) {
            std::vector<float> line(static_cast<std::size_t>(hrect.width()));
            float* l = line.data();
            for (int y = y0; y < y1; ++y) {
                const float* d = e.depth.row(y).data();
                for (int x = hrect.x0; x < hrect.x1; ++x)
                    l[x - hrect.x0] = to_s(d[x], persp);
                float* o = hs.row(y);
                for (int x = rect.x0; x < rect.x1; ++x) {
                    const float c = l[x - hrect.x0];
                    const float tol = tolerance(c);
                    float sum = 0, n = 0;
                    const int a = std::max(hrect.x0, x - r), b = std::min(hrect.x1 - 1, x + r);
                    for (int k = a; k <= b; ++k) {
                        const float v = l[k - hrect.x0];
                        const bool in = std::abs(v - c) <= tol; // false for NaN
                        sum += in ? v : 0.0f;
                        n += in ? 1.0f : 0.0f;
                    }
                    o[x - rect.x0] = c == c ? sum / n : kNaN;
                }
            }
        },
        threads);
    // Vertical pass, row-wise: each output accumulates rows a..b in the same order as a column
    // loop would, so the sums are identical.
    parallel_for(
        rect.y0, rect.y1,
        [&](int y0, int y1) {
            const int n = rect.width();
            std::vector<float> sums(static_cast<std::size_t>(n)), counts(sums.size()),
                tols(sums.size());
            float* sm = sums.data();
            float* cn = counts.data();
            float* tl = tols.data();
            for (int y = y0; y < y1; ++y) {
                const float* c = hs.row(y);
                for (int i = 0; i < n; ++i) {
                    tl[i] = tolerance(c[i]);
                    sm[i] = 0.0f;
                    cn[i] = 0.0f;
                }
                const int a = std::max(hrect.y0, y - r), b = std::min(hrect.y1 - 1, y + r);
                for (int k = a; k <= b; ++k) {
                    const float* v = hs.row(k);
                    for (int i = 0; i < n; ++i) {
                        const bool in = std::abs(v[i] - c[i]) <= tl[i];
                        sm[i] += in ? v[i] : 0.0f;
                        cn[i] += in ? 1.0f : 0.0f;
                    }
                }
                float* o = s.row(y) + off;
                for (int i = 0; i < n; ++i)
                    o[i] = c[i] == c[i] ? sm[i] / cn[i] : kNaN;
            }
        },
        threads);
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

namespace {
/// Scratch storage kept per calling thread between derivations: the windows are large, and
/// fresh allocations of them are dominated by page faults.
struct Scratch {
    std::vector<float> s, jr, jd;
    std::vector<glm::vec3> nd, nf;
};
Scratch& scratch() {
    static thread_local Scratch sc;
    return sc;
}
} // namespace

void derive_pixels(Geometry& g, const EPix& e, const Setup& st, Rect out) {
    const Rect image = Rect::of_size(e.width(), e.height());
    out = out.intersected(image);
    if (out.empty())
        return;
    const int threads = g.options.threads;
    const int iw = image.x1, ih = image.y1;
    const bool persp = st.perspective;
    const Rect srect = out.dilated(kHalo).intersected(image);
    // s with a NaN border of 2: reads outside srect see NaN, as if clipped.
    Scratch& sc = scratch();
    Window<float> s(srect.dilated(2), kNaN, std::move(sc.s));
    make_s(e, st, srect, threads, s);
    const int sx0 = s.rect().x0;
    auto srow = [&](int y) { return s.row(y) - sx0; }; // indexed by x

    // Pass A: discontinuity strength of the pairs (p, p + x) and (p, p + y).
    const Rect arect = out.dilated(3).intersected(image);
    Window<float> jr(arect.dilated(3), kNoPair, std::move(sc.jr));
    Window<float> jd(arect.dilated(3), kNoPair, std::move(sc.jd));
    const int jx0 = jr.rect().x0;
    parallel_for(
        arect.y0, arect.y1,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                const float* sm = srow(y - 1);
                const float* sp = srow(y);
                const float* s1 = srow(y + 1);
                const float* s2 = srow(y + 2);
                float* r = jr.row(y) - jx0;
                float* d = jd.row(y) - jx0;
                const int xr = std::min(arect.x1, iw - 1);
                for (int x = arect.x0; x < xr; ++x)
                    r[x] = pair_strength(sp[x - 1], sp[x], sp[x + 1], sp[x + 2], st.fx, st);
                for (int x = std::max(xr, arect.x0); x < arect.x1; ++x)
                    r[x] = kNoPair;
                if (y + 1 < ih) {
                    for (int x = arect.x0; x < arect.x1; ++x)
                        d[x] = pair_strength(sm[x], sp[x], s1[x], s2[x], st.fy, st);
                } else {
                    for (int x = arect.x0; x < arect.x1; ++x)
                        d[x] = kNoPair;
                }
            }
        },
        threads);

    // Pass B: normals from the depth, and the final normals (imported where asked and present).
    const Rect nrect = out.dilated(1).intersected(image);
    Window<glm::vec3> nd(nrect.dilated(1), glm::vec3(0.0f), std::move(sc.nd));
    Window<glm::vec3> nf(nrect.dilated(1), glm::vec3(0.0f), std::move(sc.nf));
    const int nx0 = nd.rect().x0;
    const bool imported = g.options.normal_source == NormalSource::Auto && e.normal.has_value();
    const float tol_fp = 0.02f + st.quantum * 0.5f * (st.fx + st.fy);
    const glm::mat3 n2w = st.normal_to_world;
    parallel_for(
        nrect.y0, nrect.y1,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                const float* sv[5] = {srow(y - 2), srow(y - 1), srow(y), srow(y + 1), srow(y + 2)};
                const float* s0 = sv[2];
                const float* r = jr.row(y) - jx0;
                const float* dv[4] = {jd.row(y - 2) - jx0, jd.row(y - 1) - jx0, jd.row(y) - jx0,
                                      jd.row(y + 1) - jx0};
                glm::vec3* ndr = nd.row(y) - nx0;
                glm::vec3* nfr = nf.row(y) - nx0;
                const glm::vec3* imp = imported ? e.normal->row(y).data() : nullptr;
                const float v = float(y) + 0.5f;
                const float vterm = v - st.cy;
                for (int x = nrect.x0; x < nrect.x1; ++x) {
                    const float sp = s0[x];
                    const float tol = persp ? tol_fp * sp / st.fx : tol_fp / st.fx;
                    const float gu = gradient(s0[x - 2], s0[x - 1], sp, s0[x + 1], s0[x + 2],
                                              continuous(r[x - 2]), continuous(r[x - 1]),
                                              continuous(r[x]), continuous(r[x + 1]), tol);
                    const float gv = gradient(sv[0][x], sv[1][x], sp, sv[3][x], sv[4][x],
                                              continuous(dv[0][x]), continuous(dv[1][x]),
                                              continuous(dv[2][x]), continuous(dv[3][x]), tol);
                    const float u = float(x) + 0.5f;
                    const glm::vec3 ncam = persp ? -glm::vec3(gu * st.fx, -gv * st.fy,
                                                              sp - gu * (u - st.cx) - gv * vterm)
                                                 : glm::vec3(gu * st.fx, -gv * st.fy, -1.0f);
                    const glm::vec3 nw = n2w * ncam;
                    const float len2 = glm::dot(nw, nw);
                    const bool valid = sp == sp && len2 > 0.0f;
                    const glm::vec3 n = valid ? nw / std::sqrt(len2) : glm::vec3(0.0f);
                    ndr[x] = n;
                    glm::vec3 m = imported ? imp[x] : glm::vec3(0.0f);
                    const float ml2 = glm::dot(m, m);
                    m = ml2 > 0.25f ? m / std::sqrt(ml2) : n;
                    nfr[x] = valid ? m : glm::vec3(0.0f);
                }
            }
        },
        threads);

    // Pass C: the stored buffers inside `out`.
    const float cos_curv = 1.0f - std::cos(float(20.0 * M_PI / 180.0));
    const float cos_disagree = float(std::cos(kNormalDisagreementDeg * M_PI / 180.0));
    // Per-column and per-row camera ray terms, exactly as camera_point computes them.
    std::vector<float> rx_tab(std::size_t(out.width() + 2));
    for (int x = out.x0 - 1; x <= out.x1; ++x)
        rx_tab[std::size_t(x - out.x0 + 1)] = (float(x) + 0.5f - st.cx) / st.fx;
    const float* rxt = rx_tab.data() - (out.x0 - 1); // indexed by x
    const glm::mat3 c2w = st.camera_to_world;
    const int w = g.width();
    parallel_for(
        out.y0, out.y1,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                const float* s0 = srow(y);
                const float* su = srow(y - 1);
                const float* sd = srow(y + 1);
                const float* r = jr.row(y) - jx0;
                const float* d0 = jd.row(y) - jx0;
                const float* du = jd.row(y - 1) - jx0;
                const glm::vec3* n0 = nf.row(y) - nx0;
                const glm::vec3* nu = nf.row(y - 1) - nx0;
                const glm::vec3* ndn = nf.row(y + 1) - nx0;
                const glm::vec3* ndr = nd.row(y) - nx0;
                const float ry0 = -((float(y) + 0.5f) - st.cy) / st.fy;
                const float ryu = -((float(y - 1) + 0.5f) - st.cy) / st.fy;
                const float ryd = -((float(y + 1) + 0.5f) - st.cy) / st.fy;
                const std::uint32_t* mat = e.material.row(y).data();
                const std::uint32_t* matu = y > 0 ? e.material.row(y - 1).data() : mat;
                const std::uint32_t* matd = y + 1 < ih ? e.material.row(y + 1).data() : mat;
                const std::size_t ro = std::size_t(y) * std::size_t(w);
                float* curv = g.curvature.data() + ro;
                glm::vec3* nout = g.normal.data() + ro;
                std::uint8_t* silo = g.silhouette.data() + ro;
                std::uint8_t* cro = g.crease.data() + ro;
                std::uint8_t* mato = g.material_edge.data() + ro;
                std::uint8_t* dis = imported ? g.normal_disagrees.data() + ro : nullptr;
                for (int x = out.x0; x < out.x1; ++x) {
                    const float sp = s0[x];
                    const bool valid = sp == sp;
                    const glm::vec3 n = n0[x];
                    const float j[4] = {r[x], r[x - 1], d0[x], du[x]};
                    const float sn[4] = {s0[x + 1], s0[x - 1], sd[x], su[x]};
                    const glm::vec3 nn[4] = {n0[x + 1], n0[x - 1], ndn[x], nu[x]};
                    const float rxq[4] = {rxt[x + 1], rxt[x - 1], rxt[x], rxt[x]};
                    const float ryq[4] = {ry0, ry0, ryd, ryu};
                    float sil = 0, crease = 0;
                    const float zp = persp ? 1.0f / sp : sp;
                    const glm::vec3 pc =
                        persp ? glm::vec3(rxt[x] * zp, ry0 * zp, zp) : glm::vec3(rxt[x], ry0, zp);
                    float kappa[2] = {0, 0};
                    bool ok[4];
                    glm::vec3 nq[4], dp[4];
                    for (int k = 0; k < 4; ++k) {
                        sil = std::max(sil, j[k]);
                        const bool cont = continuous(j[k]);
                        nq[k] = cont ? nn[k] : n;
                        const float c = 1.0f - glm::dot(n, nq[k]);
                        crease = std::max(crease, cont ? c : 0.0f);
                        ok[k] = cont && c < cos_curv;
                        const float sq = cont ? sn[k] : sp;
                        const float zq = persp ? 1.0f / sq : sq;
                        const glm::vec3 pq = persp ? glm::vec3(rxq[k] * zq, ryq[k] * zq, zq)
                                                   : glm::vec3(rxq[k], ryq[k], zq);
                        dp[k] = c2w * (pq - pc);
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
                    curv[x] = valid && axes > 0 ? (kappa[0] + kappa[1]) / float(axes) : 0.0f;
                    nout[x] = n;
                    silo[x] = valid ? to_byte(sil) : 0;
                    const std::uint8_t cr = valid ? to_byte(std::sqrt(std::max(crease, 0.0f))) : 0;
                    cro[x] = cr;
                    const std::uint32_t m = mat[x];
                    const bool mat_edge = (x + 1 < iw && mat[x + 1] != m) ||
                                          (x > 0 && mat[x - 1] != m) || matd[x] != m ||
                                          matu[x] != m;
                    mato[x] = mat_edge ? 255 : 0;
                    if (imported)
                        dis[x] =
                            valid && sil < 0.5f && cr < 77 && glm::dot(n, ndr[x]) < cos_disagree;
                }
            }
        },
        threads);
    sc.s = s.release();
    sc.jr = jr.release();
    sc.jd = jd.release();
    sc.nd = nd.release();
    sc.nf = nf.release();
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
