#pragma once
/// What the z-buffer knows: per-pixel normals, plane ids (and through them orientations),
/// curvature and edge strengths, derived once from an EPix and updated locally after a change.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "capriccio/core/camera.h"
#include "capriccio/core/epix.h"
#include "capriccio/core/plane.h"
#include "capriccio/core/rect.h"

namespace capriccio {

namespace geometry_detail {
struct SegmentationRuns;
}

/// Where the normals of a Geometry come from.
enum class NormalSource {
    Auto,  ///< the EPix's imported normal pass when it has one, else the depth
    Depth, ///< always the depth, even when a normal pass is present
};

/// How to derive a Geometry. Every field is part of the result: `update_geometry` reuses them.
struct GeometryOptions {
    NormalSource normal_source = NormalSource::Auto;
    /// The depth's quantisation step in scene units (e.g. 0.001 for millimetre depth, or
    /// (far − near) / 255 for 8-bit depth); 0 estimates it from the image (the smallest step
    /// between neighbouring pixels). Tolerances and smoothing adapt to it.
    double depth_quantum = 0.0;
    /// Edge-aware smoothing of the depth before differentiation, in pixels; −1 chooses it from
    /// the quantum (0 for float depth).
    int smoothing_radius = -1;
    /// The depth at which quantisation noise is judged (scene units); 0 takes the image's 10th
    /// percentile depth.
    double reference_depth = 0.0;
    /// Worker threads; 0 (or less) uses every core. The result does not depend on it.
    int threads = 0;
    bool operator==(const GeometryOptions&) const = default;
};

/// One plane of the segmentation: the world plane `normal · p = distance`, where `normal` is the
/// unit world normal facing the camera and `p` a world point (scene units). Coplanar regions
/// that are not connected in the image share one plane.
struct GeometryPlane {
    glm::dvec3 normal{0.0};
    double distance = 0.0;
    std::uint16_t orientation = 0; ///< index into Geometry::orientations
    std::size_t pixels = 0;
    Rect bounds; ///< the pixels' bounding rectangle
    bool operator==(const GeometryPlane&) const = default;
};

/// Planes grouped by facing direction (within `kOrientationToleranceDeg`): all walls that face
/// the same way share one orientation.
struct GeometryOrientation {
    glm::dvec3 normal{0.0}; ///< unit world normal of the largest member plane
    std::size_t pixels = 0;
    std::uint32_t planes = 0; ///< number of member planes
    bool operator==(const GeometryOrientation&) const = default;
};

/// How the imported normal pass compares with the normals of the depth, on surface pixels away
/// from silhouettes and creases; a pixel disagrees beyond `kNormalDisagreementDeg`.
struct NormalCheck {
    bool imported = false;    ///< the normals come from the EPix's normal pass
    std::size_t compared = 0; ///< pixels compared
    std::size_t disagreeing = 0;
    double percent() const noexcept {
        return compared ? 100.0 * double(disagreeing) / double(compared) : 0.0;
    }
    bool operator==(const NormalCheck&) const = default;
};

/// Two planes within this angle (and distance tolerance) are one plane; degrees.
inline constexpr double kPlaneAngleToleranceDeg = 2.0;
/// Planes within this angle share an orientation; degrees.
inline constexpr double kOrientationToleranceDeg = 5.0;
/// An imported normal further than this from the depth's normal disagrees; degrees.
inline constexpr double kNormalDisagreementDeg = 3.0;
/// Edge strengths are stored in 0..255; at or above this a pixel is on that kind of edge.
inline constexpr std::uint8_t kEdgeThreshold = 128;
/// Connected planar regions smaller than this only join an existing plane, never found one;
/// a plane fitted to quantised depth that keeps fewer pixels than this is dropped.
inline constexpr std::size_t kMinPlanePixels = 16;

/// What the plane segmentation keeps so that `update_geometry` redoes it only around a change:
/// each row's runs of connected flat pixels and the links between rows (segment_planes.cpp).
/// Derived state, not part of the geometry's value: any two compare equal. Copies share it until
/// one of them is updated. Empty when the runs would be too many to keep (noise), or when the
/// planes are fitted to quantised depth; an update then segments the whole image again.
struct SegmentationMemo {
    std::shared_ptr<geometry_detail::SegmentationRuns> runs;
    bool operator==(const SegmentationMemo&) const noexcept { return true; }
};

/// The derived buffers of one EPix, all of its size. Background (no surface: depth +inf, NaN or
/// not positive) has normal (0,0,0), curvature 0, plane id 0, orientation id 0 and no edges.
/// Positions are not stored: `camera_position` / `world_position` (positions.h) compute them
/// from the depth, exactly and cheaply.
struct Geometry {
    Camera camera;
    /// The options used, every automatic field resolved (quantum, smoothing, reference depth).
    GeometryOptions options;

