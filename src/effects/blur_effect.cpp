// Blur of the canvas: uniform, growing with distance, or a depth of field around a focal
// distance. The colour is the canvas as it was when the operation started, blurred.
#include "effect_support.h"
#include "gaussian_blur.h"

#include <cmath>
#include <string>

#include "capriccio/core/parallel_for.h"

namespace capriccio::effects {
namespace {

/// The blurred canvas as straight colour; `a` is its coverage, 0 where the pixel is not blurred
/// (so those pixels keep their bytes).
Plane<Rgba> as_source(const Plane<Rgba>& blurred, const Plane<float>* sigma, int threads) {
    Plane<Rgba> out(blurred.width(), blurred.height());
    parallel_for(
        0, blurred.height(),
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                const Rgba* in = blurred.row(y).data();
                const float* s = sigma ? sigma->row(y).data() : nullptr;
                Rgba* o = out.row(y).data();
                for (int x = 0; x < blurred.width(); ++x) {
                    const Rgb c = straight(in[x]);
                    const bool blurred_here = !s || s[x] > 0.0f;
                    o[x] = {c.r, c.g, c.b, blurred_here ? std::clamp(in[x].a, 0.0f, 1.0f) : 0.0f};
                }
            }
        },
        threads, 8);
    return out;
}

/// Per-pixel sigma in pixels for the depth-dependent kinds.
Plane<float> depth_sigma(const Plane<float>& depth, const std::string& kind, double sigma,
                         double start, double length, double focus) {
    Plane<float> s(depth.width(), depth.height());
    const auto* d = depth.data();
    auto* o = s.data();
    const bool distance = kind == "distance"; // compared once, not per pixel
    for (std::size_t i = 0; i < depth.size(); ++i) {
        const double z = std::isfinite(d[i]) && d[i] > 0 ? double(d[i]) : INFINITY;
        double t;
        if (distance)
            t = std::isinf(z) ? 1.0 : std::clamp((z - start) / length, 0.0, 1.0);
        else // focus: the circle of confusion of a thin lens, sigma at infinity
            t = std::isinf(z) ? 1.0 : std::abs(z - focus) / z;
        o[i] = float(sigma * t);
    }
    return s;
}

std::unique_ptr<paint::ColourSource> make(const EffectContext& context,
                                          const EffectParams& params) {
    const std::string& kind = params.text("kind");
    const double sigma = params.number("sigma");
    Plane<Rgba> canvas = context.canvas; // the canvas changes while it is painted
    if (kind == "uniform") {
        if (!(sigma > 0.0)) { // nothing to blur: every a = 0
            const Plane<float> none(canvas.width(), canvas.height(), 0.0f);
            return std::make_unique<OwnedImageColour>(as_source(canvas, &none, context.threads));
        }
        gaussian_blur(canvas, sigma, context.threads);
        return std::make_unique<OwnedImageColour>(as_source(canvas, nullptr, context.threads));
    }
    const Plane<float> s = depth_sigma(context.depth, kind, sigma, params.number("start"),
                                       params.number("length"), params.number("focus"));
    return std::make_unique<OwnedImageColour>(
        as_source(variable_blur(canvas, s, context.threads), &s, context.threads));
}

} // namespace

const EffectInfo& blur_effect() {
    static const EffectInfo info{
        .name = "blur",
        .label = "Blur",
        .category = "Blur",
        .help = "Blurs the painting: evenly, more with distance (aerial softening), or as a "
                "camera's depth of field around a focal distance.",
        .params = {{.key = "kind",
                    .label = "Kind",
                    .type = ParamType::Choice,
                    .default_value = std::string("uniform"),
                    .help = "uniform; distance: grows beyond `start` over `length`; focus: "
                            "depth of field around `focus`",
                    .choices = {"uniform", "distance", "focus"}},
                   {.key = "sigma",
                    .label = "Blur",
                    .min = 0,
                    .max = 256,
                    .ui_min = 0,
                    .ui_max = 32,
                    .unit = "px",
                    .default_value = 3.0,
                    .help = "the Gaussian's standard deviation; for distance the most blur, for "
                            "focus the blur at infinity (the aperture)"},
                   {.key = "start",
                    .label = "Start",
                    .min = 0,
                    .max = 1e7,
                    .ui_min = 0,
                    .ui_max = 200,
                    .unit = "scene",
                    .default_value = 20.0,
                    .help = "distance: nearer than this stays sharp"},
                   {.key = "length",
                    .label = "Length",
                    .min = 1e-6,
                    .max = 1e7,
                    .ui_min = 1,
                    .ui_max = 500,
                    .unit = "scene",
                    .default_value = 100.0,
                    .help = "distance: how far beyond the start the blur reaches its full sigma",
                    .logarithmic = true},
                   {.key = "focus",
                    .label = "Focal distance",
                    .min = 1e-6,
                    .max = 1e7,
                    .ui_min = 1,
                    .ui_max = 500,
                    .unit = "scene",
                    .default_value = 30.0,
                    .help = "focus: the distance in focus",
                    .logarithmic = true}},
        .create = make,
        .example = {"--set", "kind=focus", "--set", "focus=30", "--set", "sigma=6"},
    };
    return info;
}

} // namespace capriccio::effects
