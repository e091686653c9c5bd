#pragma once
/// Strokes become dabs: pen samples are interpolated and dabs placed at a fraction of the size.
#include <cstdint>
#include <vector>

#include "capriccio/paint/brush.h"

namespace capriccio::paint {

/// One pen report, in image pixel coordinates (x right, y down; pixel (i, j) has its centre at
/// (i + 0.5, j + 0.5)).
struct StrokeSample {
    float x = 0, y = 0;
    float pressure = 1;           ///< [0, 1]
    float tilt_x = 0, tilt_y = 0; ///< [-1, 1], as tablets report
    double time = 0;              ///< seconds since the stroke began
    std::uint32_t buttons = 0;    ///< pen button bits
    bool operator==(const StrokeSample&) const = default;
};

/// One mark of a brush, ready to be drawn on a surface.
struct Dab {
    float x = 0, y = 0; ///< centre, image pixels
    float radius = 1;   ///< pixels (BrushSpace::Paper) or scene units (BrushSpace::Perspective)
    float opacity = 1;  ///< [0, 1]: the most this stroke may change a pixel
    float flow = 1;     ///< [0, 1]: how much one dab adds towards the opacity
    float hardness = 1; ///< [0, 1]: 1 hard edge, 0 linear fall-off from the centre
    BrushSpace space = BrushSpace::Paper;
    int index = 0; ///< position in the stroke, for per-dab random numbers
    bool operator==(const Dab&) const = default;
};

class Surface;

/// The dabs of a stroke. Spacing is `brush.spacing` × the dab's diameter in pixels; for
/// perspective brushes the diameter is measured through `surface.pixels_per_unit` at each dab,
/// so dabs stay evenly overlapping as they shrink with distance. Jitter moves each dab by up to
/// `brush.jitter` × its radius, from random numbers seeded by `seed` and the dab index.
/// Deterministic: the same input gives the same dabs.
std::vector<Dab> stroke_to_dabs(const Brush& brush, const std::vector<StrokeSample>& samples,
                                std::uint64_t seed, const Surface& surface);

/// Draws a whole stroke on `surface`: begin at the first sample, every dab, end.
void paint_stroke(Surface& surface, const Brush& brush, const std::vector<StrokeSample>& samples,
                  std::uint64_t seed);

} // namespace capriccio::paint
