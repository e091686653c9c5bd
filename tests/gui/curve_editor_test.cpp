// The Tablet panel's pressure curve editing without a window: the plot's coordinates, picking
// the point under the mouse, and moves, additions and removals that always leave a curve the
// settings file accepts (inside 0..1, x increasing, 2 to 64 points).
#include "curve_editor.h"

#include "capriccio/tablet/pen_settings_file.h"

#include <random>

#include <gtest/gtest.h>

namespace capriccio::app {
namespace {

const CurvePlot kPlot{{100, 50, 200, 200}};

TEST(CurveEditor, ThePlotPutsPressureRightAndOutputUp) {
    EXPECT_EQ(kPlot.to_screen({0, 0}), glm::dvec2(100, 250));
    EXPECT_EQ(kPlot.to_screen({1, 1}), glm::dvec2(300, 50));
    EXPECT_EQ(kPlot.to_screen({0.25f, 0.75f}), glm::dvec2(150, 100));
    const paint::CurvePoint back = kPlot.to_curve({150, 100});
    EXPECT_FLOAT_EQ(back.x, 0.25f);
    EXPECT_FLOAT_EQ(back.y, 0.75f);
    // Outside the plot it clamps.
    EXPECT_EQ(kPlot.to_curve({0, 400}), (paint::CurvePoint{0, 0}));
    EXPECT_EQ(kPlot.to_curve({900, -10}), (paint::CurvePoint{1, 1}));
}

TEST(CurveEditor, ThePointUnderTheMouseIsTheNearestWithinReach) {
    const paint::Curve c{{{0, 0}, {0.5f, 0.5f}, {0.53f, 0.6f}, {1, 1}}};
    EXPECT_EQ(point_near(c, kPlot, {100, 250}), 0u);
    EXPECT_EQ(point_near(c, kPlot, {203, 148}), 1u); // (0.5, 0.5) is at (200, 150)
    EXPECT_EQ(point_near(c, kPlot, {205, 132}), 2u); // (0.53, 0.6) is at (206, 130)
    EXPECT_FALSE(point_near(c, kPlot, {150, 200}));  // on the curve, far from a point
    EXPECT_FALSE(point_near(c, kPlot, {110, 250}, 8));
    EXPECT_EQ(point_near(c, kPlot, {110, 250}, 12), 0u);
}

TEST(CurveEditor, APointMovesWithinItsNeighbours) {
    paint::Curve c{{{0, 0}, {0.5f, 0.5f}, {1, 1}}};
    move_curve_point(c, 1, {0.3f, 0.8f});
    EXPECT_EQ(c.points[1], (paint::CurvePoint{0.3f, 0.8f}));
    move_curve_point(c, 1, {-0.5f, 2}); // dragged beyond the first point and the top
    EXPECT_FLOAT_EQ(c.points[1].x, kCurveMinGap);
    EXPECT_FLOAT_EQ(c.points[1].y, 1);
    move_curve_point(c, 1, {5, -1});
    EXPECT_FLOAT_EQ(c.points[1].x, 1 - kCurveMinGap);
    EXPECT_FLOAT_EQ(c.points[1].y, 0);
    move_curve_point(c, 0, {0.2f, 0.1f}); // the end points move too
    EXPECT_EQ(c.points[0], (paint::CurvePoint{0.2f, 0.1f}));
    move_curve_point(c, 7, {0.2f, 0.1f}); // no such point: nothing
    EXPECT_EQ(c.points.size(), 3u);
}

TEST(CurveEditor, PointsAreAddedInOrderAndTwoAlwaysStay) {
    paint::Curve c = paint::Curve::identity();
    EXPECT_EQ(add_curve_point(c, {0.4f, 0.7f}), 1u);
    EXPECT_EQ(add_curve_point(c, {0.2f, 0.1f}), 1u);
    EXPECT_EQ(c.points[2], (paint::CurvePoint{0.4f, 0.7f}));
    EXPECT_FALSE(add_curve_point(c, {0.405f, 0.2f})); // too close to 0.4 in x
    EXPECT_EQ(c.points.size(), 4u);
    EXPECT_TRUE(remove_curve_point(c, 1));
    EXPECT_TRUE(remove_curve_point(c, 0));
    EXPECT_FALSE(remove_curve_point(c, 0)); // two left
    EXPECT_FALSE(remove_curve_point(c, 5));
    EXPECT_EQ(c.points.size(), 2u);
    paint::Curve full = paint::Curve::identity();
    for (int i = 1; i < 200; ++i)
        add_curve_point(full, {float(i) / 200, 0.5f});
    EXPECT_EQ(full.points.size(), tablet::kMaxCurvePoints);
}

TEST(CurveEditor, AnyEditingLeavesACurveTheFileAccepts) {
    std::mt19937 random(3);
    std::uniform_real_distribution<float> u(-0.3f, 1.3f);
    paint::Curve c = paint::Curve::identity();
    for (int step = 0; step < 5000; ++step) {
        const std::size_t i = random() % c.points.size();
        switch (random() % 3) {
        case 0:
            move_curve_point(c, i, {u(random), u(random)});
            break;
        case 1:
            add_curve_point(c, {u(random), u(random)});
            break;
        default:
            remove_curve_point(c, i);
        }
        const auto problem = tablet::pressure_curve_problem(c);
        ASSERT_FALSE(problem) << "step " << step << ": " << *problem;
    }
}

} // namespace
} // namespace capriccio::app
