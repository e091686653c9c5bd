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

/// A length in scene units on a log slider, from 0.1 mm to 100 km.
inline ParamSpec length_param(std::string key, std::string label, double ui_min, double ui_max,
                              double default_value, std::string help) {
    return {.key = std::move(key),
            .label = std::move(label),
            .min = 1e-4,
            .max = 1e5,
            .ui_min = ui_min,
            .ui_max = ui_max,
            .unit = "m",
            .default_value = default_value,
            .help = std::move(help),
            .logarithmic = true};
}

/// "octaves": how many layers of noise are added, each finer than the last.
inline ParamSpec octaves_param(std::string help) {
    return {.key = "octaves",
            .label = "Octaves",
            .type = ParamType::Integer,
            .min = 1,
            .max = 10,
            .ui_min = 1,
            .ui_max = 8,
            .default_value = 5.0,
            .help = std::move(help)};
}

/// "sharpness": the power a periodic profile is raised to; higher draws thinner lines.
inline ParamSpec sharpness_param(double ui_max, double default_value, std::string help) {
    return {.key = "sharpness",
            .label = "Sharpness",
            .min = 0.1,
            .max = 64,
            .ui_min = 0.25,
            .ui_max = ui_max,
            .default_value = default_value,
            .help = std::move(help),
            .logarithmic = true};
}

/// "density": how thick a medium (fog, mist) is, as an extinction per metre.
inline ParamSpec density_param(double default_value, std::string help) {
    return {.key = "density",
            .label = "Density",
            .min = 0,
            .max = 100,
            .ui_min = 0.0001,
            .ui_max = 1,
            .unit = "1/m",
            .default_value = default_value,
            .help = std::move(help),
            .logarithmic = true};
}

/// "centre": a world point, picked in the picture.
inline ParamSpec centre_param(std::string help) {
    return {.key = "centre",
            .label = "Centre",
            .type = ParamType::Point,
            .default_value = glm::dvec3(0, 0, 0),
            .help = std::move(help)};
}

/// Calls shade(c0, n, depth, px, py, pz) for each chunk [c0, c0 + n) of the span [x0, x1) of row
/// y, with the pixels' depths and world positions; shade leaves the chunk's amounts in px, which
/// are then written as `colour` at `strength` (0 on the background). Chunks keep the buffers on
/// the stack, so that no row allocates.
template <class Shade>
void world_chunks(const CameraRays& rays, const Plane<float>& depth_plane, Rgb colour,
                  float strength, int y, int x0, int x1, Rgba* out, Shade&& shade) noexcept {
    const float* depth_row = depth_plane.row(y).data();
    float px[k_row_chunk], py[k_row_chunk], pz[k_row_chunk];
    for (int c0 = x0; c0 < x1; c0 += k_row_chunk) {
        const int n = std::min(k_row_chunk, x1 - c0);
        const float* depth = depth_row + c0;
        world_points(rays, y, c0, n, depth, px, py, pz);
        shade(c0, n, depth, px, py, pz);
        write_amounts(colour, strength, px, depth, n, out + (c0 - x0));
    }
}

/// What a solid texture reads from its context (positions, the input's tone) and how it writes;
/// its row is value(p, depth) at each world point p that the scene covers, weighted by tone.
class SolidTextureRows {
public:
    SolidTextureRows(const EffectContext& context, float tone, float strength)
        : m_input(context.input.colour), m_depth(context.depth), m_rays(context.input.camera),
          m_tone(tone), m_colour(context.colour), m_strength(strength) {}

    const CameraRays& rays() const noexcept { return m_rays; }

    template <class Value>
    void colour_row(int y, int x0, int x1, Rgba* out, Value&& value) const noexcept {
        world_chunks(
            m_rays, m_depth, m_colour, m_strength, y, x0, x1, out,
            [&](int c0, int n, const float* depth, float* px, const float* py, const float* pz) {
                for (int i = 0; i < n; ++i)
                    px[i] = hit(depth[i]) ? value(glm::vec3(px[i], py[i], pz[i]), depth[i]) : 0.0f;
                apply_tone(m_input, m_tone, y, c0, n, px);
            });
    }

private:
    const Plane<Rgba>& m_input;
    const Plane<float>& m_depth;
    CameraRays m_rays;
    float m_tone;
    Rgb m_colour;
    float m_strength;
};

} // namespace capriccio::effects
