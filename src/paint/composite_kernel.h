#pragma once
// The paint modes' per-pixel arithmetic (see PaintMode), inline so that the row kernels of
// dabs and fills (canvas_surface.cpp) fuse it with the stroke alpha.
#include <algorithm>
#include <type_traits>

#include "capriccio/core/colour.h"
#include "capriccio/paint/paint_mode.h"

namespace capriccio::paint::kernel {

/// The mode's target B(U, C) for one pixel, channels in u[0..4), c[0..4), b[0..4). Written out
/// channel by channel: GCC's -O2 does not unroll a loop over channels before vectorising, and
/// left every mode but gouache and ink scalar ("control flow in loop").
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
        b[0] = std::max(u[0], c[0]);
        b[1] = std::max(u[1], c[1]);
        b[2] = std::max(u[2], c[2]);
        b[3] = u[3];
    } else if constexpr (M == PaintMode::Darken) {
        b[0] = std::min(u[0], c[0]);
        b[1] = std::min(u[1], c[1]);
        b[2] = std::min(u[2], c[2]);
        b[3] = u[3];
    } else if constexpr (M == PaintMode::Multiply) {
        b[0] = u[0] * c[0];
        b[1] = u[1] * c[1];
        b[2] = u[2] * c[2];
        b[3] = u[3];
    } else if constexpr (M == PaintMode::Screen) {
        b[0] = u[0] + c[0] - u[0] * c[0];
        b[1] = u[1] + c[1] - u[1] * c[1];
        b[2] = u[2] + c[2] - u[2] * c[2];
        b[3] = u[3];
    } else { // Erase and Restore: the source pixel as it is
        b[0] = c[0];
        b[1] = c[1];
        b[2] = c[2];
        b[3] = c[3];
    }
}

/// Moves pixel u (four floats, in place) towards the mode's target for colour c by `effect`.
/// Plain floats, no branches, no struct copies, so that loops calling it vectorise.
template <PaintMode M>
inline void blend(float* u, const float* c, float effect) noexcept {
    // Restore replaces premultiplied pixels, so the source's alpha is not a strength there.
    constexpr bool replace = M == PaintMode::Erase || M == PaintMode::Restore;
    const float u0 = u[0], u1 = u[1], u2 = u[2], u3 = u[3];
    const float uu[4] = {u0, u1, u2, u3};
    float b[4];
    target<M>(uu, c, b);
    const float t = replace ? effect : effect * c[3];
    // This form is exact at t = 0 (a locked pixel keeps its bytes) and at t = 1.
    const float keep = 1.0f - t;
    u[0] = u0 * keep + b[0] * t;
    u[1] = u1 * keep + b[1] * t;
    u[2] = u2 * keep + b[2] * t;
    u[3] = u3 * keep + b[3] * t;
}

/// Calls f(std::integral_constant<PaintMode, M>{}) for M = mode: the one switch over the modes
/// for kernels that are templates of the mode.
template <class F>
inline void with_mode(PaintMode mode, F&& f) {
    switch (mode) {
    case PaintMode::Gouache:
        return f(std::integral_constant<PaintMode, PaintMode::Gouache>{});
    case PaintMode::Ink:
        return f(std::integral_constant<PaintMode, PaintMode::Ink>{});
    case PaintMode::Lighten:
        return f(std::integral_constant<PaintMode, PaintMode::Lighten>{});
    case PaintMode::Darken:
        return f(std::integral_constant<PaintMode, PaintMode::Darken>{});
    case PaintMode::Multiply:
        return f(std::integral_constant<PaintMode, PaintMode::Multiply>{});
    case PaintMode::Screen:
        return f(std::integral_constant<PaintMode, PaintMode::Screen>{});
    case PaintMode::Erase:
        return f(std::integral_constant<PaintMode, PaintMode::Erase>{});
    case PaintMode::Restore:
        return f(std::integral_constant<PaintMode, PaintMode::Restore>{});
    }
}

} // namespace capriccio::paint::kernel
