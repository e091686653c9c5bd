// Automatic marks: short strokes scattered over the picture, each taking its colour from the
// picture at its middle and kept to the plane or material there (Piranesi Fig 20, the charcoal
// rendering; 1995 Fig 8, the master plan's structured noise).
#include <optional>

#include "capriccio/core/error.h"
#include "capriccio/geometry/geometry.h"
#include "effect_support.h"
#include "marks.h"

namespace capriccio::effects {
namespace {

/// The precomputed mark layer scaled by the strength; rows are copied out.
class MarksEffect final : public paint::ColourSource {
public:
    MarksEffect(Plane<Rgba> layer, float strength) : m_layer(std::move(layer)) {
        for (Rgba& p : m_layer.pixels())
            p.a *= strength;
    }
    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        const Rgba* row = m_layer.row(y).data();
        std::copy(row + x0, row + x1, out);
    }

private:
    Plane<Rgba> m_layer;
};

std::unique_ptr<paint::ColourSource> make(const EffectContext& context,
                                          const EffectParams& params) {
    const MarkStyle style{.length = float(params.number("length")),
                          .direction = float(params.number("direction")),
                          .spread = float(params.number("spread")),
                          .straightness = float(params.number("straightness")),
                          .width = float(params.number("width")),
                          .grain = float(params.number("grain")),
                          .density = float(params.number("density"))};
    const int w = context.input.width(), h = context.input.height();
    std::vector<Mark> marks = scatter_marks(w, h, style, context.seed);

    // Picked up at the middle (from the canvas before any mark is painted), blended with the
    // current colour, and lighter or darker by the mark's share of the variation.
    const Plane<Rgba>& image =
        params.text("colour_from") == "canvas" ? context.canvas : context.input.colour;
    const float pick_up = float(params.number("pick_up"));
    const float variation = float(params.number("variation"));
    for (Mark& m : marks) {
        const Rgb picked = straight(image.at(mark_pixel_x(m, w), mark_pixel_y(m, h)));
        const Rgb c = pick_up >= 1.0f ? picked : lerp(context.colour, picked, pick_up);
        const float shade = std::max(0.0f, 1.0f + variation * m.shade);
        m.colour = {c.r * shade, c.g * shade, c.b * shade};
    }

    std::optional<Plane<std::uint32_t>> plane_ids;
    const Plane<std::uint32_t>* clip = nullptr;
    if (params.text("clip") == "precise") {
        if (params.text("clip_by") == "material") {
            clip = &context.material;
        } else {
            if (!context.geometry)
                throw ParameterError("effect 'marks': 'clip_by' plane needs the geometry");
            plane_ids = plane_clip_ids(*context.geometry, context.material);
            clip = &*plane_ids;
        }
    }
    return std::make_unique<MarksEffect>(render_marks(marks, style, w, h, clip, context.threads),
                                         float(params.number("strength")));
}

} // namespace

const EffectInfo& marks_effect() {
    static const EffectInfo info{
        .name = "marks",
        .label = "Marks",
        .category = "Hatching and marks",
        .help = "Short strokes scattered over the picture, each of the picture's colour at its "
                "middle and kept to the plane or material there: a charcoal or pastel "
                "rendering, or structured noise that leaves the details to the imagination.",
        .params = {{.key = "length",
                    .label = "Length",
                    .min = 1,
                    .max = 128,
                    .ui_min = 2,
                    .ui_max = 60,
                    .unit = "px",
                    .default_value = 14.0,
                    .help = "length of each mark, end to end",
                    .logarithmic = true},
                   {.key = "direction",
                    .label = "Direction",
                    .min = -360,
                    .max = 360,
                    .ui_min = -90,
                    .ui_max = 90,
                    .unit = "deg",
                    .default_value = 80.0,
                    .help = "direction of the marks, counter-clockwise from horizontal"},
                   {.key = "spread",
                    .label = "Spread",
                    .min = 0,
                    .max = 90,
                    .ui_min = 0,
                    .ui_max = 90,
                    .unit = "deg",
                    .default_value = 12.0,
                    .help = "each mark turns at random by up to this much from the direction"},
                   {.key = "straightness",
                    .label = "Straightness",
                    .min = 0,
                    .max = 1,
                    .ui_min = 0,
                    .ui_max = 1,
                    .default_value = 0.75,
                    .help = "1 draws straight marks; less lets them wobble and curve"},
                   {.key = "width",
                    .label = "Width",
                    .min = 0.2,
                    .max = 32,
                    .ui_min = 0.5,
                    .ui_max = 10,
                    .unit = "px",
                    .default_value = 1.8,
                    .help = "width of each mark",
                    .logarithmic = true},
                   {.key = "grain",
                    .label = "Graininess",
                    .min = 0,
                    .max = 1,
                    .ui_min = 0,
                    .ui_max = 1,
                    .default_value = 0.35,
                    .help = "0 draws solid marks; more breaks them up along their length, as "
                            "charcoal on rough paper"},
                   {.key = "density",
                    .label = "Density",
                    .min = 0,
                    .max = 200,
                    .ui_min = 0,
                    .ui_max = 60,
                    .unit = "per 1000 px²",
                    .default_value = 12.0,
                    .help = "marks per 1000 square pixels"},
                   {.key = "pick_up",
                    .label = "Pick-up",
                    .min = 0,
                    .max = 1,
                    .ui_min = 0,
                    .ui_max = 1,
                    .default_value = 1.0,
                    .help = "1 gives each mark the picture's colour at its middle, 0 the "
                            "current colour, between a blend"},
                   picture_choice_param("colour_from", "Pick up from",
                                        "where marks pick up their colour: the input rendering, "
                                        "or the canvas as painted so far"),
                   {.key = "variation",
                    .label = "Variation",
                    .min = 0,
                    .max = 1,
                    .ui_min = 0,
                    .ui_max = 0.5,
                    .default_value = 0.15,
                    .help = "each mark is lighter or darker at random by up to this fraction, "
                            "so marks show on flat colour"},
                   {.key = "clip",
                    .label = "Clip",
                    .type = ParamType::Choice,
                    .default_value = std::string("precise"),
                    .help = "precise marks stop at the edge of the region under their middle; "
                            "loose marks run across it",
                    .choices = {"precise", "loose"}},
                   {.key = "clip_by",
                    .label = "Clip by",
                    .type = ParamType::Choice,
                    .default_value = std::string("plane"),
                    .help = "the region precise marks keep to: the plane (its material where "
                            "there is no plane), or the material",
                    .choices = {"plane", "material"}},
                   strength_param(1.0, "how much a solid mark covers")},
        .create = make,
        .needs_geometry = true,
        .example = {"--set", "density=30", "--set", "length=18", "--set", "width=2.2", "--set",
                    "grain=0.4", "--set", "variation=0.25"},
    };
    return info;
}

} // namespace capriccio::effects
