#pragma once
// World positions, eye distances and heights of the pixels of a row, for the effects that read
// the scene through the depth (solid textures, fog, mist, halo, height grading). Internal to
// src/effects.
//
// The camera is reduced once to a few vectors per row and one number per column, so that a row
// kernel gets each pixel's world point as origin + rx·origin_dx + z·(dir + rx·dir_dx) and its
// distance from the eye as z·sqrt(l0 + rx·(l1 + rx·l2)): plain float loops that vectorise.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "capriccio/core/camera.h"
#include "capriccio/core/epix.h"

namespace capriccio::effects {

/// Pixels a row kernel handles at once, in buffers on its stack (no allocation per row).
inline constexpr int k_row_chunk = 256;

/// The world's up direction of a scene ('Z' or 'Y', see SceneUnits::up_axis).
inline glm::vec3 scene_up(const EPix& epix) noexcept {
    return epix.units.up_axis == 'Y' ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
}

/// The bits of a float, for comparisons that vectorise: without -fno-trapping-math GCC will not
/// turn a select on a float comparison into vector code, but it will on an integer one.
inline std::int32_t float_bits(float v) noexcept {
    std::int32_t bits;
    std::memcpy(&bits, &v, sizeof(bits));
    return bits;
}

/// True for a depth that hit a surface (the background's depth is +inf; depths are positive,
/// and positive floats order as their bits).
inline bool hit(float depth) noexcept {
    return float_bits(depth) < 0x7f800000;
}

/// All ones where the depth hit a surface, else 0, from integer arithmetic alone: GCC (without
/// -fno-trapping-math) will not vectorise a select on a float comparison, nor one on a bool.
inline std::int32_t hit_mask(float depth) noexcept {
    const std::uint32_t bits = std::uint32_t(float_bits(depth));
    return std::int32_t(bits - 0x7f800000u) >> 31; // below +inf's bits: the top bit wraps on
}

/// `value` where the depth hit a surface, else `otherwise`, as a vectorisable bit select.
inline float where_hit(float depth, float value, float otherwise) noexcept {
    const std::int32_t mask = hit_mask(depth);
    const std::int32_t bits = (float_bits(value) & mask) | (float_bits(otherwise) & ~mask);
    float out;
    std::memcpy(&out, &bits, sizeof(out));
    return out;
}

/// v clamped to [0, 1] by integer operations on its bits (NaN gives 1), which GCC vectorises in
/// any loop: std::clamp, std::min and std::max of floats stay branches in most (they differ
/// from a comparison on NaN, and GCC will not if-convert a float comparison that may trap).
inline float clamp01(float v) noexcept {
    std::int32_t bits = float_bits(v);
    bits &= ~(bits >> 31);                                     // negative: +0
    const std::int32_t over = (float_bits(1.0f) - bits) >> 31; // above 1
    bits = (bits & ~over) | (float_bits(1.0f) & over);
    float out;
    std::memcpy(&out, &bits, sizeof(out));
    return out;
}

/// The viewing rays of a camera, precomputed for row kernels. Immutable; thread-safe.
class CameraRays {
public:
    /// The rays of row y: world point = origin + rx·origin_dx + z·(dir + rx·dir_dx); squared
    /// length of the ray per unit of planar depth = l0 + rx·(l1 + rx·l2).
    struct Row {
        glm::vec3 origin, origin_dx, dir, dir_dx;
        float l0, l1, l2;
    };

    explicit CameraRays(const Camera& camera)
        : m_perspective(camera.kind() == ProjectionKind::Perspective) {
        const auto& k = camera.intrinsics();
        const auto& m = camera.camera_to_world();
        m_right = glm::dvec3(m[0]);
        m_up = glm::dvec3(m[1]);
        m_forward = glm::dvec3(m[2]);
        m_eye = glm::dvec3(m[3]);
        m_cy = k.cy;
        m_fy = k.fy;
        m_inv_fx = float(1.0 / k.fx);
        m_rx.resize(std::size_t(std::max(camera.width(), 0)));
        for (std::size_t x = 0; x < m_rx.size(); ++x)
            m_rx[x] = float((double(x) + 0.5 - k.cx) / k.fx);
    }

    bool perspective() const noexcept { return m_perspective; }
    glm::vec3 eye() const noexcept { return glm::vec3(m_eye); }

