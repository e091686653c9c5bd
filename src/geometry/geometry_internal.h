#pragma once
// Internals shared by the geometry kernels: the tolerances that follow from the camera and the
// depth's quantisation.
#include <cstdint>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include <glm/mat3x3.hpp>

#include "capriccio/core/rect.h"
#include "capriccio/geometry/geometry.h"

namespace capriccio::geometry_detail {

/// What the derivation needs to know about the camera and the depth, resolved once per image.
struct Setup {
    bool perspective = true;
    float fx = 1, fy = 1, cx = 0, cy = 0;
    glm::mat3 camera_to_world{1.0f}; ///< rotation part, for vectors
    glm::mat3 normal_to_world{1.0f}; ///< inverse transpose of the rotation part
    float quantum = 0;               ///< depth quantisation step, scene units
    int radius = 0;                  ///< smoothing radius
    float noise_deg = 0;             ///< expected normal noise from quantisation, degrees
    /// The quantum is a sizable part of a pixel's footprint (0.02 or more at the near surfaces):
    /// the depth is quantised, not a renderer's float.
    bool quantised = false;
};

/// Pixel indices, 4-neighbours and camera rays of an image: what the passes over lists of
/// pixels (the plane fit, the cylinders) share.
class PixelGrid {
public:
    PixelGrid(const Camera& camera, bool perspective)
        : m_w(camera.width()), m_h(camera.height()), m_grid_persp(perspective) {
        const Intrinsics k = camera.intrinsics();
        // The camera ray of each column and row, as camera_point computes them.
        for (int x = 0; x < m_w; ++x)
            m_rx.push_back((x + 0.5 - k.cx) / k.fx);
        for (int y = 0; y < m_h; ++y)
            m_ry.push_back(-(y + 0.5 - k.cy) / k.fy);
    }

    std::uint32_t index(int x, int y) const noexcept {
        return std::uint32_t(y) * std::uint32_t(m_w) + std::uint32_t(x);
    }
    std::pair<int, int> position(std::uint32_t p) const noexcept {
        return {int(p % std::uint32_t(m_w)), int(p / std::uint32_t(m_w))};
    }
    /// Calls f(qx, qy) for the 4-neighbours of (x, y) inside the image.
    template <class F>
    void for_neighbours(int x, int y, F f) const {
        if (x + 1 < m_w)
            f(x + 1, y);
        if (x > 0)
            f(x - 1, y);
        if (y + 1 < m_h)
            f(x, y + 1);
        if (y > 0)
            f(x, y - 1);
    }
    double rx_of(int x) const noexcept { return m_rx[std::size_t(x)]; }
    double ry_of(int y) const noexcept { return m_ry[std::size_t(y)]; }
    /// Pixel p's ray in camera space: origin and direction, its point at depth z o + z·d.
    std::pair<glm::dvec3, glm::dvec3> ray(std::uint32_t p) const noexcept {
        const auto [x, y] = position(p);
        return m_grid_persp
                   ? std::pair{glm::dvec3(0.0), glm::dvec3(rx_of(x), ry_of(y), 1.0)}
                   : std::pair{glm::dvec3(rx_of(x), ry_of(y), 0.0), glm::dvec3(0.0, 0.0, 1.0)};
    }
    glm::dvec3 camera_point(std::uint32_t p, double z) const noexcept {
        const auto [o, d] = ray(p);
        return o + z * d;
    }

protected:
    int m_w, m_h;

private:
    bool m_grid_persp;
    std::vector<double> m_rx, m_ry;
};

/// Pairs deviating from the extrapolated depth by this many footprints (at least) are a
/// silhouette.
inline constexpr float kJumpFootprints = 12.0f;
/// Pixels read beyond the output rectangle by the per-pixel kernels (before smoothing).
inline constexpr int kHalo = 6;

/// The setup for resolved options (no field left to estimate).
Setup make_setup(const EPix& epix, const GeometryOptions& options);

/// Recomputes normals, curvature and edges of `g` inside `out` (clipped to the image).
void derive_pixels(Geometry& g, const EPix& epix, const Setup& setup, Rect out);

/// Replaces g's plane and orientation tables with `planes` numbered by decreasing pixel count,
/// each in the orientation of the first larger plane facing its way (or a new one); returns
/// the new id of each entry of `planes`. Per-pixel ids are the caller's.
std::vector<std::uint32_t> number_planes(Geometry& g, std::vector<GeometryPlane> planes);

/// The bytes of the runs a segmentation keeps (0 when none).
std::size_t kept_bytes(const SegmentationMemo& memo) noexcept;

/// Redoes the plane and orientation segmentation of the whole image from g's per-pixel buffers;
/// with `keep`, keeps its runs in `g.segmentation` for updates (when they are not too many).
void segment_planes(Geometry& g, const EPix& epix, const Setup& setup, bool keep = true);

/// Redoes the segmentation after g's per-pixel buffers (and the depth) changed inside `changed`
/// only: the kept runs are scanned again there, joined over the whole image, and the ids that
/// change are written. Equals `segment_planes` bit for bit; is it, without kept runs.
void update_planes(Geometry& g, const EPix& epix, const Setup& setup, Rect changed);

/// Whether the planes are fitted to the depth after the segmentation: for quantised depth,
/// when the normals come from the depth.
bool fits_planes(const Geometry& g, const Setup& setup);

/// Fits each plane of g to the depth of its pixels, grows it over the neighbouring pixels
/// that lie on it and gives its pixels its normal (fit_planes.cpp). A function of the whole
/// image: `update_geometry` derives such a geometry again in full.
void fit_planes(Geometry& g, const EPix& epix, const Setup& setup);

/// Finds round columns among the fitted planes of quantised depth: neighbouring facets that
/// one cylinder explains, or a strip in front that lies on one, give its pixels its normals
/// and no plane (fit_cylinders.cpp). Run by fit_planes before it counts and numbers the
/// planes; returns the planes that lost pixels, in order.
std::vector<std::uint32_t> fit_cylinders(Geometry& g, const EPix& epix, const Setup& setup);

} // namespace capriccio::geometry_detail
