#pragma once
// The Gaussian blur of small sigmas: a sampled kernel, rows and columns in one pass.
#include "capriccio/core/colour.h"
#include "capriccio/core/plane.h"

namespace capriccio::effects {

/// The largest sigma `kernel_blur` is for: its cost grows with the radius, and from here on
/// the three boxes of `gaussian_blur`, whose cost does not, are as fast.
inline constexpr double kKernelBlurLargestSigma = 3.0;

/// Blurs `image` in place by a sampled Gaussian of radius ⌈3σ⌉ whose width is solved so that
/// its variance is exactly sigma² (0 < sigma ≤ kKernelBlurLargestSigma, else
/// std::invalid_argument; ≤ 0 changes nothing), with mirrored borders, on up to `threads` threads
/// (≤ 0: every core; the result does not depend on them). Each row of the result is the
/// column kernel over the original rows and then the row kernel, so the image is read and
/// written once.
void kernel_blur(Plane<Rgba>& image, double sigma, int threads = 1);

} // namespace capriccio::effects
