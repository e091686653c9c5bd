#pragma once
// A row of anisotropic texture samples at once, for the effects that map a texture onto each
// pixel (texture, threshold). Internal to src/effects.
#include "capriccio/effects/texture.h"

namespace capriccio::effects {

/// Pixels one call takes at most.
inline constexpr int kSpanPixels = 128;

/// out[i] = texture.sample_grey(u[i], v[i], minor[i], au[i], av[i]) for i in [0, n), n ≤
/// kSpanPixels, where minor[i] ≥ 0; out[i] is 0 where minor[i] < 0 (no surface). The same
/// values as the one-pixel sampler, bit for bit, computed in loops without branches that
/// vectorise: per pixel, then one round per sample along the major axis.
void sample_grey_span(const Texture& texture, int n, const float* u, const float* v,
                      const float* minor, const float* au, const float* av, float* out) noexcept;

} // namespace capriccio::effects
