// Image-space hatching (1995 paper, Fig 9): parallel anti-aliased lines of the current colour
// that respond to the picture's tone by their weight, their spacing, or their direction.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <vector>

#include <glm/geometric.hpp>

#include "capriccio/core/error.h"
#include "capriccio/core/random.h"
#include "effect_support.h"
#include "tone.h"

namespace capriccio::effects {
namespace {

enum class Response { None, Weight, Spacing, Direction };

Response parse_response(const std::string& name) {
    if (name == "weight")
        return Response::Weight;
    if (name == "spacing")
        return Response::Spacing;
    if (name == "direction")
        return Response::Direction;
    return Response::None;
}

/// Coverage of a pixel whose centre is `d` pixels (across the line) from the centre of a line of
/// width `w`: the overlap of the pixel's unit footprint with the line's, a box filter.
inline float line_overlap(float d, float w) noexcept {
    const float half = 0.5f * w;
    return std::clamp(std::min(d + 0.5f, half) - std::max(d - 0.5f, -half), 0.0f, 1.0f);
}

/// Coverage of parallel lines `spacing` apart at phase `u` (in spacings; lines at integers).
inline float lines_coverage(float u, float spacing, float w) noexcept {
    const float d = std::abs(u - std::floor(u + 0.5f)) * spacing;
    return std::min(1.0f, line_overlap(d, w) + line_overlap(spacing - d, w));
}

/// Unit line direction on screen for `deg` counter-clockwise from horizontal (y is down).
glm::vec2 direction_of(double deg) {
    const double r = deg * std::numbers::pi / 180.0;
    return {float(std::cos(r)), float(-std::sin(r))};
}

/// Rotates a screen vector counter-clockwise (as seen) by `deg`.
glm::vec2 rotate_on_screen(glm::vec2 v, double deg) {
    const float r = float(deg * std::numbers::pi / 180.0);
    const float c = std::cos(r), s = std::sin(r);
    return {v.x * c + v.y * s, -v.x * s + v.y * c};
}

/// Evenly spaced streamlines of a line-direction field (Jobard & Lefer 1997), drawn as
/// anti-aliased lines whose width follows the darkness: the direction response, where lines run
/// at a fixed angle to the tone's gradient and so curve with the shading.
class StreamlineHatch {
public:
    StreamlineHatch(const Plane<glm::vec2>& field, const Plane<float>& darkness, float spacing,
                    float thickness, std::uint64_t seed)
        : m_field(field), m_darkness(darkness), m_spacing(spacing), m_thickness(thickness),
          m_cols(std::max(1, int(std::ceil(float(field.width()) / spacing)))),
          m_rows(std::max(1, int(std::ceil(float(field.height()) / spacing)))),
          m_cells(std::size_t(m_cols) * std::size_t(m_rows)),
          m_coverage(field.width(), field.height(), 0.0f) {
        trace_all(seed);
    }
    Plane<float> take_coverage() { return std::move(m_coverage); }

private:
    struct Point {
        glm::vec2 p;
        int line;
        int index;
    };
    using Line = std::vector<glm::vec2>;

    bool inside(glm::vec2 p) const noexcept {
        return p.x >= 0 && p.y >= 0 && p.x < float(m_field.width()) &&
               p.y < float(m_field.height());
    }
    glm::vec2 direction_at(glm::vec2 p) const noexcept {
        const int x = std::clamp(int(p.x), 0, m_field.width() - 1);
        const int y = std::clamp(int(p.y), 0, m_field.height() - 1);
        return m_field.at(x, y);
    }
    std::vector<Point>& cell_of(glm::vec2 p) {
        const int cx = std::clamp(int(p.x / m_spacing), 0, m_cols - 1);
        const int cy = std::clamp(int(p.y / m_spacing), 0, m_rows - 1);
        return m_cells[std::size_t(cy) * std::size_t(m_cols) + std::size_t(cx)];
    }
    /// True when a point of another line (or of this line, far back along it) is nearer than
    /// `distance` to `p`.
    bool crowded(glm::vec2 p, float distance, int line, int index) const {
        const int cx = int(p.x / m_spacing), cy = int(p.y / m_spacing);
        const float d2 = distance * distance;
        const int own_gap = int(std::ceil(3.0f * m_spacing / kStep));
        for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, m_rows - 1); ++y)
            for (int x = std::max(cx - 1, 0); x <= std::min(cx + 1, m_cols - 1); ++x)
                for (const Point& q :
                     m_cells[std::size_t(y) * std::size_t(m_cols) + std::size_t(x)]) {
                    if (q.line == line && std::abs(q.index - index) <= own_gap)
                        continue;
                    const glm::vec2 e = q.p - p;
                    if (glm::dot(e, e) < d2)
                        return true;
                }
        return false;
    }

