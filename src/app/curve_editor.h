#pragma once
/// Editing a pressure curve's points in a square plot, as Krita's curve widget does: drag a
/// point, double-click to add one, right-click to remove one. Pure geometry, so that the Tablet
/// panel only draws and forwards the mouse, and the rules are tested without a window.
#include <cstddef>
#include <optional>

#include <glm/vec2.hpp>

#include "capriccio/paint/curve.h"
#include "view_transform.h"

namespace capriccio::app {

/// Neighbouring points stay at least this far apart in x, so that x keeps increasing.
inline constexpr float kCurveMinGap = 0.01f;

/// The plot: x (pressure in) to the right, y (pressure out) up, 0..1 over `area`.
struct CurvePlot {
    ScreenRect area;
    glm::dvec2 to_screen(paint::CurvePoint p) const noexcept;
    /// The curve coordinates under `screen`, clamped to 0..1.
    paint::CurvePoint to_curve(glm::dvec2 screen) const noexcept;
};

/// The point drawn within `radius` screen units of `mouse` (the nearest), or nullopt.
std::optional<std::size_t> point_near(const paint::Curve& curve, const CurvePlot& plot,
                                      glm::dvec2 mouse, double radius = 8) noexcept;
/// Moves point `i` to `to`, kept inside 0..1 and between its neighbours' x.
void move_curve_point(paint::Curve& curve, std::size_t i, paint::CurvePoint to) noexcept;
/// Adds a point at `at` in x order; its index, or nullopt when a point is already that close
/// in x or the curve has its most points.
std::optional<std::size_t> add_curve_point(paint::Curve& curve, paint::CurvePoint at);
/// Removes point `i`, unless only two are left; true when removed.
bool remove_curve_point(paint::Curve& curve, std::size_t i);

} // namespace capriccio::app
