// Pen samples to pointer events: the tablet's area on the window keeping its aspect ratio, the
// pressure curve, the eraser end, side buttons, and an unplug that ends the stroke.
#include "capriccio/tablet/pen_mapping.h"

#include <gtest/gtest.h>

namespace capriccio::tablet {
namespace {

PenSample at(double x, double y, bool tip, float pressure = 0.5f) {
    return {.x = x, .y = y, .pressure = pressure, .tip = tip, .in_range = true};
}

std::vector<PointerEventKind> kinds(const std::vector<PointerEvent>& events) {
    std::vector<PointerEventKind> k;
    for (const PointerEvent& e : events)
        k.push_back(e.kind);
    return k;
}

TEST(TabletMapping, AspectIsKeptAndTheWholeWindowIsReachable) {
    const glm::dvec2 window{800, 800}; // square window, 16:10 tablet: its middle part is used
    const double aspect = 1.6;
    EXPECT_EQ(map_to_window({0.5, 0.5}, window, aspect, true), glm::dvec2(400, 400));
    // The used part spans x in [0.1875, 0.8125] of the tablet.
    EXPECT_NEAR(map_to_window({0.1875, 0.0}, window, aspect, true).x, 0.0, 1e-9);
    EXPECT_NEAR(map_to_window({0.8125, 1.0}, window, aspect, true).x, 800.0, 1e-9);
    EXPECT_EQ(map_to_window({0.0, 0.0}, window, aspect, true), glm::dvec2(0, 0)); // clamped
    // Equal tablet distances give equal window distances in x and y: no stretching.
    const glm::dvec2 a = map_to_window({0.4, 0.4}, window, aspect, true);
    const glm::dvec2 b = map_to_window({0.5, 0.5}, window, aspect, true);
    const double tablet_w = 1.6, tablet_h = 1.0; // physical 0.1 steps in x and y
    EXPECT_NEAR((b.x - a.x) / (0.1 * tablet_w), (b.y - a.y) / (0.1 * tablet_h), 1e-9);
    // A wide window uses the tablet's middle rows instead.
    const glm::dvec2 wide = map_to_window({0.5, 0.0}, {1600, 500}, aspect, true);
    EXPECT_NEAR(wide.y, 0.0, 1e-9);
    EXPECT_NEAR(map_to_window({0.5, 0.5}, {1600, 500}, aspect, true).y, 250.0, 1e-9);
    // Without keep_aspect the tablet stretches.
    EXPECT_EQ(map_to_window({0.25, 0.75}, window, aspect, false), glm::dvec2(200, 600));
}

TEST(TabletMapping, TabletAspectPrefersMillimetres) {
    EXPECT_DOUBLE_EQ(
        tablet_aspect({.x_max = 32767, .y_max = 32767, .width_mm = 254, .height_mm = 158.75}), 1.6);
    EXPECT_DOUBLE_EQ(tablet_aspect({.x_max = 200, .y_max = 100}), 2.0);
}

TEST(TabletMapping, AStrokeIsPressMovesRelease) {
    PenMapper m({}, 1.0);
    const glm::dvec2 w{100, 100};
    EXPECT_EQ(kinds(m.map(at(0.1, 0.1, false), w)), std::vector{PointerEventKind::Move});
    const auto down = m.map(at(0.2, 0.2, true, 0.25f), w);
    ASSERT_EQ(kinds(down), (std::vector{PointerEventKind::Move, PointerEventKind::Press}));
    EXPECT_EQ(down[1].button, PointerButton::Left);
    EXPECT_FLOAT_EQ(down[1].pressure, 0.25f);
    EXPECT_EQ(down[1].position, glm::dvec2(20, 20));
    EXPECT_TRUE(m.pressed());
    EXPECT_EQ(kinds(m.map(at(0.3, 0.2, true), w)), std::vector{PointerEventKind::Move});
    const auto up = m.map(at(0.3, 0.2, false), w);
    ASSERT_EQ(kinds(up), (std::vector{PointerEventKind::Move, PointerEventKind::Release}));
    EXPECT_FALSE(m.pressed());
}

TEST(TabletMapping, PressureGoesThroughTheUserCurve) {
    PenMappingSettings s;
    s.pressure_curve = {{{0, 0}, {0.5f, 0.8f}, {1, 1}}}; // a soft pen
    PenMapper m(s, 1.0);
    const auto e = m.map(at(0.5, 0.5, true, 0.25f), {10, 10});
    EXPECT_FLOAT_EQ(e.back().pressure, 0.4f);
    // A curve above 1 is clamped: pressure stays in 0..1.
    s.pressure_curve = paint::Curve::constant(3);
    PenMapper hard(s, 1.0);
    EXPECT_FLOAT_EQ(hard.map(at(0.5, 0.5, true, 0.25f), {10, 10}).back().pressure, 1.0f);
}

TEST(TabletMapping, SideButtonsChooseTheDragsButton) {
    PenMapper m({}, 1.0); // defaults: first button trains (right), second pans (middle)
    PenSample s = at(0.5, 0.5, true);
    s.buttons = kBarrel1;
    auto e = m.map(s, {10, 10});
    EXPECT_EQ(e.back().kind, PointerEventKind::Press);
    EXPECT_EQ(e.back().button, PointerButton::Right);
    s.tip = false;
    e = m.map(s, {10, 10});
    EXPECT_EQ(e.back().kind, PointerEventKind::Release);
    EXPECT_EQ(e.back().button, PointerButton::Right);

    PenMappingSettings bound;
    bound.barrel2 = PointerButton::Right;
    PenMapper m2(bound, 1.0);
    s = at(0.5, 0.5, true);
    s.buttons = kBarrel2;
    EXPECT_EQ(m2.map(s, {10, 10}).back().button, PointerButton::Right);
}

TEST(TabletMapping, EraserEndSelectsTheEraserAndLeavingRestores) {
    PenMapper m({}, 1.0);
    PenSample s = at(0.5, 0.5, false);
    s.eraser = true;
    EXPECT_EQ(kinds(m.map(s, {10, 10})),
              (std::vector{PointerEventKind::EraserSelected, PointerEventKind::Move}));
    s.tip = true; // erasing is an ordinary left drag with the eraser selected
    EXPECT_EQ(m.map(s, {10, 10}).back().button, PointerButton::Left);
    s.tip = false;
    m.map(s, {10, 10});
    s.in_range = false;
    EXPECT_EQ(kinds(m.map(s, {10, 10})), std::vector{PointerEventKind::EraserLeft});
}

TEST(TabletMapping, UnplugMidStrokeReleasesAtTheLastPosition) {
    PenMapper m({}, 1.0);
    m.map(at(0.3, 0.4, true), {100, 100});
    PenSample lift{.x = 0, .y = 0, .unplugged = true}; // the reader's lifting sample
    const auto e = m.map(lift, {100, 100});
    ASSERT_EQ(kinds(e), std::vector{PointerEventKind::Release});
    EXPECT_NEAR(e[0].position.x, 30, 1e-9);
    EXPECT_NEAR(e[0].position.y, 40, 1e-9);
    EXPECT_FALSE(m.pressed());
}

} // namespace
} // namespace capriccio::tablet
