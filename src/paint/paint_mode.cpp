#include "capriccio/paint/paint_mode.h"

#include <algorithm>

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

namespace {

/// The mode's target B(U, C); inlined into the row loop, which the compiler then vectorises.
template <PaintMode M>
inline Rgba target(const Rgba& u, const Rgba& c) noexcept {
    if constexpr (M == PaintMode::Gouache) {
        return {c.r, c.g, c.b, 1.0f};
    } else if constexpr (M == PaintMode::Ink) {
        const float l = 0.2126f * u.r + 0.7152f * u.g + 0.0722f * u.b;
        return {c.r * l, c.g * l, c.b * l, u.a};
    } else if constexpr (M == PaintMode::Lighten) {
        return {std::max(u.r, c.r), std::max(u.g, c.g), std::max(u.b, c.b), u.a};
    } else if constexpr (M == PaintMode::Darken) {
        return {std::min(u.r, c.r), std::min(u.g, c.g), std::min(u.b, c.b), u.a};
    } else if constexpr (M == PaintMode::Multiply) {
        return {u.r * c.r, u.g * c.g, u.b * c.b, u.a};
    } else if constexpr (M == PaintMode::Screen) {
        return {u.r + c.r - u.r * c.r, u.g + c.g - u.g * c.g, u.b + c.b - u.b * c.b, u.a};
    } else {
        return c; // Erase and Restore: the source pixel as it is
    }
}

template <PaintMode M>
void composite(Rgba* canvas, const Rgba* colour, const float* effect, int n) noexcept {
    // Restore replaces premultiplied pixels, so the source's alpha is not a strength there.
    constexpr bool replace = M == PaintMode::Erase || M == PaintMode::Restore;
    for (int i = 0; i < n; ++i) {
        const Rgba u = canvas[i];
        const Rgba c = colour[i];
        const Rgba b = target<M>(u, c);
        const float t = replace ? effect[i] : effect[i] * c.a;
        // This form is exact at t = 0 (a locked pixel keeps its bytes) and at t = 1.
        const float keep = 1.0f - t;
        canvas[i] = {u.r * keep + b.r * t, u.g * keep + b.g * t, u.b * keep + b.b * t,
                     u.a * keep + b.a * t};
    }
}

} // namespace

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
