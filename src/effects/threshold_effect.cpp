// Threshold: a screen texture against the picture's tone, pen and ink (a step: ink or paper,
// nothing between; Piranesi paper Fig 18) or wood engraving (a sigmoid whose softness lets the
// lines swell and taper; Fig 19), in paper space or in perspective.
#include "capriccio/effects/texture.h"
#include "effect_support.h"
#include "texture_mapping.h"
#include "texture_span.h"
#include "tone.h"

#include <array>
#include <cmath>

namespace capriccio::effects {
namespace {

constexpr int kChunk = TextureMapper::kMaxRow;
static_assert(kChunk <= kSpanPixels);

/// The logistic function 1 / (1 + e^-x), tabulated on [-kSigmoidRange, kSigmoidRange] and
/// interpolated (an exp per pixel costs more than the rest of the effect), 0 or 1 beyond.
class Sigmoid {
public:
    Sigmoid() {
        for (int i = 0; i <= kSteps; ++i) {
            const double x = (double(i) / kSteps * 2.0 - 1.0) * kSigmoidRange;
            m_table[std::size_t(i)] = float(1.0 / (1.0 + std::exp(-x)));
        }
    }
    float operator()(float x) const noexcept {
        const float f = (x + kSigmoidRange) * (float(kSteps) / (2.0f * kSigmoidRange));
        if (!(f > 0.0f))
            return 0.0f;
        if (f >= float(kSteps))
            return 1.0f;
        const int i = int(f);
        const float t = f - float(i);
        return m_table[std::size_t(i)] +
               (m_table[std::size_t(i) + 1] - m_table[std::size_t(i)]) * t;
    }

private:
    static constexpr float kSigmoidRange = 12.0f;
    static constexpr int kSteps = 2048;
    std::array<float, kSteps + 1> m_table{};
};

class ThresholdEffect final : public paint::ColourSource {
public:
    ThresholdEffect(const EffectContext& context, std::shared_ptr<const Texture> screen,
                    const MappingSettings& mapping, bool from_canvas, float softness, float bias,
                    bool paint_paper, Rgb paper)
        : m_screen(std::move(screen)), m_mapper(context, mapping, m_screen->width()),
          m_tone(tone_plane(from_canvas ? context.canvas : context.input.colour, context.threads)),
          m_ink(context.colour), m_paper(paper), m_softness(softness),
          m_inverse_softness(softness > 0.0f ? 1.0f / softness : 0.0f), m_bias(bias),
          m_paint_paper(paint_paper) {}

    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        TextureMapper::Footprints f;
        float ink[kChunk];
        const float* tone = m_tone.row(y).data();
        for (int c0 = x0; c0 < x1; c0 += kChunk) {
            const int c1 = std::min(x1, c0 + kChunk), n = c1 - c0;
            m_mapper.map_row(y, c0, c1, f);
            float screens[kChunk];
            sample_grey_span(*m_screen, n, f.u, f.v, f.minor, f.au, f.av, screens);
            for (int i = 0; i < n; ++i) {
                // Ink where the darkness exceeds the screen (0 is the core of a line).
                const float darkness = 1.0f - tone[c0 + i] + m_bias;
                const float screen = f.minor[i] < 0.0f ? 2.0f : screens[i];
                const float d = darkness - screen;
                ink[i] = m_softness > 0.0f ? m_sigmoid(d * m_inverse_softness)
                                           : (d > 0.0f ? 1.0f : 0.0f);
                if (f.minor[i] < 0.0f)
                    ink[i] = 0.0f;
            }
            Rgba* o = out + (c0 - x0);
            if (m_paint_paper) {
                for (int i = 0; i < n; ++i) {
                    const Rgb c = lerp(m_paper, m_ink, ink[i]);
                    o[i] = {c.r, c.g, c.b, 1.0f};
                }
            } else {
                for (int i = 0; i < n; ++i)
                    o[i] = {m_ink.r, m_ink.g, m_ink.b, ink[i]};
            }
        }
    }

private:
    std::shared_ptr<const Texture> m_screen;
    TextureMapper m_mapper;
    Plane<float> m_tone;
    Rgb m_ink, m_paper;
    Sigmoid m_sigmoid;
    float m_softness, m_inverse_softness, m_bias;
    bool m_paint_paper;
};

std::unique_ptr<paint::ColourSource> make(const EffectContext& context,
                                          const EffectParams& params) {
    const bool sigmoid = params.text("function") == "sigmoid";
    return std::make_unique<ThresholdEffect>(
        context, find_texture(params.text("texture")), mapping_settings(params),
        params.text("tone") == "canvas", sigmoid ? float(params.number("softness")) : 0.0f,
        float(params.number("bias")), params.toggle("paint_paper"), params.colour("paper"));
}

std::vector<ParamSpec> threshold_params() {
    std::vector<ParamSpec> p{
        {.key = "texture",
         .label = "Screen",
         .type = ParamType::Texture,
         .default_value = std::string("hatching"),
         .help = "the screen: ink where the picture's darkness exceeds its value (hatching, "
                 "engraving, hatch, cross-hatch, noise... or an image file)"}};
    for (ParamSpec& m : mapping_params("paper", 16.0, 384.0))
        p.push_back(std::move(m));
    p.push_back({.key = "function",
                 .label = "Function",
                 .type = ParamType::Choice,
                 .default_value = std::string("step"),
                 .help = "step: ink or paper and nothing between (pen and ink, bitmap); "
                         "sigmoid: soft-edged lines that swell with the darkness (engraving)",
                 .choices = {"step", "sigmoid"}});
    p.push_back({.key = "softness",
                 .label = "Softness",
                 .min = 0.001,
                 .max = 1,
                 .ui_min = 0.005,
                 .ui_max = 0.3,
                 .default_value = 0.05,
                 .help = "sigmoid: the width of the transition, in tone",
                 .logarithmic = true});
    p.push_back(picture_choice_param(
        "tone", "Tone from",
        "the tone of the input rendering, or of the canvas as painted so far"));
    p.push_back({.key = "bias",
                 .label = "Darken",
                 .min = -1,
                 .max = 1,
                 .ui_min = -0.5,
                 .ui_max = 0.5,
                 .default_value = 0.0,
                 .help = "added to the darkness: more ink above 0, less below"});
    p.push_back({.key = "paint_paper",
                 .label = "Paint paper",
                 .type = ParamType::Toggle,
                 .default_value = true,
                 .help = "paints the paper colour where there is no ink, so the result has only "
                         "the two colours; off: only the ink is painted"});
    p.push_back({.key = "paper",
                 .label = "Paper",
                 .type = ParamType::Colour,
                 .default_value = Rgb{1, 1, 1},
                 .help = "the paper's colour, scene-linear"});
    return p;
}

} // namespace

const EffectInfo& threshold_effect() {
    static const EffectInfo info{
        .name = "threshold",
        .label = "Threshold",
        .category = "Texture",
        .help = "A screen texture against the picture's tone: pen and ink or bitmap (a step, two "
                "colours only) or wood engraving (a sigmoid), in paper space or perspective.",
        .params = threshold_params(),
        .create = make,
        .needs_geometry = true,
        .example = {"--set", "texture=hatching", "--set", "scale=48", "--colour", "0.02,0.02,0.03"},
    };
    return info;
}

} // namespace capriccio::effects
