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

/// Turns samples into dabs as they arrive: the dabs of a stroke, one sample at a time, exactly
/// those stroke_to_dabs gives for all the samples at once (the spacing carries over from the
/// last dab to the next sample). A live stroke feeds it from frame to frame.
class StrokeDabber {
public:
    StrokeDabber(const Brush& brush, std::uint64_t seed) : m_brush(brush), m_seed(seed) {}
    /// Appends to `out` the dabs that `sample` adds: the first sample gives the first dab, each
    /// later one those of the segment from the previous sample.
    void add(const StrokeSample& sample, const Surface& surface, std::vector<Dab>& out);
    /// Dabs given so far.
    int dab_count() const noexcept { return m_count; }

private:
    float radius_px(const StrokeSample& s, const Surface& surface) const;

    Brush m_brush;
    std::uint64_t m_seed = 0;
    bool m_started = false;
    StrokeSample m_last;
    float m_to_next = 0; ///< pixels still to travel before the next dab
    int m_count = 0;
};

/// Draws a whole stroke on `surface`: begin at the first sample, every dab, end.
void paint_stroke(Surface& surface, const Brush& brush, const std::vector<StrokeSample>& samples,
                  std::uint64_t seed);

} // namespace capriccio::paint
