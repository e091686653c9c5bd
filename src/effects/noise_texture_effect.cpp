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
        : m_rows(context, tone, strength), m_noise(seed), m_kind(kind), m_inv_scale(1.0f / scale),
          m_octaves(octaves), m_contrast(contrast) {}

    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        m_rows.colour_row(y, x0, x1, out, [&](glm::vec3 p, float depth) {
            const float x = p.x * m_inv_scale, yy = p.y * m_inv_scale, z = p.z * m_inv_scale;
            // Octaves finer than a pixel only add sparkle: they are left out.
            const float periods = m_rows.rays().pixel_footprint(depth) * m_inv_scale;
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
            return fade_to_mean(std::clamp(0.5f + (v - 0.5f) * m_contrast, 0.0f, 1.0f), 0.5f,
                                periods);
        });
    }

private:
    SolidTextureRows m_rows;
    GradientNoise m_noise;
    NoiseKind m_kind;
    float m_inv_scale;
    int m_octaves;
    float m_contrast;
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
                   length_param("scale", "Scale", 0.05, 50, 3.0,
                                "the size of the largest features, in scene units"),
                   octaves_param("layers of detail, each twice as fine and half as strong"),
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
