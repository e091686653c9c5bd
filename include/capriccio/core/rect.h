#pragma once
/// A half-open rectangle of pixels: x in [x0, x1), y in [y0, y1).
#include <algorithm>

namespace capriccio {

/// Half-open pixel rectangle, in image pixel coordinates (x right, y down). Empty when
/// x1 <= x0 or y1 <= y0. A plain value: use designated initialisers, `Rect{.x0 = 0, ...}`.
struct Rect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;

    /// The whole of a `width × height` image.
    static constexpr Rect of_size(int width, int height) noexcept {
        return {.x0 = 0, .y0 = 0, .x1 = width, .y1 = height};
    }
    constexpr int width() const noexcept { return std::max(0, x1 - x0); }
    constexpr int height() const noexcept { return std::max(0, y1 - y0); }
    constexpr bool empty() const noexcept { return x1 <= x0 || y1 <= y0; }
    constexpr bool contains(int x, int y) const noexcept {
        return x >= x0 && x < x1 && y >= y0 && y < y1;
    }
    /// Grown by `n` pixels on every side (shrunk for negative `n`).
    constexpr Rect dilated(int n) const noexcept { return {x0 - n, y0 - n, x1 + n, y1 + n}; }
    /// The common part of two rectangles (possibly empty).
    constexpr Rect intersected(const Rect& o) const noexcept {
        return {std::max(x0, o.x0), std::max(y0, o.y0), std::min(x1, o.x1), std::min(y1, o.y1)};
    }
    /// The smallest rectangle holding both; an empty operand is ignored.
    constexpr Rect united(const Rect& o) const noexcept {
        if (empty())
            return o;
        if (o.empty())
            return *this;
        return {std::min(x0, o.x0), std::min(y0, o.y0), std::max(x1, o.x1), std::max(y1, o.y1)};
    }
    constexpr bool operator==(const Rect&) const = default;
};

} // namespace capriccio
