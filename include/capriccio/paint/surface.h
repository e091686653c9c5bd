#pragma once
/// The small interface between the brush engine and what it paints on (after libmypaint).
#include <span>

#include "capriccio/core/colour.h"
#include "capriccio/core/rect.h"
#include "capriccio/paint/stroke.h"

namespace capriccio::paint {

/// Told before pixels are written, so that history can keep their before-images.
class WriteObserver {
public:
    virtual ~WriteObserver() = default;
    /// `rect` (clipped to the image) is about to be written. Called from one thread at a time
    /// except where a caller states otherwise.
    virtual void before_write(const Rect& rect) = 0;
};

/// What a stroke draws on: begin at the first pixel (locks are captured there), draw dabs,
/// sample colours, end.
class Surface {
public:
    virtual ~Surface() = default;
    /// Starts a stroke whose first sample is at (x, y) pixels.
    virtual void begin_stroke(float x, float y) = 0;
    /// Composites one dab.
    virtual void draw_dab(const Dab& dab) = 0;
    /// Composites the dabs in order; a surface may paint them together (its pixels must come
    /// out as from draw_dab on each in turn).
    virtual void draw_dabs(std::span<const Dab> dabs) {
        for (const Dab& dab : dabs)
            draw_dab(dab);
    }
    /// The canvas colour at pixel (x, y) (clamped into the image).
    virtual Rgba sample_colour(int x, int y) const = 0;
    /// Pixels per scene unit at (x, y), for sizing perspective dabs; 0 over the background.
    virtual float pixels_per_unit(float x, float y) const = 0;
    /// Ends the stroke.
    virtual void end_stroke() = 0;
};

} // namespace capriccio::paint
