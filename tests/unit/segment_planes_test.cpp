// The segmentation's update (update_planes) against a full segmentation, given the per-pixel
// buffers changed inside a rectangle only: the kept runs are rescanned in the 64-column blocks
// whose links read a changed pixel (block b reads columns b … b + 64), relinked to the rows
// above and below, and only the ids that change are written.
#include "capriccio/geometry/geometry.h"
#include "capriccio/samples/sample_scenes.h"
#include "geometry/geometry_internal.h"

#include <cstdint>

#include <gtest/gtest.h>

using namespace capriccio;

namespace {

/// Changes the buffers the segmentation reads inside `r` as a re-derivation could: some pixels
/// take the normal of a pixel elsewhere (joining or splitting runs and regions), some become
/// background, some a silhouette or a curved surface.
void change_buffers(Geometry& g, Rect r, std::uint32_t& seed) {
    auto next = [&](int n) {
        seed = seed * 1664525u + 1013904223u;
        return int((seed >> 8) % std::uint32_t(n));
    };
    for (int y = r.y0; y < r.y1; ++y)
        for (int x = r.x0; x < r.x1; ++x) {
            switch (next(6)) {
            case 0:
                g.normal.at(x, y) = glm::vec3(0.0f);
                break;
            case 1:
                g.silhouette.at(x, y) = 255;
                break;
            case 2:
                g.curvature.at(x, y) = 50.0f;
                break;
            default:
                g.normal.at(x, y) = g.normal.at(next(g.width()), next(g.height()));
            }
        }
}

} // namespace

TEST(SegmentPlanes, UpdateEqualsFullSegmentationForAnyChangedRectangle) {
    SampleOptions so;
    so.width = 611;
    so.height = 283;
    const EPix e = render_sample_scene("city", so);
    GeometryOptions o;
    o.normal_source = NormalSource::Depth;
    Geometry g = derive_geometry(e, o);
    const auto st = geometry_detail::make_setup(e, g.options);
    ASSERT_NE(g.segmentation.runs, nullptr);
    std::uint32_t seed = 7;
    // Rectangles starting or ending at a block's border and one column either side of it, the
    // image's borders, single pixels, and one as tall as the image.
    const Rect rects[] = {{128, 40, 150, 90},   {127, 100, 128, 101}, {100, 10, 192, 30},
                          {63, 0, 65, 283},     {0, 200, 1, 283},     {600, 270, 611, 283},
                          {256, 140, 257, 141}, {191, 60, 193, 200},  {320, 0, 384, 12}};
    for (const Rect& r : rects) {
        change_buffers(g, r, seed);
        geometry_detail::update_planes(g, e, st, r);
        Geometry full = g;
        geometry_detail::segment_planes(full, e, st);
        ASSERT_TRUE(g.plane_id == full.plane_id) << r.x0 << "," << r.y0 << " " << r.width();
        ASSERT_EQ(g.planes, full.planes) << r.x0 << "," << r.y0;
        ASSERT_EQ(g.orientations, full.orientations) << r.x0 << "," << r.y0;
    }
}
