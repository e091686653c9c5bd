// Marble: veins from a sine of the position along an axis, bent by turbulence (Perlin 1985), a
// solid texture so that the veins run on from one face of a block to the next.
#include <numbers>

#include "noise.h"
#include "world_effect_support.h"

namespace capriccio::effects {
namespace {

/// 1 on a vein (where the sine crosses zero), falling to 0 between veins.
inline float vein_profile(float phase, float sharpness) noexcept {
    const float s = std::sin(std::numbers::pi_v<float> * phase);
    return std::pow(1.0f - std::abs(s), sharpness);
}

class MarbleEffect final : public paint::ColourSource {
public:
    MarbleEffect(const EffectContext& context, glm::vec3 axis, float spacing, float turbulence,
                 float scale, int octaves, float sharpness, std::uint64_t seed, float tone,
                 float strength)
        : m_rows(context, tone, strength), m_noise(seed), m_axis(axis / spacing),
          m_inv_spacing(1.0f / spacing), m_turbulence(turbulence), m_inv_scale(1.0f / scale),
          m_octaves(octaves), m_sharpness(sharpness),
          m_mean(period_mean([&](float p) { return vein_profile(p, sharpness); })) {}

    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        m_rows.colour_row(y, x0, x1, out, [&](glm::vec3 p, float depth) {
            const glm::vec3 q = p * m_inv_scale;
            // One vein per spacing along the axis, moved by up to `turbulence` spacings.
            const float phase =
                glm::dot(p, m_axis) + m_turbulence * m_noise.turbulence(q.x, q.y, q.z, m_octaves);
            const float periods = m_rows.rays().pixel_footprint(depth) * m_inv_spacing;
            return fade_to_mean(vein_profile(phase, m_sharpness), m_mean, periods);
        });
    }

private:
    SolidTextureRows m_rows;
    GradientNoise m_noise;
    glm::vec3 m_axis; ///< the unit axis divided by the spacing
    float m_inv_spacing, m_turbulence, m_inv_scale;
    int m_octaves;
    float m_sharpness, m_mean;
};

std::unique_ptr<paint::ColourSource> make(const EffectContext& context,
                                          const EffectParams& params) {
    return std::make_unique<MarbleEffect>(
        context, chosen_axis("marble", context.input, params), float(params.number("spacing")),
        float(params.number("turbulence")), float(params.number("scale")),
        params.integer("octaves"), float(params.number("sharpness")),
        std::uint64_t(params.integer("seed")), float(params.number("tone")),
        float(params.number("strength")));
}

} // namespace

const EffectInfo& marble_effect() {
    static const EffectInfo info{
        .name = "marble",
        .label = "Marble",
        .category = "Solid texture",
        .help = "Veins of marble through the scene: a sine of the position along an axis, "
                "bent by turbulence, so that they run on from face to face.",
        .params = {axis_param("direction", "the direction across the veins: the scene's up, a "
                                           "world axis, or 'direction'"),
                   direction_param(glm::dvec3(1, 0.4, 0.7)),
                   length_param("spacing", "Vein spacing", 0.01, 20, 2.0,
                                "the distance between veins before the turbulence bends them"),
                   {.key = "turbulence",
                    .label = "Turbulence",
                    .min = 0,
                    .max = 20,
                    .ui_min = 0,
                    .ui_max = 6,
                    .default_value = 2.5,
                    .help = "how far the veins are bent, in vein spacings"},
                   length_param("scale", "Turbulence scale", 0.01, 50, 3.0,
                                "the size of the largest bends, in scene units"),
                   octaves_param("layers of detail in the turbulence"),
                   sharpness_param(32, 6.0, "higher values draw thinner veins"),
                   seed_param(),
                   tone_param(),
                   strength_param()},
        .create = make,
        .example = {"--set", "spacing=3", "--set", "turbulence=3", "--set", "scale=4", "--set",
                    "strength=0.75", "--colour", "0.3,0.32,0.38", "--mode", "multiply"},
    };
    return info;
}

} // namespace capriccio::effects
