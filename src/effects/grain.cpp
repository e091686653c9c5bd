// Grain: wraps any colour source and changes how much of it takes at each pixel by the height
// of the paper there.
#include "capriccio/effects/grain.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "capriccio/core/error.h"

namespace capriccio::effects {
namespace {

class GrainedColour final : public paint::ColourSource {
public:
    GrainedColour(std::unique_ptr<paint::ColourSource> effect, std::shared_ptr<const Texture> paper,
                  const GrainSettings& settings)
        : m_effect(std::move(effect)), m_paper(std::move(paper)), m_settings(settings),
          m_texels_per_pixel(1.0f / settings.scale) {}

    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        m_effect->colour_row(y, x0, x1, out);
        const float v = (float(y) + 0.5f) * m_texels_per_pixel;
        for (int x = x0; x < x1; ++x) {
            Rgba& p = out[x - x0];
            if (p.a <= 0.0f)
                continue;
            const float g =
                m_paper->sample_grey((float(x) + 0.5f) * m_texels_per_pixel, v, m_texels_per_pixel);
            p.a = grain_response(p.a, std::clamp(g, 0.0f, 1.0f), m_settings);
        }
    }

private:
    std::unique_ptr<paint::ColourSource> m_effect;
    std::shared_ptr<const Texture> m_paper;
    GrainSettings m_settings;
    float m_texels_per_pixel;
};

} // namespace

std::unique_ptr<paint::ColourSource> with_grain(std::unique_ptr<paint::ColourSource> effect,
                                                std::shared_ptr<const Texture> paper,
                                                const GrainSettings& settings) {
    if (!(settings.strength >= 0.0f && settings.strength <= 1.0f))
        throw ParameterError(
            fmt::format("grain: strength {} is outside [0, 1]", settings.strength));
    if (!(settings.scale > 0.0f) || !std::isfinite(settings.scale))
        throw ParameterError(fmt::format("grain: scale {} must be positive", settings.scale));
    if (!(settings.contrast > 0.0f) || !std::isfinite(settings.contrast))
        throw ParameterError(fmt::format("grain: contrast {} must be positive", settings.contrast));
    if (settings.strength == 0.0f || !paper)
        return effect;
    return std::make_unique<GrainedColour>(std::move(effect), std::move(paper), settings);
}

} // namespace capriccio::effects
