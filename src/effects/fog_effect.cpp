// Fog and aerial perspective: the current colour over the picture, more of it with distance.
#include "colour_with_alpha.h"
#include "core/simd_clones.h"
#include "world_effect_support.h"

namespace capriccio::effects {
namespace {

struct FogSettings {
    bool exponential = false;
    bool planar = false;    ///< planar depth instead of the distance from the eye
    bool clear_sky = false; ///< the background gets no fog
    float near = 0, far = 1, density = 0, strength = 1;
};

// Two loops rather than a branch per pixel, so that each vectorises (the settings are copied
// to locals: `out` could alias them). The amounts are monotone in the distance; the
// background's +inf distance gives the far value, 1, unless the sky is to stay clear.
CAPRICCIO_SIMD_CLONES
void fog_row(const FogSettings& s, float inv_span, Rgb c, const CameraRays& rays,
             const float* depth_row, int y, int x0, int x1, Rgba* out) noexcept {
    const float strength = s.strength, sky = s.clear_sky ? 0.0f : strength;
    const float near = s.near, density = s.density;
    float distance[k_row_chunk], alpha[k_row_chunk];
    for (int c0 = x0; c0 < x1; c0 += k_row_chunk) {
        const int n = std::min(k_row_chunk, x1 - c0);
        const float* depth = depth_row + c0;
        Rgba* o = out + (c0 - x0);
        if (s.planar)
            std::copy(depth, depth + n, distance);
        else
            eye_distances(rays, y, c0, n, depth, distance);
        if (s.exponential) {
            for (int i = 0; i < n; ++i) {
                // exp_negative takes positive arguments as 0: no clamp of d − near needed.
                const float a = strength - strength * exp_negative(density * (near - distance[i]));
                alpha[i] = where_hit(depth[i], a, sky);
            }
        } else {
            for (int i = 0; i < n; ++i) {
                const float a = strength * clamp01((distance[i] - near) * inv_span);
                alpha[i] = where_hit(depth[i], a, sky);
            }
        }
        colour_with_alpha(c, alpha, n, o);
    }
}

class FogEffect final : public paint::ColourSource {
public:
    FogEffect(const EffectContext& context, const FogSettings& s)
        : m_depth(context.depth), m_rays(context.input.camera), m_colour(context.colour), m_s(s),
          m_inv_span(1.0f / (s.far - s.near)) {}

    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        fog_row(m_s, m_inv_span, m_colour, m_rays, m_depth.row(y).data(), y, x0, x1, out);
    }

private:
    const Plane<float>& m_depth;
    CameraRays m_rays;
    Rgb m_colour;
    FogSettings m_s;
    float m_inv_span;
};

std::unique_ptr<paint::ColourSource> make(const EffectContext& context,
                                          const EffectParams& params) {
    FogSettings s{.exponential = params.text("falloff") == "exponential",
                  .planar = params.text("distance") == "depth",
                  .clear_sky = params.text("background") == "clear",
                  .near = float(params.number("near")),
                  .far = float(params.number("far")),
                  .density = float(params.number("density")),
                  .strength = float(params.number("strength"))};
    if (!s.exponential && !(s.far > s.near))
        throw ParameterError("fog: 'far' (" + format_param_value(double(s.far)) +
                             ") must be beyond 'near' (" + format_param_value(double(s.near)) +
                             ") for the linear falloff");
    return std::make_unique<FogEffect>(context, s);
}

} // namespace

const EffectInfo& fog_effect() {
    static const EffectInfo info{
        .name = "fog",
        .label = "Fog",
        .category = "Depth",
        .help = "Aerial perspective: the current colour laid over the picture, more of it the "
                "further the surface is from the eye, linearly between two distances or "
                "exponentially with a density.",
        .params = {{.key = "falloff",
                    .label = "Falloff",
                    .type = ParamType::Choice,
                    .default_value = std::string("linear"),
                    .help = "linear: none before 'near', full beyond 'far'; exponential: "
                            "1 - exp(-density x (distance - near))",
                    .choices = {"linear", "exponential"}},
                   {.key = "near",
                    .label = "Near",
                    .min = 0,
                    .max = 1e6,
                    .ui_min = 0,
                    .ui_max = 500,
                    .unit = "m",
                    .default_value = 10.0,
                    .help = "the distance where the fog begins"},
                   {.key = "far",
                    .label = "Far",
                    .min = 0,
                    .max = 1e6,
                    .ui_min = 0,
                    .ui_max = 1000,
                    .unit = "m",
                    .default_value = 200.0,
                    .help = "the distance where the fog is full (linear falloff)"},
                   density_param(0.01, "how quickly the fog thickens (exponential falloff)"),
                   {.key = "distance",
                    .label = "Distance",
                    .type = ParamType::Choice,
                    .default_value = std::string("eye"),
                    .help = "eye: the true distance from the eye; depth: the planar depth along "
                            "the view axis",
                    .choices = {"eye", "depth"}},
                   {.key = "background",
                    .label = "Sky",
                    .type = ParamType::Choice,
                    .default_value = std::string("far"),
                    .help = "far: the background (sky) gets the full fog; clear: none",
                    .choices = {"far", "clear"}},
                   strength_param()},
        .create = make,
        .example = {"--set", "near=20", "--set", "far=260", "--set", "strength=0.85", "--colour",
                    "0.72,0.78,0.88"},
    };
    return info;
}

} // namespace capriccio::effects
