// Halo: the current colour round a picked world point, falling off with the 3D distance from it
// (a lamp's pool of light on the walls and the ground, not a disc on the picture).
#include "world_effect_support.h"

namespace capriccio::effects {
namespace {

enum class Falloff { Linear, Smooth, Quadratic };

class HaloEffect final : public paint::ColourSource {
public:
    HaloEffect(const EffectContext& context, glm::vec3 centre, float radius, Falloff falloff,
               float strength)
        : m_depth(context.depth), m_rays(context.input.camera), m_colour(context.colour),
          m_centre(centre), m_inv_radius(1.0f / radius), m_falloff(falloff), m_strength(strength) {}

    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        // The falloff as a weighted sum rather than a branch, so that the loop vectorises.
        const glm::vec3 c = m_centre;
        const float inv_radius = m_inv_radius;
        const float linear = m_falloff == Falloff::Linear ? 1.0f : 0.0f;
        const float smooth = m_falloff == Falloff::Smooth ? 1.0f : 0.0f;
        const float quadratic = m_falloff == Falloff::Quadratic ? 1.0f : 0.0f;
        world_chunks(
            m_rays, m_depth, m_colour, m_strength, y, x0, x1, out,
            [&](int, int n, const float*, float* px, const float* py, const float* pz) {
                for (int i = 0; i < n; ++i) {
                    const float dx = px[i] - c.x, dy = py[i] - c.y, dz = pz[i] - c.z;
                    // 1 at the centre, 0 at the radius and beyond.
                    const float t =
                        clamp01(1.0f - std::sqrt(dx * dx + dy * dy + dz * dz) * inv_radius);
                    px[i] = linear * t + smooth * (t * t * (3.0f - 2.0f * t)) + quadratic * (t * t);
                }
            });
    }

private:
    const Plane<float>& m_depth;
    CameraRays m_rays;
    Rgb m_colour;
    glm::vec3 m_centre;
    float m_inv_radius;
    Falloff m_falloff;
    float m_strength;
};

std::unique_ptr<paint::ColourSource> make(const EffectContext& context,
                                          const EffectParams& params) {
    const std::string& f = params.text("falloff");
    const Falloff falloff = f == "linear"   ? Falloff::Linear
                            : f == "smooth" ? Falloff::Smooth
                                            : Falloff::Quadratic;
    return std::make_unique<HaloEffect>(context, glm::vec3(params.point("centre")),
                                        float(params.number("radius")), falloff,
                                        float(params.number("strength")));
}

} // namespace

const EffectInfo& halo_effect() {
    static const EffectInfo info{
        .name = "halo",
        .label = "Halo",
        .category = "Depth",
        .help = "The current colour round a picked point of the scene, fading with the true 3D "
                "distance from it to nothing at the radius: light from a lamp, a glow on the "
                "walls near it.",
        .params = {centre_param("the world point the halo surrounds (pick it in the picture)"),
                   {.key = "radius",
                    .label = "Radius",
                    .min = 1e-4,
                    .max = 1e6,
                    .ui_min = 0.1,
                    .ui_max = 200,
                    .unit = "m",
                    .default_value = 20.0,
                    .help = "the 3D distance where the halo ends",
                    .logarithmic = true},
                   {.key = "falloff",
                    .label = "Falloff",
                    .type = ParamType::Choice,
                    .default_value = std::string("smooth"),
                    .help = "how the amount falls from the centre to the radius: linear, smooth "
                            "(eased) or quadratic (a bright core)",
                    .choices = {"linear", "smooth", "quadratic"}},
                   strength_param()},
        .create = make,
        .example = {"--set", "centre=pixel:330,300", "--set", "radius=25", "--colour",
                    "1,0.75,0.35", "--mode", "lighten"},
    };
    return info;
}

} // namespace capriccio::effects
