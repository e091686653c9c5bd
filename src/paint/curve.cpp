#include "capriccio/paint/curve.h"

namespace capriccio::paint {

float Curve::operator()(float x) const noexcept {
    if (points.empty())
        return x;
    if (x <= points.front().x)
        return points.front().y;
    for (std::size_t i = 1; i < points.size(); ++i) {
        const CurvePoint& a = points[i - 1];
        const CurvePoint& b = points[i];
        if (x <= b.x) {
            const float span = b.x - a.x;
            return span > 0 ? a.y + (b.y - a.y) * (x - a.x) / span : b.y;
        }
    }
    return points.back().y;
}

} // namespace capriccio::paint
