#pragma once
// Depth as RGB-D cameras (16 bits) and architectural renderers (8 bits between near and far)
// deliver it, for the tests and benchmarks of the geometry of quantised depth.
#include <algorithm>
#include <cmath>

#include "capriccio/core/epix.h"

namespace capriccio::test {

/// `e` with its depth rounded to `bits` bits between its nearest and farthest surface.
inline EPix quantised(EPix e, int bits) {
    float lo = INFINITY, hi = -INFINITY;
    for (float d : e.depth.pixels())
        if (std::isfinite(d)) {
            lo = std::min(lo, d);
            hi = std::max(hi, d);
        }
    const double levels = std::ldexp(1.0, bits) - 1.0;
    for (float& d : e.depth.pixels())
        if (std::isfinite(d))
            d = float(lo + std::round((d - lo) / (hi - lo) * levels) * (hi - lo) / levels);
    return e;
}

} // namespace capriccio::test