    /// Traces from `seed` in one sense; the seed itself is not included.
    void trace(glm::vec2 seed, float sense, int line, int first_index, int step_sign, Line& out) {
        glm::vec2 p = seed, previous = direction_at(seed) * sense;
        const int max_steps = 4 * (m_field.width() + m_field.height());
        for (int i = 1; i < max_steps; ++i) {
            glm::vec2 d = direction_at(p);
            if (glm::dot(d, previous) < 0)
                d = -d;
            // Midpoint step keeps curved lines from drifting outwards.
            glm::vec2 dm = direction_at(p + 0.5f * kStep * d);
            if (glm::dot(dm, d) < 0)
                dm = -dm;
            const glm::vec2 next = p + kStep * dm;
            if (!inside(next) || crowded(next, 0.5f * m_spacing, line, first_index + step_sign * i))
                return;
            out.push_back(next);
            p = next;
            previous = dm;
        }
    }

    /// Traces the whole line through `seed`, registers its points and draws it.
    bool add_line(glm::vec2 seed, Line& line) {
        const int id = m_lines;
        line.clear();
        Line forward, backward;
        trace(seed, 1.0f, id, 0, 1, forward);
        trace(seed, -1.0f, id, 0, -1, backward);
        if (forward.size() + backward.size() < 2)
            return false;
        line.assign(backward.rbegin(), backward.rend());
        line.push_back(seed);
        line.insert(line.end(), forward.begin(), forward.end());
        const int offset = -int(backward.size());
        for (std::size_t i = 0; i < line.size(); ++i)
            cell_of(line[i]).push_back({line[i], id, offset + int(i)});
        ++m_lines;
        draw(line);
        return true;
    }

    void trace_all(std::uint64_t seed) {
        SplitMix64 random(seed ^ 0x6a09e667f3bcc908ull);
        std::vector<Line> queue;
        Line line;
        auto try_seed = [&](glm::vec2 s) {
            if (inside(s) && !crowded(s, m_spacing * 0.99f, -1, 0) && add_line(s, line))
                queue.push_back(line);
        };
        // Seeds at one spacing either side of every line already drawn, then on a grid for the
        // regions those never reach.
        auto grow = [&] {
            while (!queue.empty()) {
                const Line current = std::move(queue.back());
                queue.pop_back();
                const int every = std::max(1, int(m_spacing / (2.0f * kStep)));
                for (std::size_t i = 0; i + 1 < current.size(); i += std::size_t(every)) {
                    const glm::vec2 t = glm::normalize(current[i + 1] - current[i]);
                    const glm::vec2 n{-t.y, t.x};
                    try_seed(current[i] + m_spacing * n);
                    try_seed(current[i] - m_spacing * n);
                }
            }
        };
        const glm::vec2 start{float(m_field.width()) * float(random.uniform(0.3, 0.7)),
                              float(m_field.height()) * float(random.uniform(0.3, 0.7))};
        try_seed(start);
        grow();
        for (int cy = 0; cy < m_rows; ++cy)
            for (int cx = 0; cx < m_cols; ++cx) {
                try_seed({(float(cx) + 0.5f) * m_spacing, (float(cy) + 0.5f) * m_spacing});
                grow();
            }
    }

    /// Draws the polyline with the maximum of its segments' box-filtered coverages.
    void draw(const Line& line) {
        for (std::size_t i = 0; i + 1 < line.size(); ++i) {
            const glm::vec2 a = line[i], b = line[i + 1];
            const glm::vec2 mid = 0.5f * (a + b);
            const float dark = m_darkness.at(std::clamp(int(mid.x), 0, m_darkness.width() - 1),
                                             std::clamp(int(mid.y), 0, m_darkness.height() - 1));
            const float w = std::min(2.0f * m_thickness * dark, m_spacing);
            if (w <= 0.0f)
                continue;
            const float reach = 0.5f * w + 1.0f;
            const int x0 = std::max(0, int(std::floor(std::min(a.x, b.x) - reach)));
            const int x1 =
                std::min(m_coverage.width() - 1, int(std::ceil(std::max(a.x, b.x) + reach)));
            const int y0 = std::max(0, int(std::floor(std::min(a.y, b.y) - reach)));
            const int y1 =
                std::min(m_coverage.height() - 1, int(std::ceil(std::max(a.y, b.y) + reach)));
            const glm::vec2 ab = b - a;
            const float len2 = std::max(glm::dot(ab, ab), 1e-12f);
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x) {
                    const glm::vec2 p{float(x) + 0.5f, float(y) + 0.5f};
                    const float t = std::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f);
                    const float d = glm::length(p - (a + t * ab));
                    float& c = m_coverage.at(x, y);
                    c = std::max(c, line_overlap(d, w));
                }
        }
    }

    static constexpr float kStep = 1.0f;
    const Plane<glm::vec2>& m_field;
    const Plane<float>& m_darkness;
    float m_spacing, m_thickness;
    int m_cols, m_rows;
    std::vector<std::vector<Point>> m_cells;
    int m_lines = 0;
    Plane<float> m_coverage;
};

