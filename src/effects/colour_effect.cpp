// Colour and pick-up: the current colour, the picture's own colour under the brush, or a blend.
#include "effect_support.h"

#include <algorithm>
#include <optional>

namespace capriccio::effects {
namespace {

class ColourEffect final : public paint::ColourSource {
public:
    /// Reads `image`, or a copy of it when `copy` (the canvas changes while it is painted).
    ColourEffect(const Plane<Rgba>& image, bool copy, Rgb colour, float pick_up)
        : m_colour(colour), m_pick_up(pick_up) {
        if (copy)
            m_copy = image;
        m_image = copy ? &*m_copy : &image;
    }
    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        if (m_pick_up == 0.0f) { // the plain current colour: the common case, at memset speed
            std::fill(out, out + (x1 - x0), Rgba{m_colour.r, m_colour.g, m_colour.b, 1.0f});
            return;
        }
        const Rgba* row = m_image->row(y).data() + x0;
        for (int i = 0; i < x1 - x0; ++i) {
            const Rgb c = lerp(m_colour, straight(row[i]), m_pick_up);
            out[i] = {c.r, c.g, c.b, 1.0f};
        }
    }

private:
    std::optional<Plane<Rgba>> m_copy;
    const Plane<Rgba>* m_image = nullptr;
    Rgb m_colour;
    float m_pick_up;
};

std::unique_ptr<paint::ColourSource> make(const EffectContext& context,
                                          const EffectParams& params) {
    const bool canvas = params.text("from") == "canvas";
    return std::make_unique<ColourEffect>(canvas ? context.canvas : context.input.colour, canvas,
                                          context.colour, float(params.number("pick_up")));
}

} // namespace

const EffectInfo& colour_effect() {
    static const EffectInfo info{
        .name = "colour",
        .label = "Colour",
        .category = "Colour",
        .help = "The current colour, or the picture's own colour picked up under the brush, "
                "or a blend of the two.",
        .params = {{.key = "pick_up",
                    .label = "Pick-up",
                    .min = 0,
                    .max = 1,
                    .ui_min = 0,
                    .ui_max = 1,
                    .default_value = 0.0,
                    .help = "0 paints the current colour, 1 the picture's own colour"},
                   picture_choice_param("from", "Pick up from",
                                        "the input rendering, or the canvas as painted so far")},
        .create = make,
        .example = {"--set", "pick_up=0.5", "--colour", "0.8,0.3,0.08", "--lock", "material",
                    "--at", "320,390"},
    };
    return info;
}

} // namespace capriccio::effects
