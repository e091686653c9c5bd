#pragma once
// Parameters and row helpers shared by the effects that read the scene's world positions (solid
// textures, fog, mist, halo, height grading). Internal to src/effects.
#include <algorithm>
#include <cmath>
#include <string>

#include "capriccio/core/error.h"
#include "effect_support.h"
#include "world_rows.h"

namespace capriccio::effects {

/// "strength": the largest effect scale; 0 changes nothing.
inline ParamSpec strength_param(double default_value = 1.0) {
    return {.key = "strength",
            .label = "Strength",
            .min = 0,
            .max = 1,
            .ui_min = 0,
            .ui_max = 1,
            .default_value = default_value,
            .help = "how much of the effect applies where it is fullest; 0 changes nothing"};
}

/// "tone": how far a pattern follows the input's tone.
inline ParamSpec tone_param() {
    return {.key = "tone",
            .label = "Follow tone",
            .min = -1,
            .max = 1,
            .ui_min = -1,
            .ui_max = 1,
            .default_value = 0.0,
            .help = "1: the pattern shows where the input is dark and fades where it is light; "
                    "-1 the reverse; 0 everywhere alike"};
}

/// A direction chosen as the scene's up, a world axis, or a given vector.
inline ParamSpec axis_param(std::string default_value, std::string help) {
    return {.key = "axis",
            .label = "Axis",
            .type = ParamType::Choice,
            .default_value = std::move(default_value),
            .help = std::move(help),
            .choices = {"up", "x", "y", "z", "direction"}};
}
inline ParamSpec direction_param(glm::dvec3 default_value) {
    return {.key = "direction",
            .label = "Direction",
            .type = ParamType::Point,
            .default_value = default_value,
            .help = "the direction as x,y,z (world axes) when the axis is 'direction'"};
}
/// The unit vector that "axis" (and "direction") select; throws for a zero direction.
inline glm::vec3 chosen_axis(std::string_view effect, const EPix& input,
                             const EffectParams& params) {
    const std::string& axis = params.text("axis");
    if (axis == "up")
        return scene_up(input);
    if (axis == "x")
        return {1, 0, 0};
    if (axis == "y")
        return {0, 1, 0};
    if (axis == "z")
        return {0, 0, 1};
    const glm::dvec3 d = params.point("direction");
    const double length = std::sqrt(glm::dot(d, d));
    if (!(length > 1e-12) || !std::isfinite(length))
        throw ParameterError(std::string(effect) + ": 'direction' must be a non-zero vector");
    return glm::vec3(d / length);
}

/// "seed": which of the noise's patterns; the same seed gives the same texture in every
/// operation, so strokes painted one after the other join up.
inline ParamSpec seed_param() {
    return {.key = "seed",
            .label = "Seed",
            .type = ParamType::Integer,
            .min = 0,
            .max = 1e9,
            .ui_min = 0,
            .ui_max = 100,
            .default_value = 1.0,
            .help = "which pattern of the noise; the same seed gives the same texture"};
}

/// A periodic pattern's value faded to its mean where one pixel covers `periods` periods or
/// more (from a quarter of a period on), so that distant surfaces get a calm tone, not moiré.
inline float fade_to_mean(float value, float mean, float periods) noexcept {
    const float k = std::clamp((periods - 0.25f) * (1.0f / 0.75f), 0.0f, 1.0f);
    return lerp(value, mean, k * k * (3.0f - 2.0f * k));
}

/// The mean over one period of a profile f on [0, 1), by the midpoint rule.
template <class F>
float period_mean(F&& f) {
    const int n = 4096;
    double sum = 0;
    for (int i = 0; i < n; ++i)
        sum += double(f((float(i) + 0.5f) / float(n)));
    return float(sum / n);
}

/// Multiplies a[i] by the tone weight of input pixels [x0, x0 + n) of row y: with tone t > 0,
/// 1 − t·lightness (more where darker); with t < 0, 1 + t·(1 − lightness). Lightness is the
/// square root of the luminance, near enough to perceived lightness.
inline void apply_tone(const Plane<Rgba>& input, float tone, int y, int x0, int n,
                       float* a) noexcept {
    if (tone == 0.0f)
        return;
    const Rgba* row = input.row(y).data() + x0;
    for (int i = 0; i < n; ++i) {
        const float l = std::sqrt(std::clamp(luminance(straight(row[i])), 0.0f, 1.0f));
        a[i] *= tone > 0 ? 1.0f - tone * l : 1.0f + tone * (1.0f - l);
    }
}

/// out[i] = the colour with a = strength · value[i] clamped to [0, 1], and a = 0 where the depth
/// is the background's.
inline void write_amounts(Rgb colour, float strength, const float* value, const float* depth, int n,
                          Rgba* out) noexcept {
    for (int i = 0; i < n; ++i) {
        const float a = clamp01(strength * value[i]);
        out[i] = {colour.r, colour.g, colour.b, where_hit(depth[i], a, 0.0f)};
    }
}

} // namespace capriccio::effects
