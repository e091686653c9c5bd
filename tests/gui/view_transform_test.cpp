// The canvas view's mapping between window and image coordinates: zoom about a point, pan,
// fit, 100 %, limits.
#include "view_transform.h"

#include <glm/common.hpp>
#include <gtest/gtest.h>

namespace capriccio::app {
namespace {

ViewTransform make_view() {
    ViewTransform v;
    v.set_viewport({300, 20, 980, 740});
    v.set_image_size(960, 600);
    return v;
}

void expect_near(glm::dvec2 a, glm::dvec2 b, double eps = 1e-9) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
}

TEST(ViewTransform, FitCentresTheWholeImage) {
    const ViewTransform v = make_view();
    EXPECT_DOUBLE_EQ(v.zoom(), std::min(980.0 / 960, 740.0 / 600));
    const ScreenRect r = v.image_rect();
    EXPECT_NEAR(r.x + r.width / 2, 300 + 490, 0.5);
    EXPECT_NEAR(r.y + r.height / 2, 20 + 370, 0.5);
    EXPECT_TRUE(v.fitted());
}

TEST(ViewTransform, ScreenAndImageAreInverse) {
    ViewTransform v = make_view();
    v.zoom_about({500, 300}, 3.7);
    v.pan_by({-13.25, 7.5});
    for (const glm::dvec2 p : {glm::dvec2(0, 0), glm::dvec2(959.5, 599.5), glm::dvec2(12, 345)})
        expect_near(v.screen_to_image(v.image_to_screen(p)), p);
}

TEST(ViewTransform, ZoomKeepsThePointUnderTheCursor) {
    ViewTransform v = make_view();
    const glm::dvec2 cursor{611, 233};
    const glm::dvec2 before = v.screen_to_image(cursor);
    v.zoom_steps(cursor, ViewTransform::kStepsPerOctave); // one octave: twice the zoom
    EXPECT_DOUBLE_EQ(v.zoom(), 2 * make_view().zoom());
    expect_near(v.screen_to_image(cursor), before);
    EXPECT_FALSE(v.fitted());
}

TEST(ViewTransform, ZoomStaysWithinItsRange) {
    ViewTransform v = make_view();
    v.zoom_steps({500, 400}, 1000);
    EXPECT_DOUBLE_EQ(v.zoom(), ViewTransform::kMaxZoom);
    v.zoom_steps({500, 400}, -1000);
    EXPECT_DOUBLE_EQ(v.zoom(), ViewTransform::kMinZoom);
}

TEST(ViewTransform, PanMovesTheImageByTheDrag) {
    ViewTransform v = make_view();
    const glm::dvec2 o = v.origin();
    v.pan_by({25, -40});
    expect_near(v.origin(), o + glm::dvec2(25, -40));
}

TEST(ViewTransform, ActualPixelsIsOneToOneOnWholeUnits) {
    ViewTransform v = make_view();
    v.zoom_about({400, 200}, 5.3);
    const glm::dvec2 centre_image = v.screen_to_image(v.viewport().centre());
    v.actual_pixels();
    EXPECT_EQ(v.zoom(), 1.0);
    EXPECT_EQ(v.origin(), glm::round(v.origin()));
    expect_near(v.screen_to_image(v.viewport().centre()), centre_image, 0.5);
}

TEST(ViewTransform, AFittedViewFollowsTheViewport) {
    ViewTransform v = make_view();
    v.set_viewport({300, 20, 490, 370});
    EXPECT_DOUBLE_EQ(v.zoom(), std::min(490.0 / 960, 370.0 / 600));
    v.actual_pixels();
    const glm::dvec2 centre = v.screen_to_image(v.viewport().centre());
    v.set_viewport({300, 20, 800, 600}); // not fitted: the centre stays
    EXPECT_EQ(v.zoom(), 1.0);
    expect_near(v.screen_to_image(v.viewport().centre()), centre);
}

} // namespace
} // namespace capriccio::app