class HatchingEffect final : public paint::ColourSource {
public:
    HatchingEffect(Response response, std::optional<Plane<float>> darkness,
                   std::optional<Plane<float>> coverage, Rgb colour, glm::vec2 normal,
                   float spacing, float thickness, float strength)
        : m_response(response), m_darkness(std::move(darkness)), m_coverage(std::move(coverage)),
          m_colour(colour), m_normal(normal), m_spacing(spacing), m_thickness(thickness),
          m_strength(strength) {
        // The spacing response reads its level per pixel rather than taking logarithms there.
        if (m_response == Response::Spacing) {
            m_white = Plane<float>(m_darkness->width(), m_darkness->height());
            float* white = m_white->data();
            for (float& d : m_darkness->pixels())
                spacing_level(d, d, *white++);
        }
    }

    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        const int n = x1 - x0;
        const float strength = m_strength;
        if (m_coverage) {
            const float* c = m_coverage->row(y).data() + x0;
            for (int i = 0; i < n; ++i)
                out[i] = {m_colour.r, m_colour.g, m_colour.b, strength * c[i]};
            return;
        }
        const float nx = m_normal.x / m_spacing, ny = m_normal.y / m_spacing;
        // Phase 0 at pixel centres' integer coordinates: axis-aligned lines sit on pixel rows.
        const float row_phase = float(y) * ny;
        const float spacing = m_spacing, thickness = m_thickness;
        switch (m_response) {
        case Response::None:
            for (int i = 0; i < n; ++i) {
                const float u = float(x0 + i) * nx + row_phase;
                out[i] = {m_colour.r, m_colour.g, m_colour.b,
                          strength * lines_coverage(u, spacing, thickness)};
            }
            break;
        case Response::Weight: {
            const float* dark = m_darkness->row(y).data() + x0;
            for (int i = 0; i < n; ++i) {
                const float u = float(x0 + i) * nx + row_phase;
                const float w = std::min(2.0f * thickness * dark[i], spacing);
                out[i] = {m_colour.r, m_colour.g, m_colour.b,
                          strength * lines_coverage(u, spacing, w)};
            }
            break;
        }
        case Response::Direction: // drawn from m_coverage above
            break;
        case Response::Spacing: {
            const float* level = m_darkness->row(y).data() + x0;
            const float* white = m_white->row(y).data() + x0;
            for (int i = 0; i < n; ++i) {
                const float u = float(x0 + i) * nx + row_phase;
                out[i] = {m_colour.r, m_colour.g, m_colour.b,
                          strength * spacing_coverage(u, level[i], white[i], spacing, thickness)};
            }
            break;
        }
        }
    }

    /// The spacing response's level for a darkness: log2 of the lines per `spacing` (0 at
    /// mid-grey, 1 at black), and how much of the coarsest lines shows below its range.
    static void spacing_level(float dark, float& level, float& white) noexcept {
        level = std::clamp(std::log2(std::max(2.0f * dark, 1e-6f)), kCoarsest, kFinest - 1e-4f);
        white = std::clamp(2.0f * dark / std::exp2(kCoarsest), 0.0f, 1.0f);
    }

    /// Lines at `spacing` for mid-grey, twice as close per doubling of the darkness: the finer
    /// set's lines (between the coarser set's) fade in, so lines never move as the tone changes.
    static float spacing_coverage(float u, float level, float white, float spacing,
                                  float w) noexcept {
        const float k = std::floor(level), fade = level - k;
        // 2^k from the exponent bits: k is a small integer, and this keeps the loop vectorised.
        const float scale = std::bit_cast<float>((std::int32_t(k) + 127) << 23);
        const float uc = u * scale, sc = spacing / scale;
        const float coarse = lines_coverage(uc, sc, std::min(w, sc));
        const float fine = lines_coverage(uc + 0.5f, sc, std::min(w, 0.5f * sc));
        return white * std::max(coarse, fade * fine);
    }

private:
    static constexpr float kCoarsest = -3.0f; ///< in light tones, 8 × `spacing` apart
    static constexpr float kFinest = 1.0f;    ///< at black, `spacing` / 2 apart

    Response m_response;
    std::optional<Plane<float>> m_darkness; ///< the spacing response: its level instead
    std::optional<Plane<float>> m_white;    ///< the spacing response's fade towards white
    std::optional<Plane<float>> m_coverage; ///< the direction response's streamlines
    Rgb m_colour;
    glm::vec2 m_normal;
    float m_spacing, m_thickness, m_strength;
};

