#pragma once
// Tone and its gradient, for the effects that respond to the picture's light and dark
// (hatching, and anything else that follows the tone): internal to src/effects.
#include <glm/vec2.hpp>

#include "capriccio/core/colour.h"
#include "capriccio/core/plane.h"

namespace capriccio::effects {

/// The displayed lightness of each pixel in [0, 1]: the Rec.709 luminance of the premultiplied
/// colour over white (as the canvas is shown), sRGB-encoded so that 0.5 looks mid-grey.
Plane<float> tone_plane(const Plane<Rgba>& image, int threads);

/// A separable Gaussian blur of `plane` with standard deviation `sigma` pixels (edges clamped);
/// `sigma` ≤ 0 returns the plane unchanged.
Plane<float> gaussian_blur(const Plane<float>& plane, float sigma, int threads);

/// The orientation field of the tone's gradient: per pixel the unit vector of the dominant
/// gradient axis (its sign is meaningless), from the structure tensor of the tone blurred by
/// `smoothing` pixels and averaged over 2 × `smoothing`. Where the tone is flat the tensor is
/// dominated by `fallback` (a unit vector), so the field turns smoothly to it there.
Plane<glm::vec2> tone_gradient_axis(const Plane<float>& tone, float smoothing, glm::vec2 fallback,
                                    int threads);

} // namespace capriccio::effects
