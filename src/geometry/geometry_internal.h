#pragma once
// Internals shared by the geometry kernels: the tolerances that follow from the camera and the
// depth's quantisation.
#include <cstdint>
#include <vector>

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
