#pragma once
/// Where a paint operation takes its colour: the seam the effect library plugs into.
#include "capriccio/core/colour.h"
#include "capriccio/core/plane.h"

namespace capriccio::paint {

/// Gives the colour to paint for a span of one row. Called once per row span, never per pixel.
/// Colours are straight (not premultiplied) scene-linear RGB; `a` scales the effect in [0, 1].
/// Implementations must be thread-safe for concurrent calls on different rows.
class ColourSource {
public:
    virtual ~ColourSource() = default;
    /// Writes the colours of pixels [x0, x1) of row y to out[0 .. x1-x0).
    virtual void colour_row(int y, int x0, int x1, Rgba* out) const noexcept = 0;
    /// True when every pixel gets the same colour, so that a caller may keep one span of it
    /// for every row (a dab's rows are short: writing the colour again was a tenth of a dab).
    virtual bool uniform() const noexcept { return false; }
};

/// One colour everywhere.
class FlatColour final : public ColourSource {
public:
    explicit FlatColour(Rgba colour) : m_colour(colour) {}
    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override;
    bool uniform() const noexcept override { return true; }

private:
    Rgba m_colour;
};

/// The colour of an image at the same pixel: "pick up" from the input, or restore from a
/// checkpoint. Premultiplied pixels are passed as they are (the images are opaque where painted).
class ImageColour final : public ColourSource {
public:
    /// `image` must outlive this source.
    explicit ImageColour(const Plane<Rgba>& image) : m_image(&image) {}
    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override;

private:
    const Plane<Rgba>* m_image;
};

} // namespace capriccio::paint
