// Per-pixel geometry from the z-buffer: the depth becomes s (inverse depth in perspective, depth
// in orthographic), which is affine in pixel coordinates on any plane; so extrapolation from one
// side predicts a neighbour exactly on a plane, and a failed prediction is an edge.
//
// The stages (s, pair discontinuities, normals, stored buffers) run over each band of rows as a
// pipeline of a few rows per stage held in rings: the intermediate rows stay in cache instead of
// image-sized scratch buffers, and every row loop is a plain loop over floats (structure of
// arrays) that the compiler vectorises. Each stored value is the same function of the depth
// wherever a band starts, so the result does not depend on the thread count or on `out`.
#include "capriccio/core/parallel_for.h"
#include "core/simd_clones.h"
#include "geometry/geometry_internal.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <vector>

namespace capriccio::geometry_detail {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNoPair = -1.0f;

/// Depth to s; NaN where there is no surface (inf, NaN, or not in front of a pinhole).
inline float to_s(float z, bool perspective) noexcept {
    const bool ok = std::isfinite(z) && (!perspective || z > 0.0f);
    return ok ? (perspective ? 1.0f / z : z) : kNaN;
}

/// Strength in [0, 1] of the depth discontinuity between p and its neighbour q; kNoPair when
/// neither has a surface, 1 when only one has. The projection kind is a template parameter: a
/// run-time bool selecting between floats keeps GCC 12 from vectorising the loop.
template <bool Persp>
inline float pair_strength(float sm, float sp, float sq, float sn, float f,
                           float quantum) noexcept {
    const bool vp = sp == sp, vq = sq == sq;
    const float e1 = std::abs(sq - (sm == sm ? 2.0f * sp - sm : sp));
    const float e2 = std::abs(sp - (sn == sn ? 2.0f * sq - sn : sq));
    const float e = std::min(e1, e2);
    const float near_s = std::max(sp, sq);
    // jump / (2 · threshold) with jump = e·f / near_s in perspective: one division.
    const float noise = Persp ? quantum * f * near_s : quantum * f;
    const float threshold = std::max(kJumpFootprints, 4.0f * noise);
    const float scale = Persp ? near_s * (2.0f * threshold) : 2.0f * threshold;
    const float strength = std::min(1.0f, (e * f) / scale);
    // One select per value (GCC vectorises no nested selects).
    const float one_side = (vp | vq) ? 1.0f : kNoPair;
    return (vp & vq) ? strength : one_side;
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
    // A crease is where one side is straight (within the tolerance) and the other bends: there
    // the difference is one-sided, towards the straight side. On a plane both sides are
    // straight, on a smooth curve both bend: the central difference is exact, or second order.
    const bool crease = std::min(e_after, e_before) <= tol && std::max(e_after, e_before) > tol;
    const bool central = c_m && c_p && !crease;
    const bool after = c_p && (!c_m || e_after <= e_before);
    return central ? 0.5f * (p1 - m1) : after ? p1 - s : c_m ? s - m1 : 0.0f;
}

inline std::uint8_t to_byte(float v) noexcept {
    return std::uint8_t(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
}

/// What the stored-buffer kernel knows of the camera.
struct Frame {
    float cos_curv;
    glm::mat3 c2w;
};

/// The pixel p of the stored-buffer kernel: s, depth, camera x and y, normal.
struct Centre {
    float s, z, x, y, nx, ny, nz;
};

/// One 4-neighbour of p: its normal if continuous (else p's), whether it counts for the
/// curvature, and its camera-space offset from p.
struct Neighbour {
    bool ok;
    float qx, qy, qz, dx, dy, dz;
};

/// The neighbour with discontinuity strength j, depth zn, normal m and camera ray (rxq, ryq);
/// raises the silhouette and crease strengths of p. Across a discontinuity the neighbour's
/// normal and depth are taken as p's.
template <bool Persp>
[[gnu::always_inline]] inline Neighbour neighbour(const Frame& f, const Centre& p, float j,
                                                  float zn, float mx, float my, float mz, float rxq,
                                                  float ryq, float& sil, float& crease) noexcept {
    sil = std::max(sil, j);
    const bool cont = continuous(j);
    Neighbour b;
    b.qx = cont ? mx : p.nx;
    b.qy = cont ? my : p.ny;
    b.qz = cont ? mz : p.nz;
    const float c = 1.0f - (p.nx * b.qx + p.ny * b.qy + p.nz * b.qz);
    crease = std::max(crease, cont ? c : 0.0f);
    b.ok = cont & (c < f.cos_curv);
    // As a bit select: GCC 12 vectorises no float select here ("no vectype").
    const std::uint32_t keep = 0u - std::uint32_t(cont);
    const float zq = std::bit_cast<float>((std::bit_cast<std::uint32_t>(zn) & keep) |
                                          (std::bit_cast<std::uint32_t>(p.z) & ~keep));
    b.dx = (Persp ? rxq * zq : rxq) - p.x;
    b.dy = (Persp ? ryq * zq : ryq) - p.y;
    b.dz = zq - p.z;
    return b;
}

/// Normal curvature of p along one axis from its forward (f) and backward (b) neighbour.
[[gnu::always_inline]] inline float axis_curvature(const Frame& frame, const Centre& p,
                                                   const Neighbour& f,
                                                   const Neighbour& b) noexcept {
    // One select per value and bitwise logic: GCC vectorises neither nested selects nor
    // short-circuit conditions here.
    const float fx = f.ok ? f.qx - p.nx : p.nx - b.qx;
    const float fy = f.ok ? f.qy - p.ny : p.ny - b.qy;
    const float fz = f.ok ? f.qz - p.nz : p.nz - b.qz;
    const float gx = f.ok ? f.dx : -b.dx;
    const float gy = f.ok ? f.dy : -b.dy;
    const float gz = f.ok ? f.dz : -b.dz;
    const float cx = f.qx - b.qx, cy = f.qy - b.qy, cz = f.qz - b.qz;
    const float ex = f.dx - b.dx, ey = f.dy - b.dy, ez = f.dz - b.dz;
    const bool both = f.ok & b.ok;
    const float dnx = both ? cx : fx;
    const float dny = both ? cy : fy;
    const float dnz = both ? cz : fz;
    // The step along the surface, chosen in camera space and then turned to the world once
    // (the normals are world normals).
    const float vx = both ? ex : gx;
    const float vy = both ? ey : gy;
    const float vz = both ? ez : gz;
    const glm::mat3& m = frame.c2w;
    const float px = m[0][0] * vx + m[1][0] * vy + m[2][0] * vz;
    const float py = m[0][1] * vx + m[1][1] * vy + m[2][1] * vz;
    const float pz = m[0][2] * vx + m[1][2] * vy + m[2][2] * vz;
    const float l2 = px * px + py * py + pz * pz;
    const float dot = dnx * px + dny * py + dnz * pz;
    const float kappa = dot / l2;
    const float k1 = l2 > 0.0f ? kappa : 0.0f;
    return (f.ok | b.ok) ? k1 : 0.0f;
}

/// Normals of pixels [x0, x1) of row t from the s rows t − 2 … t + 2 (sv0 … sv4, s0 = sv2) and
/// the discontinuities of the pairs: into nd (the depth's, only when `Imported`) and nf (final),
/// and with `Store` the final ones into the geometry's row too (`out`, vec3 as floats): a pass
/// of their own had to read them back. The outputs are restrict parameters (kept by not
/// inlining): GCC then vectorises without run-time alias checks.
template <bool Imported, bool Persp, bool Store>
CAPRICCIO_SIMD_CLONES_NOINLINE void
normals_span(int x0, int x1, const Setup st, float tol_fp, float vterm, const float* sv0,
             const float* sv1, const float* s0, const float* sv3, const float* sv4, const float* r,
             const float* dv0, const float* dv1, const float* dv2, const float* dv3,
             const glm::vec3* imp, float* __restrict ndx, float* __restrict ndy,
             float* __restrict ndz, float* __restrict nfx, float* __restrict nfy,
             float* __restrict nfz, float* __restrict out) noexcept {
    constexpr bool persp = Persp;
    const glm::mat3 m = st.normal_to_world;
    for (int x = x0; x < x1; ++x) {
        const float sp = s0[x];
        const float tol = persp ? tol_fp * sp / st.fx : tol_fp / st.fx;
        const float gu =
            gradient(s0[x - 2], s0[x - 1], sp, s0[x + 1], s0[x + 2], continuous(r[x - 2]),
                     continuous(r[x - 1]), continuous(r[x]), continuous(r[x + 1]), tol);
        const float gv = gradient(sv0[x], sv1[x], sp, sv3[x], sv4[x], continuous(dv0[x]),
                                  continuous(dv1[x]), continuous(dv2[x]), continuous(dv3[x]), tol);
        const float u = float(x) + 0.5f;
        // Camera normal: −(gu·fx, −gv·fy, s − gu·(u − cx) − gv·(v − cy)) in perspective.
        const float cxn = persp ? -(gu * st.fx) : gu * st.fx;
        const float cyn = persp ? gv * st.fy : -gv * st.fy;
        const float czn = persp ? -(sp - gu * (u - st.cx) - gv * vterm) : -1.0f;
        const float wx = m[0][0] * cxn + m[1][0] * cyn + m[2][0] * czn;
        const float wy = m[0][1] * cxn + m[1][1] * cyn + m[2][1] * czn;
        const float wz = m[0][2] * cxn + m[1][2] * cyn + m[2][2] * czn;
        const float len2 = wx * wx + wy * wy + wz * wz;
        const bool valid = sp == sp && len2 > 0.0f && len2 < kInf; // an overflow is no normal
        // One division (the divider is the kernels' scarcest unit), then three products.
        const float inv_len = 1.0f / std::sqrt(len2);
        const float qx = wx * inv_len, qy = wy * inv_len, qz = wz * inv_len;
        const float nx = valid ? qx : 0.0f;
        const float ny = valid ? qy : 0.0f;
        const float nz = valid ? qz : 0.0f;
        float fx = nx, fy = ny, fz = nz;
        if constexpr (Imported) {
            ndx[x] = nx;
            ndy[x] = ny;
            ndz[x] = nz;
            const glm::vec3 mi = imp[x];
            const float ml2 = mi.x * mi.x + mi.y * mi.y + mi.z * mi.z;
            const float ml = std::sqrt(ml2);
            const bool use = ml2 > 0.25f;
            const float ix = mi.x / ml, iy = mi.y / ml, iz = mi.z / ml;
            // nx, ny, nz are 0 already where there is no surface; one select per value lets GCC
            // vectorise (nested selects on two conditions do not).
            const float vx = valid ? ix : 0.0f, vy = valid ? iy : 0.0f, vz = valid ? iz : 0.0f;
            fx = use ? vx : nx;
            fy = use ? vy : ny;
            fz = use ? vz : nz;
        }
        nfx[x] = fx;
        nfy[x] = fy;
        nfz[x] = fz;
        if constexpr (Store) {
            out[3 * x] = fx;
            out[3 * x + 1] = fy;
            out[3 * x + 2] = fz;
        }
    }
}

/// The rows the stored-buffer kernel reads for one output row (indexed by global x).
struct StoredRows {
    const float *s0, *su, *sd;       ///< s of the row, the row above and below
    const float *z0, *zu, *zd;       ///< their depth (1 / s in perspective, else s)
    const float *r, *d0, *du;        ///< pair discontinuities: +x, +y, and +y of the row above
    const float *n0x, *n0y, *n0z;    ///< final normals of the row
    const float *nux, *nuy, *nuz;    ///< of the row above
    const float *ndnx, *ndny, *ndnz; ///< of the row below
    const float *ndx, *ndy, *ndz;    ///< the depth's normals of the row (when imported)
    const float* rxt;                ///< camera ray x per column
    float ry0, ryu, ryd;             ///< camera ray y of the row, above and below
};

/// Curvature, silhouette and crease strengths (as floats) of pixels [x0, x1) of one row. The
/// outputs are restrict parameters (kept by not inlining), so GCC vectorises without run-time
/// alias checks.
template <bool Persp>
CAPRICCIO_SIMD_CLONES_NOINLINE void stored_span(int x0, int x1, const StoredRows in, const Frame f,
                                                float* __restrict curv, float* __restrict silf,
                                                float* __restrict crf) noexcept {
    constexpr bool persp = Persp;
    const float *s0 = in.s0, *r = in.r, *d0 = in.d0, *du = in.du;
    const float *n0x = in.n0x, *n0y = in.n0y, *n0z = in.n0z;
    const float *nux = in.nux, *nuy = in.nuy, *nuz = in.nuz;
    const float *ndnx = in.ndnx, *ndny = in.ndny, *ndnz = in.ndnz;
    const float *z0 = in.z0, *zu = in.zu, *zd = in.zd;
    const float* rxt = in.rxt;
    const float ry0 = in.ry0, ryu = in.ryu, ryd = in.ryd;
    for (int x = x0; x < x1; ++x) {
        const float sp = s0[x];
        const bool valid = sp == sp;
        const float nx = n0x[x], ny = n0y[x], nz = n0z[x];
        const float zp = z0[x];
        const Centre p{sp, zp, persp ? rxt[x] * zp : rxt[x], persp ? ry0 * zp : ry0, nx, ny, nz};
        float sil = 0.0f, crease = 0.0f;
        const Neighbour e0 = neighbour<Persp>(f, p, r[x], z0[x + 1], n0x[x + 1], n0y[x + 1],
                                              n0z[x + 1], rxt[x + 1], ry0, sil, crease);
        const Neighbour e1 = neighbour<Persp>(f, p, r[x - 1], z0[x - 1], n0x[x - 1], n0y[x - 1],
                                              n0z[x - 1], rxt[x - 1], ry0, sil, crease);
        const Neighbour e2 = neighbour<Persp>(f, p, d0[x], zd[x], ndnx[x], ndny[x], ndnz[x], rxt[x],
                                              ryd, sil, crease);
        const Neighbour e3 =
            neighbour<Persp>(f, p, du[x], zu[x], nux[x], nuy[x], nuz[x], rxt[x], ryu, sil, crease);
        const float kappa0 = axis_curvature(f, p, e0, e1), kappa1 = axis_curvature(f, p, e2, e3);
        // Counted in floats (exact for 0, 1, 2): bool-to-int counts stop the vectoriser. The
        // mean over the axes as a product by 1 or 1/2: the same value as the division.
        const float axes = ((e0.ok | e1.ok) ? 1.0f : 0.0f) + ((e2.ok | e3.ok) ? 1.0f : 0.0f);
        const float half = axes > 1.0f ? 0.5f : 1.0f;
        const float mean_kappa = (kappa0 + kappa1) * half;
        const float k1 = axes > 0.0f ? mean_kappa : 0.0f;
        curv[x] = valid ? k1 : 0.0f;
        silf[x] = valid ? sil : 0.0f; // to_byte(0) is 0
        const float cr = std::sqrt(std::max(crease, 0.0f));
        crf[x] = valid ? cr : 0.0f;
    }
}

/// A row buffer indexed by global x over [x0, x1), filled with `fill` once.
template <class T>
class Row {
public:
    Row(int x0, int x1, T fill) : m_x0(x0), m_data(std::size_t(std::max(0, x1 - x0)), fill) {}
    T* at() noexcept { return m_data.data() - m_x0; }

private:
    int m_x0;
    std::vector<T> m_data;
};

/// `count` rows over [x0, x1) (global x) for a sliding window of image rows: row t lives in slot
/// t mod count. Padding outside what a stage writes keeps the fill given here.
template <class T>
class RowRing {
public:
    RowRing(int count, int x0, int x1, T fill)
        : m_count(count), m_x0(x0), m_stride(std::size_t(std::max(0, x1 - x0))),
          m_data(std::size_t(count) * m_stride, fill) {}
    T* row(int t) noexcept {
        int slot = t % m_count;
        slot += slot < 0 ? m_count : 0;
        return m_data.data() + std::size_t(slot) * m_stride - m_x0;
    }

private:
    int m_count;
    int m_x0;
    std::size_t m_stride;
    std::vector<T> m_data;
};

/// Normals as three planes of floats (structure of arrays) for one ring.
struct NormalRing {
    RowRing<float> x, y, z;
    NormalRing(int count, int x0, int x1)
        : x(count, x0, x1, 0.0f), y(count, x0, x1, 0.0f), z(count, x0, x1, 0.0f) {}
};

/// The rectangles of the stages for an output rectangle (all clipped to the image): s is
/// computed on `s`, discontinuities on `a`, normals on `n`; the per-pixel kernels read no
/// further than kHalo beyond `out`.
struct Stages {
    Rect image, out, s, a, n, h;
};

/// One band of output rows [b0, b1): the pipeline of stages over its rows.
class BandPipeline {
public:
    BandPipeline(Geometry& g, const EPix& e, const Setup& st, const Stages& r)
        : m_g(g), m_e(e), m_st(st), m_r(r), m_persp(st.perspective),
          m_imported(g.options.normal_source == NormalSource::Auto && e.normal.has_value()),
          m_hs(2 * st.radius + 2, r.s.x0 - 2, r.s.x1 + 2, kNaN),
          m_s(8, r.s.x0 - 2, r.s.x1 + 2, kNaN), m_nan(r.s.x0 - 2, r.s.x1 + 2, kNaN),
          m_jr(8, r.a.x0 - 3, r.a.x1 + 3, kNoPair), m_jd(8, r.a.x0 - 3, r.a.x1 + 3, kNoPair),
          m_nopair(r.a.x0 - 3, r.a.x1 + 3, kNoPair), m_nd(4, r.n.x0 - 1, r.n.x1 + 1),
          m_nf(4, r.n.x0 - 1, r.n.x1 + 1), m_zero(r.n.x0 - 1, r.n.x1 + 1, 0.0f),
          m_line(r.h.x0 - st.radius, r.h.x1 + st.radius, kNaN), m_sum(r.s.x0, r.s.x1, 0.0f),
          m_count(r.s.x0, r.s.x1, 0.0f), m_tol(r.s.x0, r.s.x1, 0.0f), m_slope(r.s.x0, r.s.x1, 0.0f),
          m_rx(r.out.x0 - 1, r.out.x1 + 1, 0.0f), m_z(8, r.s.x0 - 2, r.s.x1 + 2, kNaN),
          m_silf(r.out.x0, r.out.x1, 0.0f), m_crf(r.out.x0, r.out.x1, 0.0f) {
        float* rx = m_rx.at();
        for (int x = r.out.x0 - 1; x <= r.out.x1; ++x)
            rx[x] = (float(x) + 0.5f - st.cx) / st.fx; // as camera_point computes it
    }

    // The row stages are inlined into each copy; the span kernels dispatch on their own.
    CAPRICCIO_SIMD_CLONES void run(int b0, int b1) {
        m_band0 = b0;
        m_band1 = b1;
        m_next_h = std::max(m_r.h.y0, b0 - 4 - m_st.radius);
        m_next_s = std::max(m_r.s.y0, b0 - 4);
        m_next_j = std::max(m_r.a.y0, b0 - 3);
        m_next_n = std::max(m_r.n.y0, b0 - 1);
        for (int y = b0; y < b1; ++y) {
            need_normals(std::min(y + 2, m_r.n.y1));
            if (m_imported)
                m_persp ? stored_row<true, true>(y) : stored_row<true, false>(y);
            else
                m_persp ? stored_row<false, true>(y) : stored_row<false, false>(y);
        }
    }

private:
    float* s_row(int t) noexcept { return t >= m_r.s.y0 && t < m_r.s.y1 ? m_s.row(t) : m_nan.at(); }
    float* z_row(int t) noexcept { return t >= m_r.s.y0 && t < m_r.s.y1 ? m_z.row(t) : m_nan.at(); }
    float* jr_row(int t) noexcept {
        return t >= m_r.a.y0 && t < m_r.a.y1 ? m_jr.row(t) : m_nopair.at();
    }
    float* jd_row(int t) noexcept {
        return t >= m_r.a.y0 && t < m_r.a.y1 ? m_jd.row(t) : m_nopair.at();
    }
    bool has_normals(int t) const noexcept { return t >= m_r.n.y0 && t < m_r.n.y1; }

    void need_h(int upto) {
        for (; m_next_h < upto; ++m_next_h)
            h_row(m_next_h);
    }
    void need_s(int upto) {
        for (; m_next_s < upto; ++m_next_s) {
            if (m_st.radius > 0)
                need_h(std::min(m_next_s + m_st.radius + 1, m_r.h.y1));
            s_of_row(m_next_s);
        }
    }
    void need_pairs(int upto) {
        for (; m_next_j < upto; ++m_next_j) {
            need_s(std::min(m_next_j + 3, m_r.s.y1));
            pairs_row(m_next_j);
        }
    }
    void need_normals(int upto) {
        for (; m_next_n < upto; ++m_next_n) {
            need_pairs(std::min(m_next_n + 2, m_r.a.y1));
            const int t = m_next_n;
            if (m_imported)
                m_persp ? normals_row<true, true>(t) : normals_row<true, false>(t);
            else
                m_persp ? normals_row<false, true>(t) : normals_row<false, false>(t);
        }
    }

    /// The smoothing takes a neighbour k pixels away whose s is within noise(c) + |k|·slope(c)
    /// of the centre's c: three quanta of noise (q·s² in s), and the change of s per pixel of
    /// a surface inclined up to 70° from the view (tan 70° ≈ 2.75 footprints of depth).
    static float noise_tolerance(float c, float q, bool persp) noexcept {
        return persp ? 3.0f * q * c * c : 3.0f * q;
    }
    static float slope_tolerance(float c, float f, bool persp) noexcept {
        return persp ? 2.75f * c / f : 2.75f / f;
    }

    /// Horizontal pass of the edge-aware smoothing: neighbours within the tolerance of the
    /// centre (in s) are averaged, in ascending x (NaN padding beyond the image adds nothing).
    void h_row(int t) {
        const int r = m_st.radius;
        const float* d = m_e.depth.row(t).data();
        float* l = m_line.at();
        const int hx0 = m_r.h.x0, hx1 = m_r.h.x1;
        for (int x = hx0; x < hx1; ++x)
            l[x] = to_s(d[x], m_persp);
        const int x0 = m_r.s.x0, x1 = m_r.s.x1;
        const float q = m_st.quantum;
        const bool persp = m_persp;
        float* sm = m_sum.at();
        float* cn = m_count.at();
        float* tl = m_tol.at();
        float* sl = m_slope.at();
        const float f = m_st.fx;
        for (int x = x0; x < x1; ++x) {
            tl[x] = noise_tolerance(l[x], q, persp);
            sl[x] = slope_tolerance(l[x], f, persp);
            sm[x] = 0.0f;
            cn[x] = 0.0f;
        }
        for (int k = -r; k <= r; ++k)
            for (int x = x0; x < x1; ++x) {
                const float v = l[x + k];
                const float tk = tl[x] + float(std::abs(k)) * sl[x];
                const bool in = std::abs(v - l[x]) <= tk; // false for NaN
                sm[x] += in ? v : 0.0f;
                cn[x] += in ? 1.0f : 0.0f;
            }
        float* o = m_hs.row(t);
        for (int x = x0; x < x1; ++x) {
            const float mean = sm[x] / cn[x];
            o[x] = l[x] == l[x] ? mean : kNaN;
        }
    }

    /// s of row t: the depth's s, or its vertical smoothing pass over the horizontal one.
    void s_of_row(int t) {
        smoothed_s(t);
        if (!m_persp)
            return;
        // The depth the curvature reads at every pixel and its four neighbours, found once: the
        // depth itself where it is not smoothed (NaN where s is), else 1 / s.
        const float* s = m_s.row(t);
        float* z = m_z.row(t);
        if (m_st.radius == 0) {
            const float* d = m_e.depth.row(t).data();
            for (int x = m_r.s.x0; x < m_r.s.x1; ++x)
                z[x] = s[x] == s[x] ? d[x] : kNaN;
        } else {
            for (int x = m_r.s.x0; x < m_r.s.x1; ++x)
                z[x] = 1.0f / s[x];
        }
    }
    void smoothed_s(int t) {
        const int x0 = m_r.s.x0, x1 = m_r.s.x1;
        float* o = m_s.row(t);
        if (m_st.radius == 0) {
            const float* d = m_e.depth.row(t).data();
            for (int x = x0; x < x1; ++x)
                o[x] = to_s(d[x], m_persp);
            return;
        }
        const int r = m_st.radius;
        const float q = m_st.quantum;
        const bool persp = m_persp;
        const float* c = m_hs.row(t);
        float* sm = m_sum.at();
        float* cn = m_count.at();
        float* tl = m_tol.at();
        float* sl = m_slope.at();
        const float f = m_st.fy;
        for (int x = x0; x < x1; ++x) {
            tl[x] = noise_tolerance(c[x], q, persp);
            sl[x] = slope_tolerance(c[x], f, persp);
            sm[x] = 0.0f;
            cn[x] = 0.0f;
        }
        const int a = std::max(m_r.h.y0, t - r), b = std::min(m_r.h.y1 - 1, t + r);
        for (int k = a; k <= b; ++k) {
            const float* v = m_hs.row(k);
            const float offset = float(std::abs(k - t));
            for (int x = x0; x < x1; ++x) {
                const bool in = std::abs(v[x] - c[x]) <= tl[x] + offset * sl[x];
                sm[x] += in ? v[x] : 0.0f;
                cn[x] += in ? 1.0f : 0.0f;
            }
        }
        for (int x = x0; x < x1; ++x) {
            const float mean = sm[x] / cn[x];
            o[x] = c[x] == c[x] ? mean : kNaN;
        }
    }

    /// Discontinuity strength of the pairs (p, p + x) and (p, p + y) on row t.
    void pairs_row(int t) { m_persp ? pairs_row<true>(t) : pairs_row<false>(t); }
    template <bool Persp>
    void pairs_row(int t) {
        const float* sm = s_row(t - 1);
        const float* sp = s_row(t);
        const float* s1 = s_row(t + 1);
        const float* s2 = s_row(t + 2);
        float* r = m_jr.row(t);
        float* d = m_jd.row(t);
        const int x0 = m_r.a.x0, x1 = m_r.a.x1;
        const int xr = std::min(x1, m_r.image.x1 - 1);
        // Copies: stores through r and d cannot change them.
        const float fx = m_st.fx, fy = m_st.fy, q = m_st.quantum;
        for (int x = x0; x < xr; ++x)
            r[x] = pair_strength<Persp>(sp[x - 1], sp[x], sp[x + 1], sp[x + 2], fx, q);
        for (int x = std::max(xr, x0); x < x1; ++x)
            r[x] = kNoPair;
        if (t + 1 < m_r.image.y1) {
            for (int x = x0; x < x1; ++x)
                d[x] = pair_strength<Persp>(sm[x], sp[x], s1[x], s2[x], fy, q);
        } else {
            for (int x = x0; x < x1; ++x)
                d[x] = kNoPair;
        }
    }

    /// Normals from the depth (nd, kept only when imported normals are checked against them) and
    /// the final normals (nf: imported where asked and present).
    // A run-time bool selecting between floats keeps GCC 12 from vectorising the loop ("no
    // vectype"), so the projection kind is a template parameter of the two big kernels.
    template <bool Imported, bool Persp>
    void normals_row(int t) {
        const Setup st = m_st; // a copy: stores through the rows cannot change it
        const float* sv0 = s_row(t - 2);
        const float* sv1 = s_row(t - 1);
        const float* s0 = s_row(t);
        const float* sv3 = s_row(t + 1);
        const float* sv4 = s_row(t + 2);
        const float* r = jr_row(t);
        const float* dv0 = jd_row(t - 2);
        const float* dv1 = jd_row(t - 1);
        const float* dv2 = jd_row(t);
        const float* dv3 = jd_row(t + 1);
        float* ndx = m_nd.x.row(t);
        float* ndy = m_nd.y.row(t);
        float* ndz = m_nd.z.row(t);
        float* nfx = m_nf.x.row(t);
        float* nfy = m_nf.y.row(t);
        float* nfz = m_nf.z.row(t);
        const glm::vec3* imp = Imported ? m_e.normal->row(t).data() : nullptr;
        const float tol_fp = 0.005f + st.quantum * 0.5f * (st.fx + st.fy);
        const float vterm = (float(t) + 0.5f) - st.cy;
        auto span = [&]<bool Store>(int x0, int x1, float* out) {
            normals_span<Imported, Persp, Store>(x0, x1, st, tol_fp, vterm, sv0, sv1, s0, sv3, sv4,
                                                 r, dv0, dv1, dv2, dv3, imp, ndx, ndy, ndz, nfx,
                                                 nfy, nfz, out);
        };
        const int x0 = m_r.n.x0, x1 = m_r.n.x1;
        if (t < m_band0 || t >= m_band1) { // another band's row, or beside the output
            span.template operator()<false>(x0, x1, nullptr);
            return;
        }
        // The geometry's normals of the output's columns (the ring has one more either side).
        static_assert(sizeof(glm::vec3) == 3 * sizeof(float));
        float* out = reinterpret_cast<float*>(m_g.normal.row(t).data());
        const int o0 = m_r.out.x0, o1 = m_r.out.x1;
        if (x0 < o0)
            span.template operator()<false>(x0, o0, nullptr);
        span.template operator()<true>(o0, o1, out);
        if (o1 < x1)
            span.template operator()<false>(o1, x1, nullptr);
    }

    /// The stored buffers of row y but its normals (normals_row stores them): curvature,
    /// silhouette, crease, material edge and the disagreement of the imported normals.
    template <bool Imported, bool Persp>
    void stored_row(int y) {
        const Setup st = m_st; // a copy: stores through the rows cannot change it
        const float cos_curv = 1.0f - std::cos(float(20.0 * M_PI / 180.0));
        const float cos_disagree = float(std::cos(kNormalDisagreementDeg * M_PI / 180.0));
        const float* rxt = m_rx.at();
        const glm::mat3 c2w = st.camera_to_world;
        const int iw = m_r.image.x1, ih = m_r.image.y1;
        const float* s0 = s_row(y);
        const float* su = s_row(y - 1);
        const float* sd = s_row(y + 1);
        const float* r = jr_row(y);
        const float* d0 = jd_row(y);
        const float* du = jd_row(y - 1);
        float* zero = m_zero.at();
        const float* n0x = m_nf.x.row(y);
        const float* n0y = m_nf.y.row(y);
        const float* n0z = m_nf.z.row(y);
        const bool up = has_normals(y - 1), down = has_normals(y + 1);
        const float* nux = up ? m_nf.x.row(y - 1) : zero;
        const float* nuy = up ? m_nf.y.row(y - 1) : zero;
        const float* nuz = up ? m_nf.z.row(y - 1) : zero;
        const float* ndnx = down ? m_nf.x.row(y + 1) : zero;
        const float* ndny = down ? m_nf.y.row(y + 1) : zero;
        const float* ndnz = down ? m_nf.z.row(y + 1) : zero;
        const float* ndx = m_nd.x.row(y);
        const float* ndy = m_nd.y.row(y);
        const float* ndz = m_nd.z.row(y);
        const float ry0 = -((float(y) + 0.5f) - st.cy) / st.fy;
        const float ryu = -((float(y - 1) + 0.5f) - st.cy) / st.fy;
        const float ryd = -((float(y + 1) + 0.5f) - st.cy) / st.fy;
        const std::uint32_t* mat = m_e.material.row(y).data();
        const std::uint32_t* matu = y > 0 ? m_e.material.row(y - 1).data() : mat;
        const std::uint32_t* matd = y + 1 < ih ? m_e.material.row(y + 1).data() : mat;
        Geometry& g = m_g;
        float* curv = g.curvature.row(y).data();
        std::uint8_t* silo = g.silhouette.row(y).data();
        std::uint8_t* cro = g.crease.row(y).data();
        std::uint8_t* mato = g.material_edge.row(y).data();
        std::uint8_t* dis = Imported ? g.normal_disagrees.row(y).data() : nullptr;
        const int x0 = m_r.out.x0, x1 = m_r.out.x1;
        // Material edges: the inner pixels read both horizontal neighbours unconditionally.
        auto mat_edge = [&](int x) {
            const std::uint32_t mc = mat[x];
            const bool edge = (x + 1 < iw && mat[x + 1] != mc) || (x > 0 && mat[x - 1] != mc) ||
                              matd[x] != mc || matu[x] != mc;
            mato[x] = edge ? 255 : 0;
        };
        const int i0 = std::max(x0, 1), i1 = std::max(i0, std::min(x1, iw - 1));
        for (int x = x0; x < std::min(i0, x1); ++x)
            mat_edge(x);
        for (int x = i0; x < i1; ++x) {
            const std::uint32_t mc = mat[x];
            const bool edge =
                (mat[x + 1] != mc) | (mat[x - 1] != mc) | (matd[x] != mc) | (matu[x] != mc);
            mato[x] = edge ? 255 : 0;
        }
        for (int x = std::max(i1, x0); x < x1; ++x)
            mat_edge(x);
        const float* z0 = Persp ? z_row(y) : s0;
        const float* zu = Persp ? z_row(y - 1) : su;
        const float* zd = Persp ? z_row(y + 1) : sd;
        const StoredRows in{s0,  su,  sd,   z0,   zu,   zd,  r,   d0,  du,  n0x, n0y, n0z, nux,
                            nuy, nuz, ndnx, ndny, ndnz, ndx, ndy, ndz, rxt, ry0, ryu, ryd};
        float* silf = m_silf.at();
        float* crf = m_crf.at();
        stored_span<Persp>(x0, x1, in, Frame{cos_curv, c2w}, curv, silf, crf);
        // Loops of their own: one that mixes the byte conversions with the float stores does
        // not vectorise. (The normals are stored as normals_span finds them.)
        for (int x = x0; x < x1; ++x)
            silo[x] = to_byte(silf[x]);
        for (int x = x0; x < x1; ++x)
            cro[x] = to_byte(crf[x]);
        if constexpr (Imported)
            for (int x = x0; x < x1; ++x) {
                const bool valid = s0[x] == s0[x];
                const float dot = n0x[x] * ndx[x] + n0y[x] * ndy[x] + n0z[x] * ndz[x];
                dis[x] = valid && silf[x] < 0.5f && cro[x] < 77 && dot < cos_disagree;
            }
    }

    Geometry& m_g;
    const EPix& m_e;
    const Setup& m_st;
    const Stages& m_r;
    bool m_persp;
    bool m_imported;
    RowRing<float> m_hs, m_s;
    Row<float> m_nan;
    RowRing<float> m_jr, m_jd;
    Row<float> m_nopair;
    NormalRing m_nd, m_nf;
    Row<float> m_zero;
    Row<float> m_line, m_sum, m_count, m_tol, m_slope, m_rx;
    RowRing<float> m_z;       // the depth of each s row, in perspective (1 / s)
    Row<float> m_silf, m_crf; // per output row: edge strengths
    int m_next_h = 0, m_next_s = 0, m_next_j = 0, m_next_n = 0;
    int m_band0 = 0, m_band1 = 0; ///< the output rows of this band
};

} // namespace

void derive_pixels(Geometry& g, const EPix& e, const Setup& st, Rect out) {
    Stages r;
    r.image = Rect::of_size(e.width(), e.height());
    r.out = out.intersected(r.image);
    if (r.out.empty())
        return;
    r.s = r.out.dilated(kHalo).intersected(r.image);
    r.a = r.out.dilated(3).intersected(r.image);
    r.n = r.out.dilated(1).intersected(r.image);
    r.h = r.s.dilated(st.radius).intersected(r.image);
    parallel_for(
        r.out.y0, r.out.y1,
        [&](int b0, int b1) {
            BandPipeline band(g, e, st, r);
            band.run(b0, b1);
        },
        g.options.threads, 32);
}

} // namespace capriccio::geometry_detail
