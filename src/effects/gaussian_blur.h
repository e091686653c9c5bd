#pragma once
// Gaussian blurs of RGBA float images whose cost does not grow with the radius: three extended
// box filters (Gwosdek et al. 2011) of running sums on rows and columns. Their variances add up
// to exactly the requested sigma², for fractional sigmas too. Small sigmas, where a kernel of
// a few taps is cheaper than the boxes, take the sampled kernel of gaussian_kernel_blur.h,
// of exactly that variance too. Borders are mirrored (half-sample symmetric), which keeps
// each pass doubly stochastic and so the mean exact.
#include "capriccio/core/colour.h"
#include "capriccio/core/plane.h"

#include <vector>

namespace capriccio::effects {

/// Blurs `image` in place by a Gaussian of standard deviation `sigma` pixels (≤ 0: unchanged),
/// on up to `threads` threads (≤ 0: every core). The result does not depend on the threads.
void gaussian_blur(Plane<Rgba>& image, double sigma, int threads = 1);

/// Blurs each pixel of `image` by its own `sigma` (pixels, same size; ≤ 0 keeps the pixel):
/// a pyramid of uniform blurs at sigma 1 (the binomial kernel 1 4 6 4 1, whose variance is 1),
/// 2, 4, ... (the coarse ones computed at reduced resolution), blended per pixel.
Plane<Rgba> variable_blur(const Plane<Rgba>& image, const Plane<float>& sigma, int threads = 1);
/// The same into `out` (not `image`), whose memory is reused when it has the image's size.
void variable_blur(const Plane<Rgba>& image, const Plane<float>& sigma, Plane<Rgba>& out,
                   int threads = 1);

/// The coarse levels of a variable blur, kept between calls so that blurring images of one
/// size again allocates nothing (at 3840 × 2160 they are 44 MB, and fresh memory costs page
/// faults and zeroing on every call).
struct VariableBlurLevels {
    std::vector<Plane<Rgba>> coarse;
};
/// The same, with the coarse levels in `levels` (reused when they have the sizes).
void variable_blur(const Plane<Rgba>& image, const Plane<float>& sigma, Plane<Rgba>& out,
                   VariableBlurLevels& levels, int threads = 1);

} // namespace capriccio::effects
