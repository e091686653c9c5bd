#include "capriccio/paint/colour_source.h"

#include <algorithm>

namespace capriccio::paint {

void FlatColour::colour_row(int, int x0, int x1, Rgba* out) const noexcept {
    std::fill(out, out + (x1 - x0), m_colour);
}

void ImageColour::colour_row(int y, int x0, int x1, Rgba* out) const noexcept {
    const Rgba* row = m_image->row(y).data();
    std::copy(row + x0, row + x1, out);
}

} // namespace capriccio::paint
