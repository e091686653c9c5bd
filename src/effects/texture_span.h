#pragma once
// A row of anisotropic texture samples at once, for the effects that map a texture onto each
// pixel (texture, threshold). Internal to src/effects.
#include "capriccio/effects/texture.h"

namespace capriccio::effects {

/// Pixels one call takes at most.
inline constexpr int kSpanPixels = 128;

/// out[i] = texture.sample_grey(u[i], v[i], minor[i], au[i], av[i]) for i in [0, n), n ≤
/// kSpanPixels, where minor[i] ≥ 0; out[i] is left unset where minor[i] < 0 (no surface). The
/// same values as the one-pixel sampler, computed in stages that keep the per-sample work
/// branch-free and the texel arithmetic in loops that vectorise.
void sample_grey_span(const Texture& texture, int n, const float* u, const float* v,
                      const float* minor, const float* au, const float* av, float* out) noexcept;

} // namespace capriccio::effects