std::unique_ptr<paint::ColourSource> make(const EffectContext& context,
                                          const EffectParams& params) {
    const Response response = parse_response(params.text("response"));
    const double angle = params.number("angle");
    const float spacing = float(params.number("spacing"));
    const float thickness = float(params.number("thickness"));
    const glm::vec2 along = direction_of(angle);
    const glm::vec2 normal{-along.y, along.x};
    std::optional<Plane<float>> darkness, coverage;
    if (response != Response::None) {
        const bool canvas = params.text("tone_from") == "canvas";
        Plane<float> tone =
            tone_plane(canvas ? context.canvas : context.input.colour, context.threads);
        for (float& t : tone.pixels())
            t = 1.0f - t;
        darkness = std::move(tone);
    }
    if (response == Response::Direction) {
        const double to_gradient = params.number("to_gradient");
        // The tone's gradient axis turned by `to_gradient` gives the lines; where the tone is
        // flat the lines keep `angle`, so the gradient that would give them is the fallback.
        const glm::vec2 fallback = rotate_on_screen(along, -to_gradient);
        // Gradient of the lightness: the darkness's gradient has the same axis.
        Plane<glm::vec2> field = tone_gradient_axis(*darkness, float(params.number("smoothing")),
                                                    fallback, context.threads);
        for (glm::vec2& v : field.pixels())
            v = rotate_on_screen(v, to_gradient);
        coverage =
            StreamlineHatch(field, *darkness, spacing, thickness, context.seed).take_coverage();
    }
    return std::make_unique<HatchingEffect>(response, std::move(darkness), std::move(coverage),
                                            context.colour, normal, spacing, thickness,
                                            float(params.number("strength")));
}

} // namespace

const EffectInfo& hatching_effect() {
    static const EffectInfo info{
        .name = "hatching",
        .label = "Hatching",
        .category = "Hatching and marks",
        .help = "Parallel lines of the current colour laid over the picture that respond to its "
                "tone: thicker where darker (weight), closer where darker (spacing), or turned "
                "to the gradient of the light and thicker where darker (direction).",
        .params = {{.key = "angle",
                    .label = "Angle",
                    .min = -360,
                    .max = 360,
                    .ui_min = -90,
                    .ui_max = 90,
                    .unit = "deg",
                    .default_value = 45.0,
                    .help = "direction of the lines, counter-clockwise from horizontal; with the "
                            "direction response, where the tone is flat"},
                   {.key = "thickness",
                    .label = "Thickness",
                    .min = 0.05,
                    .max = 100,
                    .ui_min = 0.25,
                    .ui_max = 10,
                    .unit = "px",
                    .default_value = 1.5,
                    .help = "line width; with the weight and direction responses, the width at "
                            "mid-grey (twice it at black, none at white)",
                    .logarithmic = true},
                   {.key = "spacing",
                    .label = "Spacing",
                    .min = 1,
                    .max = 500,
                    .ui_min = 2,
                    .ui_max = 60,
                    .unit = "px",
                    .default_value = 6.0,
                    .help = "distance between line centres; with the spacing response, the "
                            "distance at mid-grey (half at black)",
                    .logarithmic = true},
                   {.key = "response",
                    .label = "Response",
                    .type = ParamType::Choice,
                    .default_value = std::string("weight"),
                    .help = "how the lines follow the tone: not at all, by their weight, by "
                            "their spacing, or by their direction (and weight)",
                    .choices = {"none", "weight", "spacing", "direction"}},
                   picture_choice_param("tone_from", "Tone from",
                                        "the tone the lines follow: the input rendering, or the "
                                        "canvas as painted so far"),
                   {.key = "to_gradient",
                    .label = "Angle to gradient",
                    .min = 0,
                    .max = 90,
                    .ui_min = 0,
                    .ui_max = 90,
                    .unit = "deg",
                    .default_value = 45.0,
                    .help = "direction response: the lines' angle to the direction in which the "
                            "light changes fastest"},
                   {.key = "smoothing",
                    .label = "Smoothing",
                    .min = 0,
                    .max = 100,
                    .ui_min = 0,
                    .ui_max = 20,
                    .unit = "px",
                    .default_value = 6.0,
                    .help = "direction response: how far the tone's gradient is smoothed, so the "
                            "lines bend gently"},
                   strength_param(1.0, "ink coverage of a solid line")},
        .create = make,
        .example = {"--set", "response=direction", "--set", "spacing=5", "--set", "thickness=1.1",
                    "--set", "smoothing=12", "--colour", "0.02,0.02,0.03"},
    };
    return info;
}

} // namespace capriccio::effects
