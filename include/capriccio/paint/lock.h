#pragma once
/// Locks: masks captured from the stroke's first pixel. "Piranesi uses Locks, and does not even
/// have a selection tool."
#include <cstdint>

#include <glm/vec3.hpp>

#include "capriccio/core/colour.h"
#include "capriccio/core/epix.h"
#include "capriccio/core/plane.h"

namespace capriccio::paint {

/// Which locks a stroke or fill asks for; they combine (a pixel must pass every one).
struct LockSpec {
    bool material = false;    ///< same material as the first pixel (anti-aliased by coverage)
    bool plane = false;       ///< same plane id as the first pixel (needs plane ids)
    bool orientation = false; ///< same orientation id (or a normal within the tolerance)
    bool colour = false;      ///< input colour within `colour_tolerance` of the first pixel's
    bool depth_range = false; ///< depth within [d0 - depth_below, d0 + depth_above]
    bool background = false;  ///< only pixels with no surface (depth +inf)
    /// Picks one lock from what is under the first pixel: its plane when it lies on one, else its
    /// material, else the background. Added to the explicit locks above.
    bool automatic = false;
    /// Caps the total effect each pixel receives until a release operation: overlapping
    /// translucent strokes do not build up.
    bool accumulation = false;
    float colour_tolerance = 0.05f; ///< largest per-channel difference, scene-linear
    float depth_below = 0.5f;       ///< scene units nearer than the first pixel
    float depth_above = 0.5f;       ///< scene units farther than the first pixel
    /// Used only when no orientation ids are given: the largest angle between normals.
    float orientation_tolerance_deg = 5;
    bool operator==(const LockSpec&) const = default;
};

/// Where the per-pixel keys of the locks come from. Every non-null plane has the image's size.
/// `plane` and `orientation` are ids from the geometry module (0 = none) and may be null.
struct LockSources {
    const Plane<std::uint32_t>* material = nullptr;
    const Plane<std::uint32_t>* plane = nullptr;
    const Plane<std::uint32_t>* orientation = nullptr;
    const Plane<float>* depth = nullptr;
    const Plane<Rgba>* input_colour = nullptr;
    const IdCoverage* material_coverage = nullptr; ///< Cryptomatte ranks of `material`'s ids
    const Plane<glm::vec3>* normal = nullptr;      ///< unit world normals

    /// The sources an EPix itself provides (plane and orientation ids left null).
    static LockSources from(const EPix& epix);
};

/// A LockSpec resolved against the first pixel: the keys every other pixel is compared with.
struct CapturedLock {
    bool material = false, plane = false, orientation_id = false, orientation_normal = false;
    bool colour = false, depth_range = false, background = false;
    bool material_coverage = false; ///< compare by Cryptomatte coverage rather than by id
    std::uint32_t material_key = 0, plane_key = 0, orientation_key = 0;
    Rgba colour_key;
    float colour_tolerance = 0;
    float depth_lo = 0, depth_hi = 0;
    glm::vec3 normal_key{0, 0, 0};
    float cos_tolerance = 1;
    /// True when no lock is active: every pixel passes with mask 1.
    bool none() const noexcept;
};

/// Resolves `spec` at pixel (x, y) (clamped into the image). Throws ParameterError when a lock
/// needs a source that `sources` lacks (a plane lock without plane ids, say).
CapturedLock capture_lock(const LockSpec& spec, const LockSources& sources, int x, int y);

/// The lock mask of pixels [x0, x1) of row y, in [0, 1] (fractional on anti-aliased material
/// edges), written to out[0 .. x1-x0). Branch-free per pixel; allocates nothing.
void lock_mask_row(const CapturedLock& lock, const LockSources& sources, int y, int x0, int x1,
                   float* out) noexcept;

} // namespace capriccio::paint
