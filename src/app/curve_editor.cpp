#include "curve_editor.h"

#include <algorithm>
#include <iterator>

#include "capriccio/tablet/pen_settings_file.h"

namespace capriccio::app {

glm::dvec2 CurvePlot::to_screen(paint::CurvePoint p) const noexcept {
    return {area.x + double(p.x) * area.width, area.y + (1.0 - double(p.y)) * area.height};
}

paint::CurvePoint CurvePlot::to_curve(glm::dvec2 s) const noexcept {
    const double x = area.width > 0 ? (s.x - area.x) / area.width : 0;
    const double y = area.height > 0 ? 1.0 - (s.y - area.y) / area.height : 0;
    return {float(std::clamp(x, 0.0, 1.0)), float(std::clamp(y, 0.0, 1.0))};
}

std::optional<std::size_t> point_near(const paint::Curve& curve, const CurvePlot& plot,
                                      glm::dvec2 mouse, double radius) noexcept {
    std::optional<std::size_t> best;
    double best_d2 = radius * radius;
    for (std::size_t i = 0; i < curve.points.size(); ++i) {
        const glm::dvec2 d = plot.to_screen(curve.points[i]) - mouse;
        const double d2 = d.x * d.x + d.y * d.y;
        if (d2 <= best_d2) {
            best_d2 = d2;
            best = i;
        }
    }
    return best;
}

void move_curve_point(paint::Curve& curve, std::size_t i, paint::CurvePoint to) noexcept {
    auto& p = curve.points;
    if (i >= p.size())
        return;
    float lo = 0, hi = 1;
    if (i > 0)
        lo = p[i - 1].x + kCurveMinGap;
    if (i + 1 < p.size())
        hi = p[i + 1].x - kCurveMinGap;
    // Neighbours closer than two gaps (a file's curve) leave the point's x where it is.
    p[i].x = lo <= hi ? std::clamp(to.x, lo, hi) : p[i].x;
    p[i].y = std::clamp(to.y, 0.0f, 1.0f);
}

std::optional<std::size_t> add_curve_point(paint::Curve& curve, paint::CurvePoint at) {
    auto& p = curve.points;
    if (p.size() >= tablet::kMaxCurvePoints)
        return std::nullopt;
    at.x = std::clamp(at.x, 0.0f, 1.0f);
    at.y = std::clamp(at.y, 0.0f, 1.0f);
    const auto it = std::lower_bound(p.begin(), p.end(), at.x,
                                     [](const paint::CurvePoint& q, float x) { return q.x < x; });
    if ((it != p.end() && it->x - at.x < kCurveMinGap) ||
        (it != p.begin() && at.x - std::prev(it)->x < kCurveMinGap))
        return std::nullopt;
    const auto inserted = p.insert(it, at); // before p.begin(): insert may reallocate
    return std::size_t(inserted - p.begin());
}

bool remove_curve_point(paint::Curve& curve, std::size_t i) {
    if (curve.points.size() <= 2 || i >= curve.points.size())
        return false;
    curve.points.erase(curve.points.begin() + std::ptrdiff_t(i));
    return true;
}

} // namespace capriccio::app
