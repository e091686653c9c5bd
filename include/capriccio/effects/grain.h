#pragma once
/// Grain: a paper texture (or fractal noise) that modulates how readily any effect takes, as
/// charcoal catches the tooth of watercolour paper, or a mezzotint's rocked ground holds ink
/// (Piranesi paper, Figs 20-21).
#include <memory>
#include <string>

#include "capriccio/effects/texture.h"
#include "capriccio/paint/colour_source.h"

namespace capriccio::effects {

struct GrainSettings {
    float strength = 0; ///< 0: no grain, the effect unchanged; 1: the grain's response entirely
    float scale = 1;    ///< pixels per texel of the paper: > 1 coarser grain
    /// How sharply the paper's peaks separate from its valleys: the slope of the response.
    float contrast = 4;
    bool operator==(const GrainSettings&) const = default;
};

/// The amount `a` of an effect after the grain, at paper height `g` (0 valley, 1 peak): `a`
/// times a response that is 1/2 where the paper stands at 1 − a and rises with `contrast` per
/// unit of height above it, clamped to [0, 1]. Light pressure (small `a`) catches only the
/// peaks; full pressure covers the peaks and half-fills the deepest valleys. `strength` blends
/// the response with 1; the result is 0 where `a` is 0.
inline float grain_response(float a, float g, const GrainSettings& s) noexcept {
    const float m = 0.5f + s.contrast * (g - 1.0f + a);
    const float r = m < 0.0f ? 0.0f : m > 1.0f ? 1.0f : m;
    return a * (1.0f + (r - 1.0f) * s.strength);
}

/// `effect` with each pixel's `a` changed by the grain of `paper` in paper space. Returns
/// `effect` itself when the strength is 0. Throws ParameterError for a strength outside [0, 1]
/// or a scale or contrast that is not positive.
std::unique_ptr<paint::ColourSource> with_grain(std::unique_ptr<paint::ColourSource> effect,
                                                std::shared_ptr<const Texture> paper,
                                                const GrainSettings& settings);

} // namespace capriccio::effects
