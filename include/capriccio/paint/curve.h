#pragma once
/// An editable piecewise-linear curve, e.g. pen pressure to brush size.
#include <vector>

namespace capriccio::paint {

/// One control point of a Curve.
struct CurvePoint {
    float x = 0, y = 0;
    bool operator==(const CurvePoint&) const = default;
};

/// y = f(x) through control points sorted by x, constant beyond the first and last point. An
/// empty curve is the identity. The points are plain data so that a UI can edit them.
struct Curve {
    std::vector<CurvePoint> points;
    /// The value at `x`; linear between neighbouring points.
    float operator()(float x) const noexcept;
    /// The identity on [0, 1].
    static Curve identity() { return {{{0, 0}, {1, 1}}}; }
    /// A constant curve: pressure has no effect.
    static Curve constant(float y) { return {{{0, y}}}; }
    bool operator==(const Curve&) const = default;
};

} // namespace capriccio::paint
