#pragma once
/// The pixels a dab covers and how much: a circle on the paper, or the image of a disc lying on
/// the surface in perspective (an ellipse that shrinks with distance).
#include <glm/vec3.hpp>

#include "capriccio/core/camera.h"
#include "capriccio/core/plane.h"
#include "capriccio/core/rect.h"
#include "capriccio/paint/stroke.h"

namespace capriccio::paint {

/// A dab prepared for rasterising. For every pixel centre (u, v) the kernel computes q, the
/// squared distance to the dab centre in units of the radius, and the coverage from q.
///
/// Paper: q = ((u − cx)² + (v − cy)²) / r².
/// Perspective: the viewing ray through (u, v) is X(s) = O(u, v) + s·D(u, v) in camera space
/// (both affine in u and v); it meets the disc's plane n·(X − P) = 0 at s = n·(P − O) / n·D, and
/// q = |X − P|² / R². Pixels whose ray misses the plane in front of the camera get q = ∞.
struct DabFootprint {
    Rect bounds; ///< pixels that may be covered, clipped to the image
    bool perspective = false;
    float cx = 0, cy = 0; ///< paper: centre, pixels
    float inv_r2 = 0;     ///< 1 / radius² (pixels² or scene units²)
    // Perspective: O − P and D at u = v = 0 and their per-pixel steps, camera space.
    glm::vec3 o0{0}, ou{0}, ov{0}, d0{0}, du{0}, dv{0};
    glm::vec3 n{0, 0, 1}; ///< the disc's unit normal, camera space
    float edge = 1;       ///< coverage = clamp((edge − sqrt(q)) · inv_soft, 0, 1)
    float inv_soft = 1;
    float radius_px = 0; ///< the dab's radius in pixels at its centre (approximate in perspective)
    bool valid = false;  ///< false when the dab covers nothing (no surface under it)
};

/// Prepares `dab` for an image seen by `camera`. Perspective dabs read the depth and the world
/// normal at the pixel under the centre (`normals` may be null, or zero there: then the normal
/// comes from the depth). A perspective dab over the background is not valid.
/// Hardness 1 gives a one-pixel anti-aliased edge centred on the radius, so the coverage sums
/// to the footprint's area.
DabFootprint dab_footprint(const Dab& dab, const Camera& camera, const Plane<float>& depth,
                           const Plane<glm::vec3>* normals);

/// Coverage of pixels [x0, x1) of row y, in [0, 1], written to out[0 .. x1-x0). Branch-free.
void dab_coverage_row(const DabFootprint& footprint, int y, int x0, int x1, float* out) noexcept;

/// Pixels per scene unit, for a small disc on the surface at pixel (x, y): f / depth in
/// perspective, the scale in orthographic. 0 over the background.
float pixels_per_unit(const Camera& camera, const Plane<float>& depth, int x, int y) noexcept;

} // namespace capriccio::paint
