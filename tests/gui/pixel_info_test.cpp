// The info bar's facts about a pixel, and the inspection pictures the view can show.
#include "capriccio/core/error.h"
#include "capriccio/samples/sample_scenes.h"
#include "pixel_info.h"
#include "view_mode.h"

#include <gtest/gtest.h>

namespace capriccio::app {
namespace {

const Document& city() {
    static const Document d(render_sample_scene("city", {.width = 192, .height = 120}));
    return d;
}

TEST(PixelInfo, SurfacePixelHasDepthWorldPositionAndMaterial) {
    const Document& d = city();
    const int x = 96, y = 110; // the street in front of the camera
    const auto info = pixel_info(d, nullptr, {x + 0.3, y + 0.9});
    ASSERT_TRUE(info);
    EXPECT_EQ(info->x, x);
    EXPECT_EQ(info->y, y);
    EXPECT_EQ(info->depth, d.depth().at(x, y));
    ASSERT_TRUE(info->world);
    const glm::dvec3 w = d.input().camera.pixel_centre_world(x, y, d.depth().at(x, y));
    EXPECT_EQ(*info->world, w);
    EXPECT_EQ(info->material, d.input().materials.name_or_placeholder(d.material().at(x, y)));
    EXPECT_FALSE(info->plane);
    const std::string text = format_pixel_info(*info);
    EXPECT_NE(text.find("x 96  y 110"), std::string::npos) << text;
    EXPECT_NE(text.find("material " + info->material), std::string::npos) << text;
    EXPECT_NE(text.find(" m  world ("), std::string::npos) << text;
}

TEST(PixelInfo, SkyHasNoDepthAndOutsideHasNothing) {
    const auto sky = pixel_info(city(), nullptr, {64, 1});
    ASSERT_TRUE(sky);
    EXPECT_FALSE(sky->world);
    EXPECT_EQ(sky->material, "none");
    EXPECT_NE(format_pixel_info(*sky).find("depth none"), std::string::npos);
    EXPECT_FALSE(pixel_info(city(), nullptr, {-0.5, 3}));
    EXPECT_FALSE(pixel_info(city(), nullptr, {192, 3}));
}

TEST(PixelInfo, PlaneComesFromTheGeometry) {
    const Geometry g = derive_geometry(city().input());
    const auto info = pixel_info(city(), &g, {96.5, 110.5});
    ASSERT_TRUE(info && info->plane);
    EXPECT_EQ(*info->plane, g.plane_id.at(96, 110));
    EXPECT_NE(*info->plane, 0u);
}

TEST(ViewMode, DepthFalseColourGoesFromWarmNearToDarkFar) {
    const Rgb near = depth_false_colour(0), far = depth_false_colour(1);
    EXPECT_GT(near.r + near.g, far.r + far.g);
    EXPECT_GT(far.b, far.r);
    const Document& d = city();
    const Plane<Rgba> img =
        view_mode_image(ViewMode::Depth, d.input(), d.depth(), d.material(), nullptr);
    ASSERT_EQ(img.width(), 192);
    EXPECT_EQ(img.at(64, 1), (Rgba{0, 0, 0, 1})); // sky
    // The street near the bottom edge is nearer than the same street further up.
    const Rgba a = img.at(96, 118), b = img.at(96, 75);
    ASSERT_LT(d.depth().at(96, 118), d.depth().at(96, 75));
    EXPECT_GT(a.r + a.g, b.r + b.g);
}

TEST(ViewMode, MaterialsShowTheirDisplayColours) {
    const Document& d = city();
    const Plane<Rgba> img =
        view_mode_image(ViewMode::Materials, d.input(), d.depth(), d.material(), nullptr);
    const std::uint32_t id = d.material().at(96, 110);
    ASSERT_NE(id, 0u);
    const Rgb c = *d.input().materials.entry(id).display_colour;
    EXPECT_EQ(img.at(96, 110), (Rgba{c.r, c.g, c.b, 1}));
    EXPECT_TRUE(
        view_mode_image(ViewMode::Colour, d.input(), d.depth(), d.material(), nullptr).empty());
}

TEST(ViewMode, GeometryViewsNeedTheGeometry) {
    const Document& d = city();
    for (ViewMode m : kViewModes) {
        if (!needs_geometry(m))
            continue;
        EXPECT_THROW(view_mode_image(m, d.input(), d.depth(), d.material(), nullptr), Error);
    }
    const Geometry g = derive_geometry(d.input());
    const Plane<Rgba> normals =
        view_mode_image(ViewMode::Normals, d.input(), d.depth(), d.material(), &g);
    EXPECT_EQ(normals.width(), 192);
    // The ground faces up (+Z): its normal colour is bluish.
    EXPECT_GT(normals.at(96, 110).b, 0.9f);
}

} // namespace
} // namespace capriccio::app
