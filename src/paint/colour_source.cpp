#include "capriccio/paint/colour_source.h"

#include <algorithm>
#include <cstring>

#include "core/simd_clones.h"

namespace capriccio::paint {
namespace {

/// n copies of one colour, four pixels a store: a block of 64 bytes is one AVX-512 store, two
/// AVX2 ones (a fill of 16-byte structs is otherwise one store a pixel).
CAPRICCIO_SIMD_CLONES
void repeat_colour(Rgba colour, Rgba* out, int n) noexcept {
    const Rgba block[4] = {colour, colour, colour, colour};
    int i = 0;
    for (; i + 4 <= n; i += 4)
        std::memcpy(out + i, block, sizeof(block));
    for (; i < n; ++i)
        out[i] = colour;
}

} // namespace

void FlatColour::colour_row(int, int x0, int x1, Rgba* out) const noexcept {
    repeat_colour(m_colour, out, x1 - x0);
}

void ImageColour::colour_row(int y, int x0, int x1, Rgba* out) const noexcept {
    const Rgba* row = m_image->row(y).data();
    std::copy(row + x0, row + x1, out);
}

} // namespace capriccio::paint
