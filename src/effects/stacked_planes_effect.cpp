// Stacked planes: a solid texture of parallel planes a fixed distance apart in the scene, cut by
// the surfaces: brick courses on every wall at once, hatching that turns round a corner unbroken
// because it lives in 3D, not on the picture.
#include "world_effect_support.h"

namespace capriccio::effects {
namespace {

/// The box-filtered line pattern: lines of width t (fraction of a period) centred on whole
/// phases, averaged over a phase interval of width w. G is the pattern's running integral.
inline float filtered_lines(float phase, float t, float w) noexcept {
    const float q = phase + 0.5f * t;
    const float base = floor_fast(q);
    const float a = q - base - 0.5f * w, b = q - base + 0.5f * w;
    const float fa = floor_fast(a), fb = floor_fast(b);
    const float ga = fa * t + std::min(a - fa, t), gb = fb * t + std::min(b - fb, t);
    return (gb - ga) / w;
}

class StackedPlanesEffect final : public paint::ColourSource {
public:
    StackedPlanesEffect(const EffectContext& context, glm::vec3 axis, float spacing,
                        float thickness, float offset, float tone, float strength)
        : m_input(context.input.colour), m_depth(context.depth), m_rays(context.input.camera),
          m_axis(axis / spacing), m_offset(offset / spacing), m_thickness(thickness), m_tone(tone),
          m_colour(context.colour), m_strength(strength) {}

    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        const int width = m_depth.width();
        // The row below (above on the last row) gives the vertical phase difference.
        const int y2 = y + 1 < m_depth.height() ? y + 1 : y - 1;
        const float* depth_row = m_depth.row(y).data();
        const float* depth_row2 = y2 >= 0 ? m_depth.row(y2).data() : depth_row;
        float phase[k_row_chunk + 1], phase2[k_row_chunk], value[k_row_chunk];
        for (int c0 = x0; c0 < x1; c0 += k_row_chunk) {
            const int n = std::min(k_row_chunk, x1 - c0);
            // One pixel more to the right, for the horizontal phase difference, where there is one.
            const int m = std::min(n + 1, width - c0);
            const float* depth = depth_row + c0;
            phases(y, c0, m, depth, phase);
            phases(y2 >= 0 ? y2 : y, c0, n, depth_row2 + c0, phase2);
            std::fill(value, value + n, m_thickness);
            apply_tone(m_input, m_tone, y, c0, n, value);
            for (int i = 0; i < n; ++i) {
                // The pixel's footprint in phase: the larger of its differences to the right
                // and downward neighbours that are surfaces (cusps at silhouettes give the mean).
                const int r = i + 1 < m ? i + 1 : i - 1;
                const float dx = r >= 0 && hit(depth[r]) ? std::abs(phase[r] - phase[i]) : 0.0f;
                const float dy = hit(depth_row2[c0 + i]) ? std::abs(phase2[i] - phase[i]) : 0.0f;
                const float w = std::clamp(std::max(dx, dy), 1e-3f, 4.0f);
                value[i] = hit(depth[i]) ? filtered_lines(phase[i], value[i], w) : 0.0f;
            }
            write_amounts(m_colour, m_strength, value, depth, n, out + (c0 - x0));
        }
    }

private:
    /// Phase (position along the axis in spacings, less the offset) of n pixels of row y.
    void phases(int y, int x0, int n, const float* depth, float* out) const noexcept {
        world_heights(m_rays, m_axis, y, x0, n, depth, out);
        for (int i = 0; i < n; ++i)
            out[i] = hit(depth[i]) ? out[i] - m_offset : 0.0f;
    }

    const Plane<Rgba>& m_input;
    const Plane<float>& m_depth;
    CameraRays m_rays;
    glm::vec3 m_axis; ///< the unit axis divided by the spacing
    float m_offset, m_thickness, m_tone;
    Rgb m_colour;
    float m_strength;
};

std::unique_ptr<paint::ColourSource> make(const EffectContext& context,
                                          const EffectParams& params) {
    return std::make_unique<StackedPlanesEffect>(
        context, chosen_axis("stacked_planes", context.input, params),
        float(params.number("spacing")), float(params.number("thickness")),
        float(params.number("offset")), float(params.number("tone")),
        float(params.number("strength")));
}

} // namespace

const EffectInfo& stacked_planes_effect() {
    static const EffectInfo info{
        .name = "stacked_planes",
        .label = "Stacked planes",
        .category = "Solid texture",
        .help = "Parallel planes a set distance apart in the scene, drawn where they cut the "
                "surfaces: courses of brick on every wall, hatching that wraps round corners.",
        .params = {axis_param("up", "the planes' normal: the scene's up (horizontal planes: "
                                    "courses), a world axis, or 'direction'"),
                   direction_param(glm::dvec3(1, 1, 0)),
                   {.key = "spacing",
                    .label = "Spacing",
                    .min = 1e-4,
                    .max = 1e5,
                    .ui_min = 0.02,
                    .ui_max = 20,
                    .unit = "m",
                    .default_value = 1.0,
                    .help = "the distance between successive planes, in scene units",
                    .logarithmic = true},
                   {.key = "thickness",
                    .label = "Thickness",
                    .min = 0,
                    .max = 1,
                    .ui_min = 0,
                    .ui_max = 1,
                    .default_value = 0.15,
                    .help = "the lines' width as a fraction of the spacing"},
                   {.key = "offset",
                    .label = "Offset",
                    .min = -1e5,
                    .max = 1e5,
                    .ui_min = -10,
                    .ui_max = 10,
                    .unit = "m",
                    .default_value = 0.0,
                    .help = "moves every plane along the axis"},
                   tone_param(),
                   strength_param()},
        .create = make,
        .example = {"--set", "spacing=0.8", "--set", "thickness=0.18", "--set", "offset=0.4",
                    "--set", "strength=0.8", "--colour", "0.12,0.1,0.1", "--mode", "ink"},
    };
    return info;
}

} // namespace capriccio::effects
