// Wood: a solid texture of growth rings round an axis, wobbled by noise, carved out of the
// scene as if each surface were cut from one log.
#include <numbers>

#include "noise.h"
#include "world_effect_support.h"

namespace capriccio::effects {
namespace {

inline float ring_profile(float phase, float sharpness) noexcept {
    const float c = 0.5f - 0.5f * std::cos(2.0f * std::numbers::pi_v<float> * phase);
    return std::pow(c, sharpness);
}

class WoodEffect final : public paint::ColourSource {
public:
    WoodEffect(const EffectContext& context, glm::vec3 axis, glm::vec3 centre, float spacing,
               float wobble, float grain, float sharpness, std::uint64_t seed, float tone,
               float strength)
        : m_rows(context, tone, strength), m_noise(seed), m_axis(axis), m_centre(centre),
          m_inv_spacing(1.0f / spacing), m_wobble(wobble), m_inv_grain(1.0f / grain),
          m_sharpness(sharpness),
          m_mean(period_mean([&](float p) { return ring_profile(p, sharpness); })) {}

    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        m_rows.colour_row(y, x0, x1, out, [&](glm::vec3 world, float depth) {
            const glm::vec3 p = world - m_centre;
            const glm::vec3 radial = p - glm::dot(p, m_axis) * m_axis;
            const glm::vec3 g = p * m_inv_grain;
            const float phase = std::sqrt(glm::dot(radial, radial)) * m_inv_spacing +
                                m_wobble * m_noise.fbm(g.x, g.y, g.z, 3);
            const float periods = m_rows.rays().pixel_footprint(depth) * m_inv_spacing;
            return fade_to_mean(ring_profile(phase, m_sharpness), m_mean, periods);
        });
    }

private:
    SolidTextureRows m_rows;
    GradientNoise m_noise;
    glm::vec3 m_axis, m_centre;
    float m_inv_spacing, m_wobble, m_inv_grain, m_sharpness, m_mean;
};

std::unique_ptr<paint::ColourSource> make(const EffectContext& context,
                                          const EffectParams& params) {
    return std::make_unique<WoodEffect>(
        context, chosen_axis("wood", context.input, params), glm::vec3(params.point("centre")),
        float(params.number("spacing")), float(params.number("wobble")),
        float(params.number("grain")), float(params.number("sharpness")),
        std::uint64_t(params.integer("seed")), float(params.number("tone")),
        float(params.number("strength")));
}

} // namespace

const EffectInfo& wood_effect() {
    static const EffectInfo info{
        .name = "wood",
        .label = "Wood",
        .category = "Solid texture",
        .help = "Growth rings round an axis through the scene, wobbled by noise: every surface "
                "looks cut from the same log.",
        .params = {axis_param("x", "the axis the rings go round: the scene's up, a world axis, "
                                   "or 'direction'"),
                   direction_param(glm::dvec3(1, 0, 0)),
                   centre_param("a world point on the rings' axis (pick it in the picture)"),
                   length_param("spacing", "Ring spacing", 0.005, 10, 0.5,
                                "the distance between successive rings, in scene units"),
                   {.key = "wobble",
                    .label = "Wobble",
                    .min = 0,
                    .max = 20,
                    .ui_min = 0,
                    .ui_max = 4,
                    .default_value = 1.0,
                    .help = "how far the noise moves the rings, in ring spacings"},
                   length_param("grain", "Wobble scale", 0.01, 50, 4.0,
                                "the size of the wobble's features, in scene units"),
                   sharpness_param(16, 3.0, "higher values draw thinner, darker rings"),
                   seed_param(),
                   tone_param(),
                   strength_param()},
        .create = make,
        .example = {"--set", "axis=direction", "--set", "direction=1,0.3,0.2", "--set",
                    "spacing=1.2", "--set", "wobble=1.5", "--set", "grain=8", "--set",
                    "strength=0.6", "--colour", "0.35,0.18,0.06", "--mode", "multiply"},
    };
    return info;
}

} // namespace capriccio::effects
