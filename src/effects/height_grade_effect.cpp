// Grading by height: the current colour more (or less) the higher a surface stands, between two
// heights along the scene's up axis; Piranesi's sunset on the tops of the buildings and the
// street light fading upward.
#include "world_effect_support.h"

namespace capriccio::effects {
namespace {

class HeightGradeEffect final : public paint::ColourSource {
public:
    HeightGradeEffect(const EffectContext& context, float low, float high, bool rising, bool smooth,
                      float strength)
        : m_depth(context.depth), m_rays(context.input.camera), m_up(scene_up(context.input)),
          m_colour(context.colour), m_low(low), m_inv_span(1.0f / (high - low)), m_rising(rising),
          m_smooth(smooth), m_strength(strength) {}

    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        const float* depth_row = m_depth.row(y).data();
        float value[k_row_chunk];
        for (int c0 = x0; c0 < x1; c0 += k_row_chunk) {
            const int n = std::min(k_row_chunk, x1 - c0);
            const float* depth = depth_row + c0;
            world_heights(m_rays, m_up, y, c0, n, depth, value);
            // Rising or fading, linear or smooth, as arithmetic so that the loop vectorises.
            const float low = m_low, inv_span = m_inv_span;
            const float flip = m_rising ? 0.0f : 1.0f, smooth = m_smooth ? 1.0f : 0.0f;
            for (int i = 0; i < n; ++i) {
                float t = clamp01((value[i] - low) * inv_span);
                t = flip + t * (1.0f - 2.0f * flip);
                value[i] = t + smooth * (t * t * (3.0f - 2.0f * t) - t);
            }
            write_amounts(m_colour, m_strength, value, depth, n, out + (c0 - x0));
        }
    }

private:
    const Plane<float>& m_depth;
    CameraRays m_rays;
    glm::vec3 m_up;
    Rgb m_colour;
    float m_low, m_inv_span;
    bool m_rising, m_smooth;
    float m_strength;
};

std::unique_ptr<paint::ColourSource> make(const EffectContext& context,
                                          const EffectParams& params) {
    const double low = params.number("low"), high = params.number("high");
    if (!(high > low))
        throw ParameterError("height_grade: 'high' (" + format_param_value(high) +
                             ") must be above 'low' (" + format_param_value(low) + ")");
    return std::make_unique<HeightGradeEffect>(
        context, float(low), float(high), params.text("direction") == "rising",
        params.text("curve") == "smooth", float(params.number("strength")));
}

} // namespace

const EffectInfo& height_grade_effect() {
    static const EffectInfo info{
        .name = "height_grade",
        .label = "Height grade",
        .category = "Depth",
        .help = "The current colour graded by the height of each surface along the scene's up "
                "axis: rising from nothing at 'low' to full at 'high' (a sunset catching the "
                "tops of the buildings), or fading upward (street light).",
        .params = {{.key = "low",
                    .label = "Low",
                    .min = -1e6,
                    .max = 1e6,
                    .ui_min = -50,
                    .ui_max = 200,
                    .unit = "m",
                    .default_value = 0.0,
                    .help = "the height where the grade starts"},
                   {.key = "high",
                    .label = "High",
                    .min = -1e6,
                    .max = 1e6,
                    .ui_min = -50,
                    .ui_max = 200,
                    .unit = "m",
                    .default_value = 30.0,
                    .help = "the height where the grade ends"},
                   {.key = "direction",
                    .label = "Direction",
                    .type = ParamType::Choice,
                    .default_value = std::string("rising"),
                    .help = "rising: stronger higher up; fading: strongest low down, fading "
                            "with height",
                    .choices = {"rising", "fading"}},
                   {.key = "curve",
                    .label = "Curve",
                    .type = ParamType::Choice,
                    .default_value = std::string("smooth"),
                    .help = "linear or smooth (eased at both ends) between the two heights",
                    .choices = {"linear", "smooth"}},
                   strength_param()},
        .create = make,
        .example = {"--set", "low=6", "--set", "high=40", "--set", "strength=0.8", "--colour",
                    "1,0.45,0.12", "--mode", "multiply"},
    };
    return info;
}

} // namespace capriccio::effects
