// Noise: a solid texture of gradient noise in the scene's space, plain, fractal or turbulent, so
// that its grain stays on the surfaces and shrinks with distance.
#include "noise.h"
#include "world_effect_support.h"

namespace capriccio::effects {
namespace {

enum class NoiseKind { Plain, Fractal, Turbulence };

class NoiseTextureEffect final : public paint::ColourSource {
public:
    NoiseTextureEffect(const EffectContext& context, NoiseKind kind, float scale, int octaves,
                       float contrast, std::uint64_t seed, float tone, float strength)
        : m_input(context.input.colour), m_depth(context.depth), m_rays(context.input.camera),
          m_noise(seed), m_kind(kind), m_inv_scale(1.0f / scale), m_octaves(octaves),
          m_contrast(contrast), m_tone(tone), m_colour(context.colour), m_strength(strength) {}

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
                const float x = px[i] * m_inv_scale, yy = py[i] * m_inv_scale,
                            z = pz[i] * m_inv_scale;
                // Octaves finer than a pixel only add sparkle: they are left out.
                const float periods = m_rays.pixel_footprint(depth[i]) * m_inv_scale;
                const int octaves = std::max(
                    1, std::min(m_octaves, 1 + int(std::log2(1.0f / std::max(periods, 1e-6f)))));
                float v;
                switch (m_kind) {
                case NoiseKind::Plain:
                    v = m_noise.unit_noise(x, yy, z);
                    break;
                case NoiseKind::Fractal:
                    v = m_noise.unit_fbm(x, yy, z, octaves);
                    break;
                default:
                    v = std::min(2.0f * m_noise.turbulence(x, yy, z, octaves), 1.0f);
                    break;
                }
                px[i] = fade_to_mean(std::clamp(0.5f + (v - 0.5f) * m_contrast, 0.0f, 1.0f), 0.5f,
                                     periods);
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
    NoiseKind m_kind;
    float m_inv_scale;
    int m_octaves;
    float m_contrast, m_tone;
    Rgb m_colour;
    float m_strength;
};

std::unique_ptr<paint::ColourSource> make(const EffectContext& context,
                                          const EffectParams& params) {
    const std::string& k = params.text("kind");
    const NoiseKind kind = k == "noise"     ? NoiseKind::Plain
                           : k == "fractal" ? NoiseKind::Fractal
                                            : NoiseKind::Turbulence;
    return std::make_unique<NoiseTextureEffect>(
        context, kind, float(params.number("scale")), params.integer("octaves"),
        float(params.number("contrast")), std::uint64_t(params.integer("seed")),
        float(params.number("tone")), float(params.number("strength")));
}

} // namespace

const EffectInfo& noise_effect() {
    static const EffectInfo info{
        .name = "noise",
        .label = "Noise",
        .category = "Solid texture",
        .help = "Gradient noise in the scene's space: a grain that stays on the surfaces and "
                "recedes with them; plain, fractal (several octaves) or turbulent.",
        .params = {{.key = "kind",
                    .label = "Kind",
                    .type = ParamType::Choice,
                    .default_value = std::string("fractal"),
                    .help = "noise: one octave, soft blobs; fractal: octaves added, a cloudy "
                            "grain (mean 0.5); turbulence: |noise| added, creased like smoke "
                            "(twice the turbulence, at most 1)",
                    .choices = {"noise", "fractal", "turbulence"}},
                   {.key = "scale",
                    .label = "Scale",
                    .min = 1e-4,
                    .max = 1e5,
                    .ui_min = 0.05,
                    .ui_max = 50,
                    .unit = "m",
                    .default_value = 3.0,
                    .help = "the size of the largest features, in scene units",
                    .logarithmic = true},
                   {.key = "octaves",
                    .label = "Octaves",
                    .type = ParamType::Integer,
                    .min = 1,
                    .max = 10,
                    .ui_min = 1,
                    .ui_max = 8,
                    .default_value = 5.0,
                    .help = "layers of detail, each twice as fine and half as strong"},
                   {.key = "contrast",
                    .label = "Contrast",
                    .min = 0,
                    .max = 10,
                    .ui_min = 0,
                    .ui_max = 4,
                    .default_value = 1.5,
                    .help = "spreads the values away from 0.5 (1 leaves them as they are)"},
                   seed_param(),
                   tone_param(),
                   strength_param()},
        .create = make,
        .example = {"--set", "scale=4", "--set", "contrast=2.2", "--set", "strength=0.7",
                    "--colour", "0.25,0.2,0.15", "--mode", "multiply"},
    };
    return info;
}

} // namespace capriccio::effects
