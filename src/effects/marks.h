#pragma once
// Automatic marks (Piranesi Fig 20, 1995 Fig 8): short wobbling strokes scattered over the
// picture, each one colour, clipped to the region under its middle. Internal to src/effects;
// the tests read the marks and their pixels directly.
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>

#include "capriccio/core/colour.h"
#include "capriccio/core/plane.h"

namespace capriccio {
struct Geometry;
}

namespace capriccio::effects {

/// The shape of every mark of one operation.
struct MarkStyle {
    float length = 14;      ///< px, end to end
    float direction = 80;   ///< deg, counter-clockwise from horizontal on screen
    float spread = 12;      ///< deg, each mark's direction is within ± this of `direction`
    float straightness = 1; ///< 1 straight; towards 0 the path wobbles more
    float width = 1.6f;     ///< px
    float grain = 0;        ///< 0 solid; towards 1 the coverage breaks up along the mark
    float density = 10;     ///< marks per 1000 px²
};

/// One mark: a path through `centre` along `along` with a sideways wobble.
struct Mark {
    glm::vec2 centre{0.0f}; ///< its middle, in pixels (pixel (x, y) has centre (x+½, y+½))
    glm::vec2 along{1.0f, 0.0f};
    float wobble = 0;        ///< sideways amplitude, px
    float waves[2]{1, 2};    ///< wobble frequencies, cycles per length
    float phases[2]{0, 0};   ///< radians
    std::uint32_t noise = 0; ///< seeds the grain
    float shade = 0;         ///< in [-1, 1]: this mark's share of the colour variation
    Rgb colour{1, 1, 1};
};

/// One pixel a mark covers.
struct MarkPixel {
    int x, y;
    float coverage; ///< in (0, 1]
};

/// The marks of an image, one per cell of a jittered grid (so the density is even and each
/// mark depends only on `seed` and its cell), in paint order. Colours are left white.
std::vector<Mark> scatter_marks(int width, int height, const MarkStyle& style, std::uint64_t seed);

/// The pixel under a mark's middle.
inline int mark_pixel_x(const Mark& m, int width) noexcept {
    const int x = int(m.centre.x);
    return x < 0 ? 0 : (x >= width ? width - 1 : x);
}
inline int mark_pixel_y(const Mark& m, int height) noexcept {
    const int y = int(m.centre.y);
    return y < 0 ? 0 : (y >= height ? height - 1 : y);
}

/// Appends the pixels of rows [y0, y1) that `mark` covers, anti-aliased and broken by the
/// grain. With `clip` (precise marks) only pixels whose id equals the id under the middle.
void rasterize_mark(const Mark& mark, const MarkStyle& style, const Plane<std::uint32_t>* clip,
                    int width, int y0, int y1, std::vector<MarkPixel>& out);

/// Every mark painted over the last, as straight colour and coverage (`a`). Rendered in bands
/// of rows on `threads` threads; the result does not depend on them.
Plane<Rgba> render_marks(const std::vector<Mark>& marks, const MarkStyle& style, int width,
                         int height, const Plane<std::uint32_t>* clip, int threads);

/// The regions precise marks keep to when clipped by plane: the geometry's plane ids, and for
/// pixels on no plane (curved surfaces, sky) their material.
Plane<std::uint32_t> plane_clip_ids(const Geometry& geometry, const Plane<std::uint32_t>& material);

} // namespace capriccio::effects