    Row row(int y) const noexcept {
        const double ry = -(y + 0.5 - m_cy) / m_fy;
        Row r;
        if (m_perspective) {
            const glm::dvec3 d = m_forward + ry * m_up;
            r.origin = glm::vec3(m_eye);
            r.origin_dx = glm::vec3(0);
            r.dir = glm::vec3(d);
            r.dir_dx = glm::vec3(m_right);
            r.l0 = float(glm::dot(d, d));
            r.l1 = float(2 * glm::dot(d, m_right));
            r.l2 = float(glm::dot(m_right, m_right));
        } else {
            r.origin = glm::vec3(m_eye + ry * m_up);
            r.origin_dx = glm::vec3(m_right);
            r.dir = glm::vec3(m_forward);
            r.dir_dx = glm::vec3(0);
            r.l0 = float(glm::dot(m_forward, m_forward));
            r.l1 = r.l2 = 0;
        }
        return r;
    }
    /// The width in scene units that a pixel covers across the view at planar depth `depth`
    /// (ignoring the slant of the surface): for fading patterns finer than a pixel.
    float pixel_footprint(float depth) const noexcept {
        return m_perspective ? depth * m_inv_fx : m_inv_fx;
    }
    /// rx of every column, width() entries.
    const float* columns() const noexcept { return m_rx.data(); }

private:
    bool m_perspective;
    glm::dvec3 m_right{}, m_up{}, m_forward{}, m_eye{};
    double m_cy = 0, m_fy = 1;
    float m_inv_fx = 1;
    std::vector<float> m_rx;
};

/// World points of pixels [x0, x0 + n) of row y at planar depths `depth`, as three arrays.
/// Depths of +inf give non-finite points.
inline void world_points(const CameraRays& rays, int y, int x0, int n, const float* depth,
                         float* px, float* py, float* pz) noexcept {
    const CameraRays::Row r = rays.row(y);
    const float* rx = rays.columns() + x0;
    for (int i = 0; i < n; ++i) {
        const float z = depth[i], u = rx[i];
        px[i] = r.origin.x + u * r.origin_dx.x + z * (r.dir.x + u * r.dir_dx.x);
        py[i] = r.origin.y + u * r.origin_dx.y + z * (r.dir.y + u * r.dir_dx.y);
        pz[i] = r.origin.z + u * r.origin_dx.z + z * (r.dir.z + u * r.dir_dx.z);
    }
}

/// Heights along `up` (a unit vector) of pixels [x0, x0 + n) of row y.
inline void world_heights(const CameraRays& rays, glm::vec3 up, int y, int x0, int n,
                          const float* depth, float* out) noexcept {
    const CameraRays::Row r = rays.row(y);
    const float o = glm::dot(r.origin, up), odx = glm::dot(r.origin_dx, up);
    const float d = glm::dot(r.dir, up), ddx = glm::dot(r.dir_dx, up);
    const float* rx = rays.columns() + x0;
    for (int i = 0; i < n; ++i)
        out[i] = o + rx[i] * odx + depth[i] * (d + rx[i] * ddx);
}

/// Distances of pixels [x0, x0 + n) of row y from the eye in scene units (the planar depth for
/// an orthographic camera, which has no eye); +inf for the background.
inline void eye_distances(const CameraRays& rays, int y, int x0, int n, const float* depth,
                          float* out) noexcept {
    const CameraRays::Row r = rays.row(y);
    const float* rx = rays.columns() + x0;
    for (int i = 0; i < n; ++i)
        out[i] = depth[i] * std::sqrt(r.l0 + rx[i] * (r.l1 + rx[i] * r.l2));
}

/// floor(v) for |v| < 2^31 by conversion, which vectorises on the x86-64 baseline (std::floor
/// needs SSE4.1 to stay in the loop).
inline float floor_fast(float v) noexcept {
    const int i = int(v); // towards zero
    // One less where the truncation went up (negative non-integers): float(i) − v > 0.
    return float(i - int(float_bits(float(i) - v) > 0));
}

/// exp(x) for x ≤ 0 (larger x are taken as 0) within 2e-7 absolute (4e-6 relative down to
/// −87), as plain arithmetic so that row loops vectorise (glibc offers its vector expf only with
/// -ffast-math). Below about −87 it gives 2^−126 rather than 0.
inline float exp_negative(float x) noexcept {
    // t = x·log2(e) clamped to [-126, 0] by bit operations: GCC vectorises no float min or max
    // (they differ from a comparison on NaN) in a loop this long.
    std::int32_t tb = float_bits(x * 1.44269504f);
    tb &= tb >> 31;                                                          // positive: 0
    const std::int32_t big = (float_bits(126.0f) - (tb & 0x7fffffff)) >> 31; // |t| > 126
    tb = (tb & ~big) | (float_bits(-126.0f) & big);
    float t;
    std::memcpy(&t, &tb, sizeof(t));
    // Adding 1.5·2^23 rounds t to the nearest integer n in the low mantissa bits: no float to
    // int conversion, which after a clamp keeps GCC from vectorising.
    const float shifted = t + 12582912.0f;
    const float f = t - (shifted - 12582912.0f); // [-0.5, 0.5]
    const std::int32_t n = float_bits(shifted) - 0x4b400000;
    // 2^f = e^(f·ln 2): Taylor series to degree 6, error below 1.2e-7 on [-0.5, 0.5].
    float p = 1.5403530e-4f;
    p = p * f + 1.3333558e-3f;
    p = p * f + 9.6181291e-3f;
    p = p * f + 5.5504109e-2f;
    p = p * f + 2.4022651e-1f;
    p = p * f + 6.9314718e-1f;
    p = p * f + 1.0f;
    const std::int32_t bits = (n + 127) << 23; // 2^n
    float scale;
    std::memcpy(&scale, &bits, sizeof(scale));
    return p * scale;
}

} // namespace capriccio::effects
