#include "capriccio/paint/paint_mode.h"

#include <algorithm>

#include "core/simd_clones.h"

namespace capriccio::paint {

std::string_view paint_mode_name(PaintMode mode) noexcept {
    switch (mode) {
    case PaintMode::Gouache:
        return "gouache";
    case PaintMode::Ink:
        return "ink";
    case PaintMode::Lighten:
        return "lighten";
    case PaintMode::Darken:
        return "darken";
    case PaintMode::Multiply:
        return "multiply";
    case PaintMode::Screen:
        return "screen";
    case PaintMode::Erase:
        return "erase";
    case PaintMode::Restore:
        return "restore";
    }
    return "unknown";
}

std::optional<PaintMode> parse_paint_mode(std::string_view name) noexcept {
    for (int m = 0; m <= int(PaintMode::Restore); ++m)
        if (paint_mode_name(PaintMode(m)) == name)
            return PaintMode(m);
    return std::nullopt;
}

namespace {

/// The mode's target B(U, C) for one pixel, channels in u[0..4), c[0..4), b[0..4).
template <PaintMode M>
inline void target(const float* u, const float* c, float* b) noexcept {
    if constexpr (M == PaintMode::Gouache) {
        b[0] = c[0];
        b[1] = c[1];
        b[2] = c[2];
        b[3] = 1.0f;
    } else if constexpr (M == PaintMode::Ink) {
        const float l = 0.2126f * u[0] + 0.7152f * u[1] + 0.0722f * u[2];
        b[0] = c[0] * l;
        b[1] = c[1] * l;
        b[2] = c[2] * l;
        b[3] = u[3];
    } else if constexpr (M == PaintMode::Lighten) {
        for (int k = 0; k < 3; ++k)
            b[k] = std::max(u[k], c[k]);
        b[3] = u[3];
    } else if constexpr (M == PaintMode::Darken) {
        for (int k = 0; k < 3; ++k)
            b[k] = std::min(u[k], c[k]);
        b[3] = u[3];
    } else if constexpr (M == PaintMode::Multiply) {
        for (int k = 0; k < 3; ++k)
            b[k] = u[k] * c[k];
        b[3] = u[3];
    } else if constexpr (M == PaintMode::Screen) {
        for (int k = 0; k < 3; ++k)
            b[k] = u[k] + c[k] - u[k] * c[k];
        b[3] = u[3];
    } else {
        for (int k = 0; k < 4; ++k) // Erase and Restore: the source pixel as it is
            b[k] = c[k];
    }
}

/// The row as a plain float array of 4·n channels: one weight per pixel broadcast over its four
/// channels, no branches, no struct copies, so the loop vectorises.
template <PaintMode M>
void composite(Rgba* canvas_px, const Rgba* colour_px, const float* __restrict effect,
               int n) noexcept {
    static_assert(sizeof(Rgba) == 4 * sizeof(float));
    // Restore replaces premultiplied pixels, so the source's alpha is not a strength there.
    constexpr bool replace = M == PaintMode::Erase || M == PaintMode::Restore;
    float* __restrict canvas = reinterpret_cast<float*>(canvas_px);
    const float* __restrict colour = reinterpret_cast<const float*>(colour_px);
    for (int i = 0; i < n; ++i) {
        float* u = canvas + 4 * i;
        const float* c = colour + 4 * i;
        const float u0 = u[0], u1 = u[1], u2 = u[2], u3 = u[3];
        const float uu[4] = {u0, u1, u2, u3};
        float b[4];
        target<M>(uu, c, b);
        const float t = replace ? effect[i] : effect[i] * c[3];
        // This form is exact at t = 0 (a locked pixel keeps its bytes) and at t = 1.
        const float keep = 1.0f - t;
        u[0] = u0 * keep + b[0] * t;
        u[1] = u1 * keep + b[1] * t;
        u[2] = u2 * keep + b[2] * t;
        u[3] = u3 * keep + b[3] * t;
    }
}

} // namespace

CAPRICCIO_SIMD_CLONES
void composite_row(PaintMode mode, Rgba* canvas, const Rgba* colour, const float* effect,
                   int count) noexcept {
    switch (mode) {
    case PaintMode::Gouache:
        return composite<PaintMode::Gouache>(canvas, colour, effect, count);
    case PaintMode::Ink:
        return composite<PaintMode::Ink>(canvas, colour, effect, count);
    case PaintMode::Lighten:
        return composite<PaintMode::Lighten>(canvas, colour, effect, count);
    case PaintMode::Darken:
        return composite<PaintMode::Darken>(canvas, colour, effect, count);
    case PaintMode::Multiply:
        return composite<PaintMode::Multiply>(canvas, colour, effect, count);
    case PaintMode::Screen:
        return composite<PaintMode::Screen>(canvas, colour, effect, count);
    case PaintMode::Erase:
        return composite<PaintMode::Erase>(canvas, colour, effect, count);
    case PaintMode::Restore:
        return composite<PaintMode::Restore>(canvas, colour, effect, count);
    }
}

} // namespace capriccio::paint
