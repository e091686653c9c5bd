// Mist lying on the ground: its density is greatest at the ground level and thins upward
// exponentially over a given height; the amount seen at a pixel is integrated along the ray
// from the eye (or, as a flat layer, read at the surface's height alone).
#include "world_effect_support.h"

namespace capriccio::effects {
namespace {

struct MistSettings {
    bool along_ray = true;
    float ground = 0, height = 1, density = 0, strength = 1;
};

class MistEffect final : public paint::ColourSource {
public:
    MistEffect(const EffectContext& context, const MistSettings& s)
        : m_depth(context.depth), m_rays(context.input.camera), m_up(scene_up(context.input)),
          m_colour(context.colour), m_s(s), m_inv_height(1.0f / s.height),
          m_eye_height(glm::dot(m_rays.eye(), m_up)) {}

    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        const float* depth_row = m_depth.row(y).data();
        float h[k_row_chunk], d[k_row_chunk], z[k_row_chunk];
        for (int c0 = x0; c0 < x1; c0 += k_row_chunk) {
            const int n = std::min(k_row_chunk, x1 - c0);
            const float* depth = depth_row + c0;
            if (!m_s.along_ray || !m_rays.perspective()) {
                // The layer: the density at the surface's own height.
                world_heights(m_rays, m_up, y, c0, n, depth, h);
                for (int i = 0; i < n; ++i)
                    h[i] = exp_negative(-std::max(h[i] - m_s.ground, 0.0f) * m_inv_height);
                write_amounts(m_colour, m_s.strength, h, depth, n, out + (c0 - x0));
                continue;
            }
            // The background's rays are followed at depth 1 for their direction.
            for (int i = 0; i < n; ++i)
                z[i] = hit(depth[i]) ? depth[i] : 1.0f;
            world_heights(m_rays, m_up, y, c0, n, z, h);
            eye_distances(m_rays, y, c0, n, z, d);
            ray_row(depth, h, d, n, out + (c0 - x0));
        }
    }

private:
    /// Density ρ(h) = exp(−max(h − ground, 0) / height): 1 at and below the ground. Its mean
    /// over a straight segment whose ends are at heights a ≤ b is exact: the part below the
    /// ground at 1, the rest e^(−a'/H)·(1 − e^(−(b'−a')/H)) / ((b'−a')/H). Transmission is
    /// exp(−density · length · mean).
    void ray_row(const float* depth, const float* h, const float* d, int n,
                 Rgba* out) const noexcept {
        const float g = m_s.ground, inv_h = m_inv_height, e = m_eye_height;
        for (int i = 0; i < n; ++i) {
            const float lo = std::min(e, h[i]), hi = std::max(e, h[i]);
            const float span = hi - lo;
            const float below =
                span > 0 ? std::clamp((g - lo) / span, 0.0f, 1.0f) : (lo <= g ? 1.0f : 0.0f);
            const float a = std::max(lo - g, 0.0f) * inv_h, b = std::max(hi - g, 0.0f) * inv_h;
            const float u = b - a;
            const float mean_rise =
                u < 1e-3f ? 1.0f - 0.5f * u + u * u * (1.0f / 6.0f) : (1.0f - exp_negative(-u)) / u;
            const float mean = below + (1.0f - below) * exp_negative(-a) * mean_rise;
            const float surface = 1.0f - exp_negative(-m_s.density * d[i] * mean);
            // A background ray: upward ones leave the mist (their optical depth converges),
            // level and downward ones stay in it for ever.
            const float rise = (h[i] - e) / d[i]; // per unit of distance
            const float below_length = std::max(g - e, 0.0f) / std::max(rise, 1e-20f);
            const float above =
                m_s.height * exp_negative(-std::max(e - g, 0.0f) * inv_h) / std::max(rise, 1e-20f);
            const float sky =
                rise > 1e-6f ? 1.0f - exp_negative(-m_s.density * (below_length + above)) : 1.0f;
            const float f = hit(depth[i]) ? surface : sky;
            out[i] = {m_colour.r, m_colour.g, m_colour.b, m_s.strength * f};
        }
    }

    const Plane<float>& m_depth;
    CameraRays m_rays;
    glm::vec3 m_up;
    Rgb m_colour;
    MistSettings m_s;
    float m_inv_height, m_eye_height;
};

std::unique_ptr<paint::ColourSource> make(const EffectContext& context,
                                          const EffectParams& params) {
    const MistSettings s{.along_ray = params.text("model") == "ray",
                         .ground = float(params.number("ground")),
                         .height = float(params.number("height")),
                         .density = float(params.number("density")),
                         .strength = float(params.number("strength"))};
    return std::make_unique<MistEffect>(context, s);
}

} // namespace

const EffectInfo& mist_effect() {
    static const EffectInfo info{
        .name = "mist",
        .label = "Mist",
        .category = "Depth",
        .help = "Mist lying on the ground: thickest at the ground level and thinning upward "
                "over a height, integrated along each view ray (or a flat layer read at the "
                "surface's height), in the current colour.",
        .params = {{.key = "ground",
                    .label = "Ground level",
                    .min = -1e6,
                    .max = 1e6,
                    .ui_min = -50,
                    .ui_max = 100,
                    .unit = "m",
                    .default_value = 0.0,
                    .help = "the height where the mist is thickest"},
                   {.key = "height",
                    .label = "Height",
                    .min = 1e-3,
                    .max = 1e5,
                    .ui_min = 0.1,
                    .ui_max = 100,
                    .unit = "m",
                    .default_value = 4.0,
                    .help = "the mist thins by a factor e for every this much above the ground",
                    .logarithmic = true},
                   density_param(0.02, "how thick the mist is at the ground (model 'ray')"),
                   {.key = "model",
                    .label = "Model",
                    .type = ParamType::Choice,
                    .default_value = std::string("ray"),
                    .help = "ray: the mist met along the view ray, so it also gathers with "
                            "distance; layer: the density at the surface's height only",
                    .choices = {"ray", "layer"}},
                   strength_param()},
        .create = make,
        .example = {"--set", "height=5", "--set", "density=0.03", "--set", "strength=0.9",
                    "--colour", "0.85,0.88,0.92"},
    };
    return info;
}

} // namespace capriccio::effects
