// Every paint mode moves each pixel towards its target by the effect, as PaintMode states:
// out = U·(1 − k) + B(U, C)·k, k = t·C.a (t for erase and restore), through a fill and through
// the centre of a dab (in whichever of the kernels' copies this processor runs).
#include "capriccio/paint/canvas_surface.h"
#include "capriccio/samples/sample_scenes.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <gtest/gtest.h>

using namespace capriccio;
using namespace capriccio::paint;

namespace {

/// The mode's target for canvas pixel u, paint c and input pixel in, written from PaintMode's
/// documentation rather than from the kernel.
Rgba expected_target(PaintMode mode, Rgba u, Rgba c, Rgba in) {
    const float l = 0.2126f * u.r + 0.7152f * u.g + 0.0722f * u.b;
    switch (mode) {
    case PaintMode::Gouache:
        return {c.r, c.g, c.b, 1};
    case PaintMode::Ink:
        return {c.r * l, c.g * l, c.b * l, u.a};
    case PaintMode::Lighten:
        return {std::max(u.r, c.r), std::max(u.g, c.g), std::max(u.b, c.b), u.a};
    case PaintMode::Darken:
        return {std::min(u.r, c.r), std::min(u.g, c.g), std::min(u.b, c.b), u.a};
    case PaintMode::Multiply:
        return {u.r * c.r, u.g * c.g, u.b * c.b, u.a};
    case PaintMode::Screen:
        return {u.r + c.r - u.r * c.r, u.g + c.g - u.g * c.g, u.b + c.b - u.b * c.b, u.a};
    case PaintMode::Erase:
        return in;
    case PaintMode::Restore:
        return c;
    }
    return {};
}

Rgba expected(PaintMode mode, Rgba u, Rgba c, Rgba in, float t) {
    const bool replace = mode == PaintMode::Erase || mode == PaintMode::Restore;
    const float k = replace ? t : t * c.a;
    const Rgba b = expected_target(mode, u, c, in);
    return {u.r * (1 - k) + b.r * k, u.g * (1 - k) + b.g * k, u.b * (1 - k) + b.b * k,
            u.a * (1 - k) + b.a * k};
}

float difference(Rgba a, Rgba b) {
    return std::max(
        {std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b), std::abs(a.a - b.a)});
}

/// A canvas of varied colours (so that lighten and darken go both ways), unlike the input.
Plane<Rgba> varied_canvas(int w, int h) {
    Plane<Rgba> p(w, h, Rgba{});
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            p.at(x, y) = {float((x * 7 + y * 3) % 11) / 10.0f, float((x * 5 + y) % 13) / 12.0f,
                          float((x + y * 11) % 7) / 6.0f, 1.0f};
    return p;
}

constexpr std::array kModes = {PaintMode::Gouache, PaintMode::Ink,      PaintMode::Lighten,
                               PaintMode::Darken,  PaintMode::Multiply, PaintMode::Screen,
                               PaintMode::Erase,   PaintMode::Restore};

} // namespace

TEST(PaintModes, AFillMovesEveryPixelTowardsTheModesTarget) {
    const EPix e = render_sample_scene("boxes", {.width = 97, .height = 61});
    const LockSources sources = LockSources::from(e);
    const Rgba paint{0.9f, 0.35f, 0.15f, 0.8f};
    const FlatColour flat(paint);
    const Plane<Rgba> checkpoint = varied_canvas(e.width(), e.height());
    const ImageColour restore_from(checkpoint);
    const float opacity = 0.6f;
    for (PaintMode mode : kModes) {
        Plane<Rgba> canvas = varied_canvas(e.width(), e.height());
        // The checkpoint differs from the canvas: shift it by a row.
        for (int y = 0; y < e.height(); ++y)
            for (int x = 0; x < e.width(); ++x)
                canvas.at(x, y) = checkpoint.at(x, (y + 1) % e.height());
        const Plane<Rgba> before = canvas;
        Plane<float> alpha(e.width(), e.height(), 0.0f);
        const ColourSource& source =
            mode == PaintMode::Restore ? static_cast<const ColourSource&>(restore_from) : flat;
        CanvasSurface surface(e, sources, canvas, alpha, source, {.mode = mode}, nullptr);
        surface.fill(0, 0, opacity, 1);
        float worst = 0;
        for (int y = 0; y < e.height(); ++y)
            for (int x = 0; x < e.width(); ++x) {
                const Rgba c = mode == PaintMode::Restore ? checkpoint.at(x, y) : paint;
                worst = std::max(worst,
                                 difference(canvas.at(x, y), expected(mode, before.at(x, y), c,
                                                                      e.colour.at(x, y), opacity)));
            }
        EXPECT_LE(worst, 1e-6f) << paint_mode_name(mode);
        EXPECT_FALSE(canvas == before) << paint_mode_name(mode);
    }
}

TEST(PaintModes, TheCentreOfAHardDabGetsTheModesTargetAtTheDabsOpacity) {
    const EPix e = render_sample_scene("boxes", {.width = 120, .height = 90});
    const LockSources sources = LockSources::from(e);
    const Rgba paint{0.2f, 0.7f, 0.45f, 0.9f};
    const FlatColour flat(paint);
    const float opacity = 0.55f;
    for (PaintMode mode : kModes) {
        if (mode == PaintMode::Restore)
            continue; // its source is an image: the fill test covers it
        Plane<Rgba> canvas = varied_canvas(e.width(), e.height());
        const Plane<Rgba> before = canvas;
        Plane<float> alpha(e.width(), e.height(), 0.0f);
        CanvasSurface surface(e, sources, canvas, alpha, flat, {.mode = mode}, nullptr);
        surface.begin_stroke(60, 45);
        // Flow 1 and coverage 1 inside the hard disc: each pixel there receives the opacity.
        surface.draw_dab(
            {.x = 60, .y = 45, .radius = 20, .opacity = opacity, .flow = 1, .hardness = 1});
        float worst = 0;
        int checked = 0;
        for (int y = 45 - 15; y < 45 + 15; ++y)
            for (int x = 60 - 15; x < 60 + 15; ++x) {
                if (std::hypot(x + 0.5 - 60, y + 0.5 - 45) > 15)
                    continue;
                worst = std::max(worst,
                                 difference(canvas.at(x, y), expected(mode, before.at(x, y), paint,
                                                                      e.colour.at(x, y), opacity)));
                ++checked;
            }
        EXPECT_GT(checked, 600);
        EXPECT_LE(worst, 1e-6f) << paint_mode_name(mode);
        // Outside the disc nothing changes: on its middle row the span is widened to groups
        // of 16 pixels (x 32 to 96), whose pixels beyond the rim get coverage 0.
        for (int x : {0, 32, 36, 84, 90, 95, 119})
            EXPECT_TRUE(canvas.at(x, 45) == before.at(x, 45)) << paint_mode_name(mode) << " " << x;
    }
}
