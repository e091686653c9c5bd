// Sharpen: an unsharp mask of the canvas as it was when the operation started.
#include "effect_support.h"
#include "gaussian_blur.h"

#include "capriccio/core/parallel_for.h"

namespace capriccio::effects {
namespace {

std::unique_ptr<paint::ColourSource> make(const EffectContext& context,
                                          const EffectParams& params) {
    const float amount = float(params.number("amount"));
    const Plane<Rgba>& canvas = context.canvas;
    Plane<Rgba> blurred = canvas;
    if (amount > 0.0f)
        gaussian_blur(blurred, params.number("sigma"), context.threads);
    Plane<Rgba> out(canvas.width(), canvas.height());
    parallel_for(
        0, canvas.height(),
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                const Rgba* c = canvas.row(y).data();
                const Rgba* b = blurred.row(y).data();
                Rgba* o = out.row(y).data();
                for (int x = 0; x < canvas.width(); ++x) {
                    // The detail c − blur(c) added `amount` times, never below black.
                    const Rgb s = straight(c[x]), bs = straight(b[x]);
                    o[x] = {std::max(0.0f, s.r + amount * (s.r - bs.r)),
                            std::max(0.0f, s.g + amount * (s.g - bs.g)),
                            std::max(0.0f, s.b + amount * (s.b - bs.b)),
                            amount > 0.0f ? std::clamp(c[x].a, 0.0f, 1.0f) : 0.0f};
                }
            }
        },
        context.threads, 8);
    return std::make_unique<OwnedImageColour>(std::move(out));
}

} // namespace

const EffectInfo& sharpen_effect() {
    static const EffectInfo info{
        .name = "sharpen",
        .label = "Sharpen",
        .category = "Blur",
        .help = "Sharpens the painting with an unsharp mask: adds back the detail that a blur "
                "of the given size would remove.",
        .params = {{.key = "amount",
                    .label = "Amount",
                    .min = 0,
                    .max = 10,
                    .ui_min = 0,
                    .ui_max = 3,
                    .default_value = 1.0,
                    .help = "how many times the detail is added; 0 changes nothing"},
                   {.key = "sigma",
                    .label = "Radius",
                    .min = 0.1,
                    .max = 64,
                    .ui_min = 0.5,
                    .ui_max = 8,
                    .unit = "px",
                    .default_value = 1.5,
                    .help = "the size of the detail: the unsharp mask's Gaussian sigma",
                    .logarithmic = true}},
        .create = make,
        .example = {"--set", "amount=1.5", "--set", "sigma=2"},
    };
    return info;
}

} // namespace capriccio::effects
