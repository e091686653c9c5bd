// The perspective brush cursor: the outline of the disc a dab paints, lying on the surface.
#include "brush_cursor.h"
#include "capriccio/document/document_geometry.h"
#include "capriccio/paint/dab_footprint.h"
#include "capriccio/samples/sample_scenes.h"

#include <algorithm>

#include <gtest/gtest.h>

namespace capriccio::app {
namespace {

struct Extent {
    double width = 0, height = 0;
};

Extent extent(const std::vector<glm::dvec2>& outline) {
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (const glm::dvec2& p : outline) {
        x0 = std::min(x0, p.x);
        x1 = std::max(x1, p.x);
        y0 = std::min(y0, p.y);
        y1 = std::max(y1, p.y);
    }
    return {x1 - x0, y1 - y0};
}

TEST(BrushCursor, APerspectiveDabOnTheGroundIsAFlatEllipseThatShrinksWithDistance) {
    Document d(render_sample_scene("city", {.width = 480, .height = 300}));
    attach_geometry(d);
    const int x = 240, near_y = 290;
    // A ground pixel farther up the street, same column.
    int far_y = near_y;
    while (far_y > 0 && d.material().at(x, far_y - 1) == d.material().at(x, near_y) &&
           d.depth().at(x, far_y - 1) < 3 * d.depth().at(x, near_y))
        --far_y;
    ASSERT_LT(far_y, near_y - 20);
    const double radius = 0.5;
    const auto near = perspective_footprint(d, {x + 0.5, near_y + 0.5}, radius, 48);
    const auto far = perspective_footprint(d, {x + 0.5, far_y + 0.5}, radius, 48);
    ASSERT_EQ(near.size(), 48u);
    ASSERT_EQ(far.size(), 48u);
    const Extent n = extent(near), f = extent(far);
    // Seen at a grazing angle the disc is flattened vertically.
    EXPECT_LT(n.height, 0.8 * n.width);
    // Its width is the diameter at the pixel's scale (within the small perspective error).
    const float ppu = paint::pixels_per_unit(d.input().camera, d.depth(), x, near_y);
    EXPECT_NEAR(n.width, 2 * radius * ppu, 0.05 * 2 * radius * ppu);
    // Farther away it is smaller, in the inverse ratio of depth.
    const double ratio = double(d.depth().at(x, far_y)) / double(d.depth().at(x, near_y));
    EXPECT_NEAR(n.width / f.width, ratio, 0.05 * ratio);
    // Over the sky there is no footprint.
    EXPECT_TRUE(perspective_footprint(d, {x + 0.5, 0.5}, radius, 48).empty());
}

} // namespace
} // namespace capriccio::app