    /// Unit world normals facing the camera; (0,0,0) for background.
    Plane<glm::vec3> normal;
    /// Signed mean curvature in 1 / scene units: the mean of the normal curvatures along the
    /// image axes; positive where convex towards the camera (a sphere seen from outside: 1/r),
    /// 0 on planes.
    Plane<float> curvature;
    /// Depth discontinuity, relative to the pixel's footprint at its distance (so a grazing plane
    /// that reaches the horizon is not one); 255 against the background.
    Plane<std::uint8_t> silhouette;
    /// Normal discontinuity to a neighbour across no silhouette: 255 · √(1 − cos θ), so 90° is
    /// 255, 30° is 93.
    Plane<std::uint8_t> crease;
    /// 255 where a 4-neighbour has another material id, else 0.
    Plane<std::uint8_t> material_edge;
    /// Plane of each pixel: index into `planes`; 0 = none (background, or a curved surface).
    /// A pixel's orientation is its plane's (`orientation_at`, `orientation_ids`).
    Plane<std::uint32_t> plane_id;
    /// Plane table; entry 0 is "none". Ids are numbered by decreasing pixel count.
    std::vector<GeometryPlane> planes;
    /// Orientation table; entry 0 is "none".
    std::vector<GeometryOrientation> orientations;
    NormalCheck normal_check;
    /// 1 where the imported normal disagrees with the depth (only when `normal_check.imported`).
    Plane<std::uint8_t> normal_disagrees;
    SegmentationMemo segmentation;

    /// Orientation of pixel (x, y): index into `orientations`; 0 = none.
    std::uint16_t orientation_at(int x, int y) const noexcept {
        return planes[plane_id.at(x, y)].orientation;
    }
    int width() const noexcept { return normal.width(); }
    int height() const noexcept { return normal.height(); }
    bool operator==(const Geometry&) const = default;
};

/// The bytes a geometry holds: its buffers, tables and kept runs.
std::size_t geometry_bytes(const Geometry& geometry) noexcept;

/// The orientation of every pixel, as 32-bit ids (the locks' key width).
Plane<std::uint32_t> orientation_ids(const Geometry& geometry);

/// Derives every buffer of `epix`. Throws ParameterError when the EPix has no depth plane of the
/// camera's size.
Geometry derive_geometry(const EPix& epix, const GeometryOptions& options = {});

/// Re-derives `geometry` after `epix` changed inside `region` (its depth, materials or normals),
/// with the options it was derived with. The result equals `derive_geometry(epix,
/// geometry.options)` bit for bit. Per-pixel buffers are recomputed only near `region`, and so are
/// the segmentation's runs; the runs are then joined into planes over the whole image (cheap per
/// run), and only the ids that change are written. Quantised depth whose
/// normals come from the depth is derived again in full: its planes are fitted to the depth of
/// the whole image, and their normals replace the per-pixel ones.
void update_geometry(Geometry& geometry, const EPix& epix, Rect region);

} // namespace capriccio
