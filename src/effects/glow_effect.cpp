// Glow: the current colour graded by 3D distance from a source point, as the lamp-lit rooms of
// Piranesi's Figs 15-16: full at the source, fading to nothing at `radius`.
#include "effect_support.h"

#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "capriccio/core/parallel_for.h"
#include "capriccio/geometry/positions.h"

namespace capriccio::effects {
namespace {

class GlowEffect final : public paint::ColourSource {
public:
    GlowEffect(Plane<float> amount, Rgb colour) : m_amount(std::move(amount)), m_colour(colour) {}
    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        const float* a = m_amount.row(y).data();
        for (int x = x0; x < x1; ++x)
            out[x - x0] = {m_colour.r, m_colour.g, m_colour.b, a[x]};
    }

private:
    Plane<float> m_amount;
    Rgb m_colour;
};

std::unique_ptr<paint::ColourSource> make(const EffectContext& context,
                                          const EffectParams& params) {
    const glm::vec3 source(params.point("source"));
    const float radius = float(params.number("radius"));
    const float falloff = float(params.number("falloff"));
    const float strength = float(params.number("strength"));
    const Camera& camera = context.input.camera;
    const Plane<float>& depth = context.depth;
    Plane<float> amount(depth.width(), depth.height(), 0.0f);
    parallel_for(
        0, depth.height(),
        [&](int y0, int y1) {
            std::vector<glm::vec3> world(std::size_t(depth.width()));
            for (int y = y0; y < y1; ++y) {
                world_positions_row(camera, 0, y, depth.row(y), world);
                float* a = amount.row(y).data();
                for (int x = 0; x < depth.width(); ++x) {
                    const float d = glm::length(world[std::size_t(x)] - source);
                    // Non-finite positions (the sky) fail the test and get no glow.
                    const float t = d < radius ? 1.0f - d / radius : 0.0f;
                    a[x] = t > 0.0f ? std::min(1.0f, strength * std::pow(t, falloff)) : 0.0f;
                }
            }
        },
        context.threads, 8);
    return std::make_unique<GlowEffect>(std::move(amount), context.colour);
}

} // namespace

const EffectInfo& glow_effect() {
    static const EffectInfo info{
        .name = "glow",
        .label = "Glow",
        .category = "Light",
        .help = "The current colour graded by distance in 3D from a source point picked in the "
                "picture: full at the source, nothing beyond the radius. In Lighten or Screen "
                "mode, the light of a lamp.",
        .params = {{.key = "source",
                    .label = "Source",
                    .type = ParamType::Point,
                    .default_value = glm::dvec3(0.0),
                    .help = "the glowing point, usually picked on a surface"},
                   {.key = "radius",
                    .label = "Radius",
                    .min = 1e-6,
                    .max = 1e7,
                    .ui_min = 0.5,
                    .ui_max = 200,
                    .unit = "scene",
                    .default_value = 15.0,
                    .help = "distance at which the glow has faded to nothing",
                    .logarithmic = true},
                   {.key = "falloff",
                    .label = "Falloff",
                    .min = 0.05,
                    .max = 16,
                    .ui_min = 0.25,
                    .ui_max = 6,
                    .default_value = 2.0,
                    .help = "exponent of the fade: 1 linear, higher keeps the glow close to the "
                            "source",
                    .logarithmic = true},
                   {.key = "strength",
                    .label = "Strength",
                    .min = 0,
                    .max = 10,
                    .ui_min = 0,
                    .ui_max = 2,
                    .default_value = 1.0,
                    .help = "the effect at the source; above 1 widens the full-strength core"}},
        .create = make,
        .example = {"--set", "source=pixel:320,300", "--set", "radius=25", "--colour",
                    "1,0.65,0.25", "--mode", "screen"},
    };
    return info;
}

} // namespace capriccio::effects
