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
        : m_input(context.input.colour), m_depth(context.depth), m_rays(context.input.camera),
          m_noise(seed), m_axis(axis), m_centre(centre), m_inv_spacing(1.0f / spacing),
          m_wobble(wobble), m_inv_grain(1.0f / grain), m_sharpness(sharpness),
          m_mean(period_mean([&](float p) { return ring_profile(p, sharpness); })), m_tone(tone),
          m_colour(context.colour), m_strength(strength) {}

    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        const float* depth_row = m_depth.row(y).data();
        float px[k_row_chunk], py[k_row_chunk], pz[k_row_chunk];
        for (int c0 = x0; c0 < x1; c0 += k_row_chunk) {
            const int n = std::min(k_row_chunk, x1 - c0);
            const float* depth = depth_row + c0;
            world_points(m_rays, y, c0, n, depth, px, py, pz);
            for (int i = 0; i < n; ++i) {
                if (!hit(depth[i])) {
                    px[i] = 0;
                    continue;
                }
                const glm::vec3 p = glm::vec3(px[i], py[i], pz[i]) - m_centre;
                const glm::vec3 radial = p - glm::dot(p, m_axis) * m_axis;
                const glm::vec3 g = p * m_inv_grain;
                const float phase = std::sqrt(glm::dot(radial, radial)) * m_inv_spacing +
                                    m_wobble * m_noise.fbm(g.x, g.y, g.z, 3);
                const float periods = m_rays.pixel_footprint(depth[i]) * m_inv_spacing;
                px[i] = fade_to_mean(ring_profile(phase, m_sharpness), m_mean, periods);
            }
            apply_tone(m_input, m_tone, y, c0, n, px);
            write_amounts(m_colour, m_strength, px, depth, n, out + (c0 - x0));
        }
    }

private:
    const Plane<Rgba>& m_input;
    const Plane<float>& m_depth;
    CameraRays m_rays;
    GradientNoise m_noise;
    glm::vec3 m_axis, m_centre;
    float m_inv_spacing, m_wobble, m_inv_grain, m_sharpness, m_mean, m_tone;
    Rgb m_colour;
    float m_strength;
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
                   {.key = "centre",
                    .label = "Centre",
                    .type = ParamType::Point,
                    .default_value = glm::dvec3(0, 0, 0),
                    .help = "a world point on the rings' axis (pick it in the picture)"},
                   {.key = "spacing",
                    .label = "Ring spacing",
                    .min = 1e-4,
                    .max = 1e5,
                    .ui_min = 0.005,
                    .ui_max = 10,
                    .unit = "m",
                    .default_value = 0.5,
                    .help = "the distance between successive rings, in scene units",
                    .logarithmic = true},
                   {.key = "wobble",
                    .label = "Wobble",
                    .min = 0,
                    .max = 20,
                    .ui_min = 0,
                    .ui_max = 4,
                    .default_value = 1.0,
                    .help = "how far the noise moves the rings, in ring spacings"},
                   {.key = "grain",
                    .label = "Wobble scale",
                    .min = 1e-4,
                    .max = 1e5,
                    .ui_min = 0.01,
                    .ui_max = 50,
                    .unit = "m",
                    .default_value = 4.0,
                    .help = "the size of the wobble's features, in scene units",
                    .logarithmic = true},
                   {.key = "sharpness",
                    .label = "Sharpness",
                    .min = 0.1,
                    .max = 64,
                    .ui_min = 0.25,
                    .ui_max = 16,
                    .default_value = 3.0,
                    .help = "higher values draw thinner, darker rings",
                    .logarithmic = true},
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
