// The application in a real window (under Xvfb with Mesa's software OpenGL), driven through the
// same GLFW callback functions that a real mouse and keyboard reach. Every check reads back the
// framebuffer as well as the app's state.
#include "app.h"
#include "brush_cursor.h"
#include "capriccio/core/colour.h"
#include "capriccio/core/error.h"
#include "capriccio/document/document_file.h"
#include "capriccio/document/document_geometry.h"
#include "capriccio/document/document_journal.h"
#include "capriccio/io/epix_file.h"
#include "capriccio/model/document_view.h"
#include "capriccio/samples/sample_scenes.h"
#include "glfw_callbacks.h"
#include "script.h"

#include <GLFW/glfw3.h>
#include <OpenImageIO/imageio.h>
#include <glm/common.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include <csignal>
#include <sys/types.h>

namespace capriccio::app {
namespace {

App* g_app = nullptr;

/// One App for the whole suite: opening a window and the sample takes a while.
class AppEnvironment final : public ::testing::Environment {
public:
    void SetUp() override {
        try {
            // No tablet settings file: the user's own (maybe broken) must not reach the tests.
            m_app = std::make_unique<App>(
                AppOptions{.vsync = false, .tablet_settings = std::filesystem::path{}});
        } catch (const Error& e) {
            GTEST_SKIP() << "no window (run under xvfb-run): " << e.what();
        }
        g_app = m_app.get();
    }
    void TearDown() override {
        g_app = nullptr;
        m_app.reset();
    }

private:
    std::unique_ptr<App> m_app;
};

[[maybe_unused]] ::testing::Environment* const g_environment =
    ::testing::AddGlobalTestEnvironment(new AppEnvironment);

} // namespace

/// The suite's App for the other gui_*_test.cpp files (null without a window).
App* gui_test_app() noexcept {
    return g_app;
}

namespace {

using Rgb8 = std::array<int, 3>;

/// The largest difference of any channel between two images of the same size.
float max_difference(const Plane<Rgba>& a, const Plane<Rgba>& b) {
    float m = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const Rgba p = a.pixels()[i], q = b.pixels()[i];
        m = std::max({m, std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b),
                      std::abs(p.a - q.a)});
    }
    return m;
}

/// "N pixels differ, in [x0, x1) x [y0, y1)", or "" when the planes are equal.
std::string difference(const Plane<Rgba>& a, const Plane<Rgba>& b) {
    Rect r;
    std::size_t n = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
            if (!(a.at(x, y) == b.at(x, y))) {
                ++n;
                r = r.united({x, y, x + 1, y + 1});
            }
    if (n == 0)
        return "";
    return std::to_string(n) + " pixels differ, in [" + std::to_string(r.x0) + ", " +
           std::to_string(r.x1) + ") x [" + std::to_string(r.y0) + ", " + std::to_string(r.y1) +
           ")";
}

Rgb8 srgb8(const Rgba& linear) {
    auto enc = [](float v) {
        return int(std::lround(std::clamp(linear_to_srgb(std::clamp(v, 0.0f, 1.0f)), 0.0f, 1.0f) *
                               255.0f));
    };
    return {enc(linear.r), enc(linear.g), enc(linear.b)};
}

Rgb8 display8(const Rgba& display) {
    auto enc = [](float v) { return int(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
    return {enc(display.r), enc(display.g), enc(display.b)};
}

Rgb8 pixel(const Screenshot& s, int x, int y) {
    const std::uint8_t* p = s.at(x, y);
    return {p[0], p[1], p[2]};
}

::testing::AssertionResult near(const Rgb8& actual, const Rgb8& expected, int tolerance = 2) {
    for (int k = 0; k < 3; ++k)
        if (std::abs(actual[std::size_t(k)] - expected[std::size_t(k)]) > tolerance)
            return ::testing::AssertionFailure()
                   << "(" << actual[0] << "," << actual[1] << "," << actual[2] << ") vs expected ("
                   << expected[0] << "," << expected[1] << "," << expected[2] << ")";
    return ::testing::AssertionSuccess();
}

class AppTest : public ::testing::Test {
protected:
    void SetUp() override {
        if (!g_app)
            GTEST_SKIP() << "no window";
        app = g_app;
        window = app->window_handle();
        if (!app->document() || !app->document_source().path.empty() ||
            app->document_source().sample != "city") {
            open_letting_changes_go({.kind = CommandKind::OpenSample, .argument = "city"});
            ASSERT_TRUE(app->run_until_idle());
        }
        ASSERT_TRUE(app->run_until_idle()); // the geometry too
        app->ui() = UiState{};
        park_cursor();
        key(GLFW_KEY_0, kModCtrl);
        ASSERT_TRUE(app->view().fitted());
        ASSERT_EQ(difference(app->document()->canvas(), app->document()->input().colour), "")
            << "a previous test left paint behind";
    }

    /// Carries out `open`, answering "Don't save" if the app asks about unsaved changes (tests
    /// leave theirs behind).
    void open_letting_changes_go(const Command& open) {
        app->execute(open);
        if (!app->ui().unsaved_question.empty())
            app->execute({.kind = CommandKind::AnswerUnsaved, .argument = "discard"});
    }
    /// Over the toolbox, so that the brush outline is not in the pictures.
    void park_cursor() { move({60, 760}); }
    void move(glm::dvec2 p) {
        on_cursor_pos(window, p.x, p.y);
        app->frame();
    }
    void key(int k, int mods) {
        if (mods & kModCtrl)
            on_key(window, GLFW_KEY_LEFT_CONTROL, 0, GLFW_PRESS, 0);
        if (mods & kModShift)
            on_key(window, GLFW_KEY_LEFT_SHIFT, 0, GLFW_PRESS, mods & kModCtrl);
        on_key(window, k, 0, GLFW_PRESS, mods);
        app->frame();
        on_key(window, k, 0, GLFW_RELEASE, mods);
        if (mods & kModShift)
            on_key(window, GLFW_KEY_LEFT_SHIFT, 0, GLFW_RELEASE, mods);
        if (mods & kModCtrl)
            on_key(window, GLFW_KEY_LEFT_CONTROL, 0, GLFW_RELEASE, mods);
        app->frame();
    }
    void drag(int button, glm::dvec2 from, glm::dvec2 to, int steps = 10) {
        move(from);
        on_mouse_button(window, button, GLFW_PRESS, 0);
        app->frame();
        for (int i = 1; i <= steps; ++i)
            move(from + (to - from) * (double(i) / steps));
        on_mouse_button(window, button, GLFW_RELEASE, 0);
        app->frame();
    }
    /// A capture with the cursor parked.
    Screenshot shot() {
        park_cursor();
        return app->capture_frame();
    }
    /// The canvas colour a window pixel shows at a zoom of 1 or more (nearest sampling).
    Rgb8 expected_at(int sx, int sy) const {
        const glm::dvec2 p = app->view().screen_to_image({sx + 0.5, sy + 0.5});
        return srgb8(app->document()->canvas().at(int(std::floor(p.x)), int(std::floor(p.y))));
    }
    /// True when window pixel (sx, sy) lies well inside one image pixel (not on a boundary).
    bool well_inside(int sx, int sy) const {
        const glm::dvec2 p = app->view().screen_to_image({sx + 0.5, sy + 0.5});
        const glm::dvec2 f = p - glm::floor(p);
        const double margin = 0.5 / app->view().zoom();
        return f.x > margin / 2 && f.x < 1 - margin / 2 && f.y > margin / 2 &&
               f.y < 1 - margin / 2 && app->view().image_rect().contains({sx + 0.5, sy + 0.5});
    }
    /// Checks every `step`-th window pixel of the canvas viewport that shows the image against
    /// `expected` (display-referred when `display`, else the canvas through sRGB).
    void expect_framebuffer_shows(const Screenshot& s, int step, const Plane<Rgba>& expected,
                                  bool display) {
        const ScreenRect vp = app->view().viewport();
        int checked = 0;
        for (int y = int(vp.y) + 1; y < int(vp.y + vp.height) - 1; y += step)
            for (int x = int(vp.x) + 1; x < int(vp.x + vp.width) - 1; x += step) {
                if (!well_inside(x, y))
                    continue;
                const glm::dvec2 p = glm::floor(app->view().screen_to_image({x + 0.5, y + 0.5}));
                const Rgba& c = expected.at(int(p.x), int(p.y));
                ASSERT_TRUE(near(pixel(s, x, y), display ? display8(c) : srgb8(c)))
                    << "window pixel " << x << "," << y << ", image pixel " << p.x << "," << p.y;
                ++checked;
            }
        EXPECT_GT(checked, 100);
    }
    void expect_framebuffer_shows_canvas(const Screenshot& s, int step) {
        expect_framebuffer_shows(s, step, app->document()->canvas(), false);
    }

    App* app = nullptr;
    GLFWwindow* window = nullptr;
};

TEST_F(AppTest, OpensTheSampleAndShowsItThroughSrgb) {
    const Document* d = app->document();
    ASSERT_TRUE(d);
    EXPECT_EQ(d->canvas().width(), 960);
    EXPECT_EQ(d->canvas().height(), 600);
    ASSERT_TRUE(app->geometry());
    const Screenshot s = shot();
    ASSERT_EQ(s.width, 1280);
    ASSERT_EQ(s.height, 800);
    // The sky at the top of the canvas, in the colour the sRGB transfer gives.
    const ScreenRect r = app->view().image_rect();
    const int sx = int(r.x + r.width / 2), sy = int(r.y + 4);
    EXPECT_TRUE(near(pixel(s, sx, sy), expected_at(sx, sy)));
    const Rgba sky = d->canvas().at(480, 3);
    EXPECT_GT(sky.b, sky.r); // it is a sky
    expect_framebuffer_shows_canvas(s, 37);
    // The toolbox is drawn left of the canvas, not the desk colour.
    const Layout& l = app->layout();
    EXPECT_EQ(l.canvas.x, kToolboxWidth);
    EXPECT_LE(r.x, l.canvas.x + l.canvas.width);
    EXPECT_GE(r.x, l.canvas.x);
}

TEST_F(AppTest, InfoBarDescribesThePixelUnderTheCursor) {
    const glm::dvec2 street = app->view().image_to_screen({480.5, 500.5});
    move(street);
    const std::string& text = app->pixel_text();
    EXPECT_NE(text.find("x 480  y 500"), std::string::npos) << text;
    EXPECT_NE(text.find("material Street"), std::string::npos) << text;
    EXPECT_NE(text.find("world ("), std::string::npos) << text;
    EXPECT_NE(text.find("plane "), std::string::npos) << text;
    // The text is drawn: the info bar has light glyph pixels on its dark background.
    const Screenshot s = app->capture_frame();
    const ScreenRect bar = app->layout().info_bar;
    int light = 0;
    for (int y = int(bar.y); y < int(bar.y + bar.height); ++y)
        for (int x = 0; x < 500; ++x)
            light += pixel(s, x, y)[0] > 180;
    EXPECT_GT(light, 100);
    move(app->view().image_to_screen({480.5, 3.5}));
    EXPECT_NE(app->pixel_text().find("depth none"), std::string::npos) << app->pixel_text();
    park_cursor();
    EXPECT_TRUE(app->pixel_text().empty());
}

TEST_F(AppTest, WheelZoomsAboutTheCursor) {
    const glm::dvec2 cursor{811, 377};
    const double z0 = app->view().zoom();
    move(cursor);
    const glm::dvec2 under = app->view().screen_to_image(cursor);
    on_scroll(window, 0, ViewTransform::kStepsPerOctave);
    app->frame();
    EXPECT_DOUBLE_EQ(app->view().zoom(), 2 * z0);
    EXPECT_NEAR(app->view().screen_to_image(cursor).x, under.x, 1e-9);
    EXPECT_NEAR(app->view().screen_to_image(cursor).y, under.y, 1e-9);
    expect_framebuffer_shows_canvas(shot(), 23);
    // The limits: 1/16 shows the whole image small, in the middle of the desk.
    move(cursor);
    on_scroll(window, 0, -100);
    app->frame();
    EXPECT_DOUBLE_EQ(app->view().zoom(), ViewTransform::kMinZoom);
    const Screenshot s = shot();
    const ScreenRect vp = app->view().viewport();
    const Rgb8 desk = display8({CanvasView::kDesk[0], CanvasView::kDesk[1], CanvasView::kDesk[2]});
    EXPECT_TRUE(near(pixel(s, int(vp.x + 5), int(vp.y + 5)), desk, 1));
    EXPECT_TRUE(near(pixel(s, int(vp.x + vp.width - 5), int(vp.y + vp.height - 5)), desk, 1));
    move(cursor);
    on_scroll(window, 0, 100);
    app->frame();
    EXPECT_DOUBLE_EQ(app->view().zoom(), ViewTransform::kMaxZoom);
    expect_framebuffer_shows_canvas(shot(), 7);
}

TEST_F(AppTest, FitAndActualPixelsShortcuts) {
    key(GLFW_KEY_1, kModCtrl);
    EXPECT_EQ(app->view().zoom(), 1.0);
    EXPECT_EQ(app->view().origin(), glm::round(app->view().origin()));
    const Screenshot s = shot();
    // At 100 % every window pixel is one image pixel.
    const ScreenRect vp = app->view().viewport();
    for (int y = int(vp.y); y < int(vp.y + vp.height); y += 13)
        for (int x = int(vp.x); x < int(vp.x + vp.width); x += 13) {
            if (app->view().image_rect().contains({x + 0.5, y + 0.5})) {
                ASSERT_TRUE(near(pixel(s, x, y), expected_at(x, y))) << x << "," << y;
            }
        }
    key(GLFW_KEY_0, kModCtrl);
    EXPECT_TRUE(app->view().fitted());
    EXPECT_DOUBLE_EQ(app->view().zoom(), app->view().fit_zoom());
}

TEST_F(AppTest, MiddleDragAndSpaceDragPan) {
    key(GLFW_KEY_1, kModCtrl);
    const Screenshot before = shot();
    const glm::dvec2 o = app->view().origin();
    drag(GLFW_MOUSE_BUTTON_MIDDLE, {700, 400}, {737, 377}, 5);
    EXPECT_EQ(app->view().origin(), o + glm::dvec2(37, -23));
    const Screenshot after = shot();
    // The picture moved by exactly the drag: compare the shifted framebuffers.
    for (int y = 200; y < 600; y += 7)
        for (int x = 500; x < 1100; x += 7)
            ASSERT_EQ(pixel(after, x + 37, y - 23), pixel(before, x, y)) << x << "," << y;
    // Space held turns the left button into a pan, and paints nothing.
    on_key(window, GLFW_KEY_SPACE, 0, GLFW_PRESS, 0);
    drag(GLFW_MOUSE_BUTTON_LEFT, {737, 377}, {700, 400}, 5);
    on_key(window, GLFW_KEY_SPACE, 0, GLFW_RELEASE, 0);
    app->frame();
    EXPECT_EQ(app->view().origin(), o);
    EXPECT_FALSE(app->document()->can_undo());
}

TEST_F(AppTest, AStrokePaintsUnderTheCursorAndUndoRedoRestore) {
    key(GLFW_KEY_1, kModCtrl);
    app->ui().brush.colour = {1, 0, 0};
    app->ui().brush.brush.radius = 6;
    key(GLFW_KEY_B, 0);
    const std::uint64_t uploaded = app->canvas_texture().uploaded_pixels();
    const glm::dvec2 a{650, 300}, b{900, 420};
    drag(GLFW_MOUSE_BUTTON_LEFT, a, b, 20);
    const Document& d = *app->document();
    EXPECT_EQ(d.operations().size(), 1u) << "one history entry per stroke";
    EXPECT_TRUE(d.can_undo());
    // Paint landed under the stroke...
    const glm::dvec2 mid = (a + b) / 2.0;
    for (const glm::dvec2 p : {a, mid, b}) {
        const glm::dvec2 q = app->view().screen_to_image(p);
        const Rgba c = d.canvas().at(int(q.x), int(q.y));
        EXPECT_NEAR(c.r, 1, 1e-3);
        EXPECT_NEAR(c.g, 0, 1e-3);
    }
    // ...and nowhere far from it.
    const glm::dvec2 far = app->view().screen_to_image({650, 500});
    EXPECT_EQ(d.canvas().at(int(far.x), int(far.y)), d.input().colour.at(int(far.x), int(far.y)));
    // Only the tiles under the stroke were uploaded, frame after frame.
    const std::uint64_t sent = app->canvas_texture().uploaded_pixels() - uploaded;
    EXPECT_GT(sent, 0u);
    EXPECT_LT(sent, 960u * 600u * 2u);
    Screenshot s = shot();
    EXPECT_TRUE(near(pixel(s, int(mid.x), int(mid.y)), {255, 0, 0}));
    expect_framebuffer_shows_canvas(s, 11);

    key(GLFW_KEY_Z, kModCtrl);
    EXPECT_EQ(d.canvas(), d.input().colour);
    s = shot();
    EXPECT_TRUE(near(pixel(s, int(mid.x), int(mid.y)), expected_at(int(mid.x), int(mid.y))));
    EXPECT_FALSE(near(pixel(s, int(mid.x), int(mid.y)), {255, 0, 0}, 30));

    key(GLFW_KEY_Z, kModCtrl | kModShift);
    const glm::dvec2 q = app->view().screen_to_image(mid);
    EXPECT_NEAR(d.canvas().at(int(q.x), int(q.y)).r, 1, 1e-3);
    EXPECT_TRUE(near(pixel(shot(), int(mid.x), int(mid.y)), {255, 0, 0}));
    key(GLFW_KEY_Z, kModCtrl);
    EXPECT_EQ(d.canvas(), d.input().colour);
}

/// The window pixels of `vp` that differ between `a` and `b`, described ("" when none).
std::string screen_difference(const Screenshot& a, const Screenshot& b, const ScreenRect& vp) {
    int n = 0;
    for (int y = int(vp.y); y < int(vp.y + vp.height); ++y)
        for (int x = int(vp.x); x < int(vp.x + vp.width); ++x)
            n += std::memcmp(a.at(x, y), b.at(x, y), 3) != 0;
    return n ? std::to_string(n) + " window pixels differ" : "";
}

TEST_F(AppTest, ThePartlyRedrawnViewShowsWhatAWholeRedrawShowsAtEveryZoom) {
    app->ui().brush.colour = {0.1f, 0.5f, 1};
    app->ui().brush.brush.radius = 5;
    key(GLFW_KEY_B, 0);
    const ScreenRect vp = app->view().viewport();
    const double viewport_px = vp.width * vp.height;
    // Fitted, reduced (from the mipmaps) and enlarged (nearest).
    for (const double steps : {0.0, -6.0, 5.0}) {
        SCOPED_TRACE("zoom steps " + std::to_string(steps));
        key(GLFW_KEY_0, kModCtrl);
        move(vp.centre());
        on_scroll(window, 0, steps);
        app->frame();
        app->frame();
        const std::uint64_t drawn = app->canvas_view().drawn_pixels();
        drag(GLFW_MOUSE_BUTTON_LEFT, vp.centre() - glm::dvec2(120, 40),
             vp.centre() + glm::dvec2(90, 60), 16);
        // The 18 frames of the stroke redrew the tiles of their dabs: less than a quarter of
        // the view each, where drawing it all would redraw all of it each frame.
        const double redrawn = double(app->canvas_view().drawn_pixels() - drawn);
        EXPECT_GT(redrawn, 0.0);
        EXPECT_LT(redrawn, 18 * viewport_px / 4);
        const Screenshot cached = shot();
        app->redraw_canvas();
        const Screenshot whole = shot();
        EXPECT_EQ(screen_difference(cached, whole, vp), "");
        if (steps > 0) {
            ASSERT_GT(app->view().zoom(), 1.0);
            expect_framebuffer_shows_canvas(whole, 7);
        }
    }
    key(GLFW_KEY_Z, kModCtrl);
    key(GLFW_KEY_Z, kModCtrl);
    key(GLFW_KEY_Z, kModCtrl);
    EXPECT_EQ(app->document()->canvas(), app->document()->input().colour);
}

TEST_F(AppTest, TheMipmapsOfTheCanvasFollowEachStroke) {
    app->ui().brush.colour = {1, 0.8f, 0};
    app->ui().brush.brush.radius = 9;
    key(GLFW_KEY_B, 0);
    const ScreenRect vp = app->view().viewport();
    move(vp.centre());
    on_scroll(window, 0, -5);
    app->frame();
    drag(GLFW_MOUSE_BUTTON_LEFT, vp.centre() - glm::dvec2(60, 20),
         vp.centre() + glm::dvec2(70, 30));
    // Each level must be the 2 × 2 mean of the one below it, from the canvas up.
    Plane<Rgba> below = app->document()->canvas();
    const CanvasTexture& texture = app->canvas_texture();
    glBindTexture(GL_TEXTURE_2D, texture.id());
    for (int level = 1; level <= 4; ++level) {
        Plane<Rgba> expected(std::max(1, below.width() / 2), std::max(1, below.height() / 2));
        for (int y = 0; y < expected.height(); ++y)
            for (int x = 0; x < expected.width(); ++x) {
                const Rgba a = below.at(2 * x, 2 * y), b = below.at(2 * x + 1, 2 * y);
                const Rgba c = below.at(2 * x, 2 * y + 1), d = below.at(2 * x + 1, 2 * y + 1);
                expected.at(x,
                            y) = {0.25f * (a.r + b.r + c.r + d.r), 0.25f * (a.g + b.g + c.g + d.g),
                                  0.25f * (a.b + b.b + c.b + d.b), 0.25f * (a.a + b.a + c.a + d.a)};
            }
        Plane<Rgba> shown(expected.width(), expected.height());
        glPixelStorei(GL_PACK_ALIGNMENT, 4);
        glGetTexImage(GL_TEXTURE_2D, level, GL_RGBA, GL_FLOAT, shown.data());
        EXPECT_EQ(difference(shown, expected), "") << "level " << level;
        below = std::move(expected);
    }
    key(GLFW_KEY_Z, kModCtrl);
}

TEST_F(AppTest, TheEraserBringsBackTheInput) {
    key(GLFW_KEY_1, kModCtrl);
    app->ui().brush.colour = {0, 0, 1};
    drag(GLFW_MOUSE_BUTTON_LEFT, {700, 350}, {850, 350});
    const Document& d = *app->document();
    ASSERT_NE(d.canvas(), d.input().colour);
    key(GLFW_KEY_E, 0);
    EXPECT_EQ(app->ui().brush.tool, Tool::Eraser);
    key(GLFW_KEY_RIGHT_BRACKET, 0);
    key(GLFW_KEY_RIGHT_BRACKET, 0);
    EXPECT_FLOAT_EQ(app->ui().brush.brush.radius, 12 * kBrushSizeStep * kBrushSizeStep);
    app->ui().brush.brush.hardness = 1;
    drag(GLFW_MOUSE_BUTTON_LEFT, {690, 350}, {860, 350}, 30);
    // Not bit-exact: on its anti-aliased rim the eraser blends the input with itself,
    // U·(1 − k) + U·k, which rounds in the last place.
    EXPECT_LT(max_difference(d.canvas(), d.input().colour), 1e-6f)
        << difference(d.canvas(), d.input().colour);
    key(GLFW_KEY_Z, kModCtrl);
    key(GLFW_KEY_Z, kModCtrl);
    EXPECT_EQ(d.canvas(), d.input().colour);
    EXPECT_FALSE(d.can_undo());
}

TEST_F(AppTest, AFileThatFailsToLoadKeepsTheDocument) {
    const Document* before = app->document();
    const char* paths[] = {"/nonexistent/missing.epix.exr"};
    on_drop(window, 1, paths);
    ASSERT_TRUE(app->run_until_idle());
    EXPECT_EQ(app->document(), before);
    EXPECT_EQ(app->document()->canvas(), app->document()->input().colour);
    EXPECT_TRUE(app->status_is_error());
    EXPECT_NE(app->status().find("missing.epix.exr"), std::string::npos) << app->status();
    EXPECT_EQ(app->ui().error_popup, app->status());
    app->frame();
    EXPECT_TRUE(app->ui().error_popup_shown);
    // The modal holds the mouse: a drag over the canvas paints nothing.
    drag(GLFW_MOUSE_BUTTON_LEFT, {700, 350}, {850, 350});
    EXPECT_FALSE(app->document()->can_undo());
    // Enter dismisses it, through ImGui's keyboard path.
    key(GLFW_KEY_ENTER, 0);
    app->frame();
    EXPECT_FALSE(app->ui().error_popup_shown);
    EXPECT_TRUE(app->ui().error_popup.empty());
    EXPECT_EQ(app->view().image_width(), 960);
}

TEST_F(AppTest, ADroppedFileReplacesTheDocument) {
    const auto dir = std::filesystem::temp_directory_path() / "capriccio-gui-test";
    std::filesystem::create_directories(dir);
    const auto file = dir / "boxes.epix.exr";
    save_epix(render_sample_scene("boxes", {.width = 320, .height = 200}), file);
    const std::string path = file.string();
    const char* paths[] = {path.c_str()};
    on_drop(window, 1, paths);
    ASSERT_TRUE(app->run_until_idle());
    ASSERT_TRUE(app->document());
    EXPECT_FALSE(app->status_is_error()) << app->status();
    EXPECT_EQ(app->document()->canvas().width(), 320);
    EXPECT_EQ(app->document_source().path, file);
    EXPECT_TRUE(app->view().fitted());
    EXPECT_EQ(app->view().image_width(), 320);
    ASSERT_TRUE(app->geometry());
    EXPECT_EQ(app->geometry()->width(), 320);
    expect_framebuffer_shows_canvas(shot(), 17);
}

TEST_F(AppTest, InspectionViewsShowWhatThePixelsKnow) {
    const Document& d = *app->document();
    const Geometry* g = app->geometry();
    ASSERT_TRUE(g);
    for (ViewMode mode : {ViewMode::Depth, ViewMode::Materials, ViewMode::Normals, ViewMode::Planes,
                          ViewMode::Edges}) {
        SCOPED_TRACE(std::string(view_mode_label(mode)));
        app->ui().view_mode = mode;
        const Screenshot s = shot();
        const Plane<Rgba> expected = view_mode_image(mode, d.input(), d.depth(), d.material(), g);
        expect_framebuffer_shows(s, 19, expected, true);
    }
    app->ui().view_mode = ViewMode::Colour;
    expect_framebuffer_shows_canvas(shot(), 41);
}

/// An RGB PNG as 8-bit pixels; empty when it cannot be read.
struct Png {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb{};
    Rgb8 at(int x, int y) const {
        const std::size_t i = (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3;
        return {rgb[i], rgb[i + 1], rgb[i + 2]};
    }
};

Png read_png(const std::filesystem::path& path) {
    Png png;
    auto in = OIIO::ImageInput::open(path.string());
    if (!in)
        return png;
    png.width = in->spec().width;
    png.height = in->spec().height;
    png.rgb.resize(std::size_t(png.width) * std::size_t(png.height) * 3);
    if (!in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, png.rgb.data()))
        png.rgb.clear();
    return png;
}

std::filesystem::path scratch() {
    const auto dir = std::filesystem::temp_directory_path() / "capriccio-gui-test";
    std::filesystem::create_directories(dir);
    return dir;
}

TEST_F(AppTest, ToolboxControlsAnswerClicksThroughTheInputPath) {
    auto click = [&](const std::string& label) {
        ASSERT_TRUE(app->ui().widgets.count(label)) << label;
        move(app->ui().widgets.at(label).centre());
        on_mouse_button(window, GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, 0);
        app->frame();
        on_mouse_button(window, GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, 0);
        app->frame();
    };
    click("100%");
    EXPECT_EQ(app->view().zoom(), 1.0);
    click("Eraser (E)");
    EXPECT_EQ(app->ui().brush.tool, Tool::Eraser);
    click("Brush (B)");
    EXPECT_EQ(app->ui().brush.tool, Tool::Brush);
    click("Fit");
    EXPECT_TRUE(app->view().fitted());
    EXPECT_FALSE(app->document()->can_undo()) << "a click on the toolbox painted";
}

TEST_F(AppTest, TheFillToolFillsTheLockedMaterialWithTheChosenEffect) {
    auto click = [&](glm::dvec2 at) {
        move(at);
        on_mouse_button(window, GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, 0);
        app->frame();
        on_mouse_button(window, GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, 0);
        app->frame();
    };
    ASSERT_TRUE(app->ui().widgets.count("Fill (F)"));
    click(app->ui().widgets.at("Fill (F)").centre());
    ASSERT_EQ(app->ui().brush.tool, Tool::Fill);
    ASSERT_TRUE(app->ui().widgets.count("effect:colour"));
    click(app->ui().widgets.at("effect:colour").centre());
    EXPECT_EQ(app->ui().brush.effect, "colour");
    app->ui().brush.colour = {0, 1, 0};
    app->ui().brush.locks.material = true;
    const glm::dvec2 street = app->view().image_to_screen({480.5, 560.5});
    click(street);
    ASSERT_TRUE(app->run_until_idle()); // the fill runs on a worker thread
    const Document& d = *app->document();
    ASSERT_EQ(d.operations().size(), 1u);
    const std::uint32_t material = d.material().at(480, 560);
    std::size_t filled = 0;
    for (int y = 0; y < d.canvas().height(); ++y)
        for (int x = 0; x < d.canvas().width(); ++x) {
            const bool changed = !(d.canvas().at(x, y) == d.input().colour.at(x, y));
            filled += changed;
            if (d.material().at(x, y) != material) {
                ASSERT_FALSE(changed) << "paint off the locked material at " << x << "," << y;
            }
        }
    EXPECT_GT(filled, 10000u);
    const Screenshot s = shot();
    EXPECT_TRUE(near(pixel(s, int(street.x), int(street.y)), {0, 255, 0}));
    expect_framebuffer_shows_canvas(s, 13);
    key(GLFW_KEY_Z, kModCtrl);
    EXPECT_EQ(d.canvas(), d.input().colour);
    key(GLFW_KEY_B, 0);
}

TEST_F(AppTest, AClickOnAPresetTakesItsWholeToolSetting) {
    ToolPreset p;
    p.name = "Blue multiply";
    p.help = "a test preset";
    p.colour = {0, 0, 1};
    p.brush.radius = 33;
    p.paint = {.mode = paint::PaintMode::Multiply, .locks = {.material = true}};
    const auto file = scratch() / "presets.json";
    save_palette({.name = "Test", .presets = {p}}, file);
    app->load_palette(file);
    app->frame();
    ASSERT_TRUE(app->ui().widgets.count("preset:Blue multiply"));
    const glm::dvec2 at = app->ui().widgets.at("preset:Blue multiply").centre();
    move(at);
    on_mouse_button(window, GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, 0);
    app->frame();
    on_mouse_button(window, GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, 0);
    app->frame();
    EXPECT_EQ(app->ui().brush.mode, paint::PaintMode::Multiply);
    EXPECT_TRUE(app->ui().brush.locks.material);
    EXPECT_EQ(app->ui().brush.brush.radius, 33);
    EXPECT_EQ(app->ui().brush.colour, (Rgb{0, 0, 1}));
    EXPECT_FALSE(app->document()->can_undo()) << "a click on a preset painted";
    // A broken palette leaves the app working, without presets, saying why.
    std::ofstream(scratch() / "broken.json") << "{\"capriccio_palette\": 1, \"presets\": 3}";
    app->load_palette(scratch() / "broken.json");
    app->frame();
    EXPECT_TRUE(app->ui().palette.presets.empty());
    EXPECT_EQ(app->ui().palette_label.rfind("No presets: ", 0), 0u) << app->ui().palette_label;
    app->load_palette(std::filesystem::path(CAPRICCIO_SOURCE_DIR) / "brushes" /
                      "default.palette.json");
}

TEST_F(AppTest, ARightDragTrainsTheHatchingAngle) {
    app->ui().brush.effect = "hatching";
    drag(GLFW_MOUSE_BUTTON_RIGHT, {700, 400}, {700, 300}); // straight up: 90 degrees
    EXPECT_DOUBLE_EQ(app->ui().brush.effect_params["hatching"].number("angle"), 90.0);
    EXPECT_FALSE(app->document()->can_undo()) << "training painted";
}

TEST_F(AppTest, ScriptModeWritesTheScreenshot) {
    const auto out = scratch() / "smoke.png";
    std::filesystem::remove(out);
    const std::string command = std::string("\"") + CAPRICCIO_APP + "\" --script \"" +
                                CAPRICCIO_SOURCE_DIR + "/tests/gui/scripts/smoke.script\"" +
                                " --screenshot \"" + out.string() + "\"";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    const Png png = read_png(out);
    ASSERT_EQ(png.width, 1280);
    ASSERT_EQ(png.height, 800);
    ASSERT_FALSE(png.rgb.empty());
    // The script painted with the default brush from (700, 300) to (900, 360) at 100 %.
    const BrushState brush;
    const Rgb8 paint = srgb8({brush.colour.r, brush.colour.g, brush.colour.b, 1});
    EXPECT_TRUE(near(png.at(800, 330), paint));
    // Far from the stroke, the sample as this app shows it (same layout, same 100 % view).
    key(GLFW_KEY_1, kModCtrl);
    EXPECT_TRUE(near(png.at(700, 500), expected_at(700, 500)));
}

TEST_F(AppTest, RealXEventsClickPaintAndUndo) {
    if (std::system("command -v xdotool > /dev/null 2>&1") != 0)
        GTEST_SKIP() << "xdotool is not installed";
    // The other process draws the same toolbox: its 100% button is where ours is.
    app->frame();
    const glm::dvec2 button = app->ui().widgets.at("100%").centre();
    const BrushState brush;
    const Rgb8 paint = srgb8({brush.colour.r, brush.colour.g, brush.colour.b, 1});
    key(GLFW_KEY_1, kModCtrl); // what the click does, so that expected_at() applies
    for (const int undo : {0, 1}) {
        SCOPED_TRACE(undo ? "with Ctrl+Z" : "without Ctrl+Z");
        const auto out = scratch() / ("xdotool-" + std::to_string(undo) + ".png");
        std::filesystem::remove(out);
        const std::string command =
            std::string("bash \"") + CAPRICCIO_SOURCE_DIR + "/tests/gui/xdotool_stroke.sh\" \"" +
            CAPRICCIO_APP + "\" \"" + out.string() + "\" " + std::to_string(undo) + " " +
            std::to_string(int(button.x)) + " " + std::to_string(int(button.y));
        // Our own window hides meanwhile, so that it cannot take the other's pointer events.
        glfwHideWindow(window);
        const int status = std::system(command.c_str());
        glfwShowWindow(window);
        app->frame();
        ASSERT_EQ(status, 0) << command;
        const Png png = read_png(out);
        ASSERT_EQ(png.width, 1280);
        ASSERT_FALSE(png.rgb.empty());
        // The click made it 100 %: the picture matches ours pixel for pixel away from the stroke.
        const ScreenRect r = app->view().image_rect();
        const ScreenRect stroke{680, 280, 240, 100};
        int mismatches = 0, checked = 0;
        for (int y = int(r.y); y < int(r.y + r.height); y += 17)
            for (int x = int(r.x); x < int(r.x + r.width); x += 17) {
                if (stroke.contains({x, y}))
                    continue;
                mismatches += !near(png.at(x, y), expected_at(x, y));
                ++checked;
            }
        EXPECT_GT(checked, 1000);
        EXPECT_EQ(mismatches, 0);
        // The stroke is there, or Ctrl+Z took it away.
        if (undo)
            EXPECT_TRUE(near(png.at(800, 330), expected_at(800, 330)));
        else
            EXPECT_TRUE(near(png.at(800, 330), paint));
    }
}

// ---- The modelling tools, the history panel, the toolbox's height, the frame time -----------

/// The colour, depth and material of a document: what an undo must restore byte for byte.
struct ModelBytes {
    Plane<Rgba> canvas;
    Plane<float> depth;
    Plane<std::uint32_t> material;
    bool operator==(const ModelBytes&) const = default;
};

ModelBytes model_bytes(const Document& d) {
    return {d.canvas(), d.depth(), d.material()};
}

class ModelToolTest : public AppTest {
protected:
    void click(glm::dvec2 at) {
        move(at);
        on_mouse_button(window, GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, 0);
        app->frame();
        on_mouse_button(window, GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, 0);
        app->frame();
    }
    void click_widget(const std::string& label) {
        ASSERT_TRUE(app->ui().widgets.count(label)) << label;
        click(app->ui().widgets.at(label).centre());
    }
    void open_sample(const std::string& name) {
        open_letting_changes_go({.kind = CommandKind::OpenSample, .argument = name});
        ASSERT_TRUE(app->run_until_idle());
        ASSERT_TRUE(app->run_until_idle());
        ASSERT_TRUE(app->document() && app->document()->geometry());
        key(GLFW_KEY_0, kModCtrl);
    }
    glm::dvec2 screen_of(int x, int y) const {
        return app->view().image_to_screen({x + 0.5, y + 0.5});
    }
};

TEST_F(ModelToolTest, ACutOutIsPreviewedMovedScaledRotatedCommittedBehindABoxAndUndone) {
    open_sample("boxes");
    const Document& d = *app->document();
    const EPix& in = d.input();
    const std::uint32_t block = in.objects.find("Block");
    ASSERT_NE(block, 0u);
    // C selects the tool; a click on the toolbox chooses the project's tree (8 m).
    key(GLFW_KEY_C, 0);
    ASSERT_EQ(app->ui().brush.tool, Tool::Cutout);
    app->frame();
    click_widget("cutout:Tree");
    ASSERT_TRUE(app->cutout_tool().cutout());
    const model::Cutout& tree = *app->cutout_tool().cutout();
    EXPECT_EQ(tree.name, "Tree");
    EXPECT_EQ(tree.height_m, 8.0);

    // The ground pixel where the standing tree passes behind the block over the most of its
    // opaque pixels.
    const model::ModelView view = model::model_view(d);
    int best_x = -1, best_y = -1, best_hidden = 0;
    for (int y = 4; y < in.height(); y += 8)
        for (int x = 4; x < in.width(); x += 8) {
            const std::uint32_t m = d.material().at(x, y);
            const std::string ground = m ? d.materials().entry(m).name : "";
            if (ground != "Ground" && ground != "Paving" && ground != "Street")
                continue;
            const glm::dvec2 at{x + 0.5, y + 0.5};
            const model::CutoutFrame f =
                model::cutout_frame(view, tree, cutout_placement(app->ui().cutout, at, in.units));
            const model::WorldPlane card{f.normal, glm::dot(f.normal, f.anchor)};
            int hidden = 0;
            for (int j = f.bounds.y0; j < f.bounds.y1; j += 2)
                for (int i = f.bounds.x0; i < f.bounds.x1; i += 2) {
                    if (in.object->at(i, j) != block)
                        continue;
                    const double z = model::plane_depth(in.camera, card, i, j);
                    if (!(z > d.depth().at(i, j)))
                        continue;
                    const glm::dvec3 q = in.camera.pixel_centre_world(i, j, z) - f.anchor;
                    const double u = f.origin_u + glm::dot(q, f.right) / f.units_per_pixel;
                    const double v = f.origin_v - glm::dot(q, f.up) / f.units_per_pixel;
                    const int pu = int(u), pv = int(v);
                    hidden += tree.image.contains(pu, pv) && tree.image.at(pu, pv).a > 0.9f;
                }
            if (hidden > best_hidden) {
                best_hidden = hidden;
                best_x = x;
                best_y = y;
            }
        }
    ASSERT_GT(best_hidden, 50) << "no ground pixel where the tree stands behind the block";
    const ModelBytes before = model_bytes(d);

    // A click starts the live preview: the window shows it, the document is untouched.
    const glm::dvec2 at = screen_of(best_x, best_y);
    click(at);
    ASSERT_TRUE(app->cutout_tool().active()) << app->status();
    EXPECT_TRUE(app->ui().cutout.previewing);
    EXPECT_TRUE(model_bytes(d) == before);
    const Rect shown = app->cutout_tool().bounds();
    ASSERT_FALSE(shown.empty());
    Screenshot s = shot();
    expect_framebuffer_shows(s, 7, app->cutout_tool().preview(), false);
    int previewed = 0;
    for (int y = shown.y0; y < shown.y1; ++y)
        for (int x = shown.x0; x < shown.x1; ++x)
            previewed += !(app->cutout_tool().preview().at(x, y) == d.canvas().at(x, y));
    EXPECT_GT(previewed, 500);

    // The wheel over it scales it, about its foot.
    move(screen_of((shown.x0 + shown.x1) / 2, (shown.y0 + shown.y1) / 2));
    on_scroll(window, 0, 2);
    app->frame();
    EXPECT_NEAR(app->ui().cutout.scale, 1.21, 1e-4);
    const Rect bigger = app->cutout_tool().bounds();
    EXPECT_GT(bigger.width(), shown.width() * 1.1);
    if (bigger.y0 > 0 && shown.y0 > 0) { // not cut by the top of the picture
        EXPECT_NEAR(double(bigger.height()) / shown.height(), 1.21, 0.06);
    }
    on_scroll(window, 0, -2);
    app->frame();
    EXPECT_NEAR(app->ui().cutout.scale, 1.0, 1e-4);
    // R rotates it; Shift+R back.
    key(GLFW_KEY_R, 0);
    EXPECT_EQ(app->ui().cutout.rotation_deg, 5.0f);
    key(GLFW_KEY_R, kModShift);
    EXPECT_EQ(app->ui().cutout.rotation_deg, 0.0f);
    // A drag moves it with the cursor, then back.
    const double zoom = app->view().zoom();
    const glm::dvec2 anchor = app->cutout_tool().anchor();
    drag(GLFW_MOUSE_BUTTON_LEFT, at, at + glm::dvec2{40, 0}, 8);
    EXPECT_NEAR(app->cutout_tool().anchor().x - anchor.x, 40 / zoom, 1e-6);
    EXPECT_NEAR(app->cutout_tool().anchor().y, anchor.y, 1e-6);
    EXPECT_NE(app->cutout_tool().bounds(), shown);
    drag(GLFW_MOUSE_BUTTON_LEFT, at + glm::dvec2{40, 0}, at, 8);
    EXPECT_NEAR(app->cutout_tool().anchor().x, anchor.x, 1e-6);
    EXPECT_EQ(app->cutout_tool().bounds(), shown);
    EXPECT_TRUE(model_bytes(d) == before) << "the preview changed the document";

    // Enter commits one operation: the tree is in the model, hidden behind the block. The
    // card's frame, on the model as it is before the commit, says where it is behind.
    const model::CutoutFrame card_frame = model::cutout_frame(
        view, tree, cutout_placement(app->ui().cutout, app->cutout_tool().anchor(), in.units));
    const model::WorldPlane card{card_frame.normal, glm::dot(card_frame.normal, card_frame.anchor)};
    key(GLFW_KEY_ENTER, 0);
    EXPECT_FALSE(app->cutout_tool().active());
    const std::vector<Operation> ops = d.operations();
    ASSERT_EQ(ops.size(), 1u);
    EXPECT_EQ(ops[0].kind, OperationKind::PlaceCutout);
    EXPECT_NEAR(ops[0].placement.x, best_x + 0.5, 1e-3);
    EXPECT_NEAR(ops[0].placement.y, best_y + 0.5, 1e-3);
    const std::uint32_t tree_id = d.materials().find("Tree");
    ASSERT_NE(tree_id, 0u);
    int tree_pixels = 0, box_pixels = 0, hidden = 0;
    for (int y = 0; y < in.height(); ++y)
        for (int x = 0; x < in.width(); ++x) {
            tree_pixels += d.material().at(x, y) == tree_id;
            if (in.object->at(x, y) != block)
                continue;
            // Block pixels nearer than the tree's card, or outside it, are left as they were.
            const double z = model::plane_depth(in.camera, card, x, y);
            const bool inside = x >= card_frame.bounds.x0 && x < card_frame.bounds.x1 &&
                                y >= card_frame.bounds.y0 && y < card_frame.bounds.y1;
            if (inside && !(z > before.depth.at(x, y)))
                continue;
            ++box_pixels;
            hidden += inside;
            ASSERT_EQ(d.canvas().at(x, y), before.canvas.at(x, y)) << x << "," << y;
            ASSERT_EQ(d.depth().at(x, y), before.depth.at(x, y)) << x << "," << y;
            ASSERT_EQ(d.material().at(x, y), before.material.at(x, y)) << x << "," << y;
        }
    EXPECT_GT(hidden, 200) << "block pixels in front of the tree's card";
    EXPECT_GT(box_pixels, 1000);
    EXPECT_GT(tree_pixels, 500);
    s = shot();
    expect_framebuffer_shows_canvas(s, 7);
    EXPECT_NE(app->history().applied().back().find("Cut-out Tree: upright"), std::string::npos);

    // One undo restores every byte of colour, depth and material; redo brings it back.
    key(GLFW_KEY_Z, kModCtrl);
    EXPECT_TRUE(model_bytes(d) == before);
    expect_framebuffer_shows_canvas(shot(), 7);
    key(GLFW_KEY_Z, kModCtrl | kModShift);
    EXPECT_EQ(d.materials().find("Tree"), tree_id);
    EXPECT_FALSE(model_bytes(d) == before);
    key(GLFW_KEY_Z, kModCtrl);
    EXPECT_TRUE(model_bytes(d) == before);
}

TEST_F(ModelToolTest, EscapeCancelsThePreviewAndTheCanvasShowsAgain) {
    key(GLFW_KEY_C, 0);
    app->execute({.kind = CommandKind::LoadCutout,
                  .argument = std::string(CAPRICCIO_SOURCE_DIR) + "/samples/cutouts/person.png"});
    ASSERT_TRUE(app->cutout_tool().cutout());
    EXPECT_EQ(app->cutout_tool().cutout()->name, "Person");
    const Document& d = *app->document();
    const ModelBytes before = model_bytes(d);
    // A click on the sky places nothing and says why.
    click(screen_of(480, 3));
    EXPECT_FALSE(app->cutout_tool().active());
    EXPECT_TRUE(app->status_is_error());
    click(screen_of(480, 560)); // the street
    ASSERT_TRUE(app->cutout_tool().active()) << app->status();
    expect_framebuffer_shows(shot(), 5, app->cutout_tool().preview(), false);
    key(GLFW_KEY_ESCAPE, 0);
    EXPECT_FALSE(app->cutout_tool().active());
    EXPECT_TRUE(model_bytes(d) == before);
    EXPECT_FALSE(d.can_undo());
    expect_framebuffer_shows_canvas(shot(), 5);
}

TEST_F(ModelToolTest, TheZBufferBrushDemolishesExtendsAndLaysInPlanesAsTheCoreDoes) {
    const Document& d = *app->document();
    key(GLFW_KEY_D, 0);
    ASSERT_EQ(app->ui().brush.tool, Tool::DepthBrush);
    // A building pixel a stroke can cross: finite depth, not the street.
    const std::uint32_t street = d.materials().find("Street");
    int bx = -1, by = -1;
    for (int y = 150; y < 450 && bx < 0; y += 5)
        for (int x = 200; x < 760; x += 5) {
            bool ok = true;
            for (int i = -40; i <= 40 && ok; i += 4)
                ok = std::isfinite(d.depth().at(x + i, y)) && d.material().at(x + i, y) != 0 &&
                     d.material().at(x + i, y) != street;
            if (ok) {
                bx = x;
                by = y;
                break;
            }
        }
    ASSERT_GE(bx, 0) << "no building to demolish";
    const ModelBytes before = model_bytes(d);
    Document expected(d.input());
    attach_geometry(expected, std::make_shared<const Geometry>(*d.geometry()));

    // Demolition: a stroke through the input path pushes the building back to the sky.
    app->ui().brush.depth = {.mode = model::DepthBrushMode::Background, .radius = 6};
    drag(GLFW_MOUSE_BUTTON_LEFT, screen_of(bx - 30, by), screen_of(bx + 30, by), 12);
    std::vector<Operation> ops = d.operations();
    ASSERT_EQ(ops.size(), 1u);
    ASSERT_EQ(ops[0].kind, OperationKind::DepthStroke);
    EXPECT_EQ(ops[0].depth_stroke.mode, model::DepthBrushMode::Background);
    for (int i = -30; i <= 30; i += 10) {
        EXPECT_TRUE(std::isinf(d.depth().at(bx + i, by))) << i;
        EXPECT_EQ(d.material().at(bx + i, by), 0u) << i;
    }
    EXPECT_TRUE(std::isfinite(d.depth().at(bx, by + 20))) << "only under the brush";
    // The same operation on the same model in the core gives the same bytes.
    expected.apply(ops[0]);
    EXPECT_TRUE(model_bytes(d) == model_bytes(expected));
    expect_framebuffer_shows_canvas(shot(), 9);

    // New plane: two clicks pick a vertical plane through two street points, then it is
    // painted in over the building.
    app->ui().brush.depth = {.mode = model::DepthBrushMode::NewPlane, .radius = 5};
    app->ui().brush.depth_vertical = true;
    app->frame();
    int gy = 595;
    while (gy > 400 && (d.material().at(400, gy) != street || d.material().at(560, gy) != street))
        --gy;
    ASSERT_GT(gy, 400) << "no street row";
    click(screen_of(400, gy));
    click(screen_of(560, gy));
    ASSERT_EQ(app->ui().brush.depth.plane_points.size(), 2u);
    EXPECT_FALSE(d.can_redo());
    EXPECT_EQ(d.operations().size(), 1u) << "picking points painted";
    drag(GLFW_MOUSE_BUTTON_LEFT, screen_of(bx - 10, by + 30), screen_of(bx + 10, by + 30), 6);
    ops = d.operations();
    ASSERT_EQ(ops.size(), 2u);
    EXPECT_EQ(ops[1].depth_stroke.plane_points.size(), 2u);
    expected.apply(ops[1]);
    EXPECT_TRUE(model_bytes(d) == model_bytes(expected));
    EXPECT_EQ(d.materials().name_or_placeholder(d.material().at(bx, by + 30)), "New plane");
    EXPECT_NE(app->history().applied().back().find("Z-brush: new plane"), std::string::npos);

    // Undo restores every byte.
    key(GLFW_KEY_Z, kModCtrl);
    key(GLFW_KEY_Z, kModCtrl);
    EXPECT_TRUE(model_bytes(d) == before);
}

TEST_F(ModelToolTest, TheHistoryPanelListsOperationsAndAClickGoesBackToOne) {
    key(GLFW_KEY_1, kModCtrl);
    app->ui().brush.brush.radius = 5;
    app->ui().brush.colour = {0, 0, 1};
    const Document& d = *app->document();
    drag(GLFW_MOUSE_BUTTON_LEFT, {650, 300}, {800, 300}, 10);
    const Plane<Rgba> one = d.canvas();
    app->ui().brush.brush.radius = 9;
    drag(GLFW_MOUSE_BUTTON_LEFT, {650, 400}, {800, 400}, 10);
    const Plane<Rgba> two = d.canvas();
    app->frame();
    ASSERT_EQ(app->history().applied().size(), 2u);
    EXPECT_EQ(app->history().applied()[0].rfind("Stroke: colour, gouache, 5 px", 0), 0u)
        << app->history().applied()[0];
    EXPECT_EQ(app->history().applied()[1].rfind("Stroke: colour, gouache, 9 px", 0), 0u);
    // A click on "Opened" goes back to the input; on the second stroke, forward again; on the
    // first, back one.
    click_widget("history:0");
    EXPECT_EQ(difference(d.canvas(), d.input().colour), "");
    EXPECT_EQ(app->history().undone().size(), 2u);
    expect_framebuffer_shows_canvas(shot(), 11);
    click_widget("history:2");
    EXPECT_EQ(difference(d.canvas(), two), "");
    click_widget("history:1");
    EXPECT_EQ(difference(d.canvas(), one), "");
    EXPECT_EQ(app->history().undone().size(), 1u);
    expect_framebuffer_shows_canvas(shot(), 11);
    key(GLFW_KEY_Z, kModCtrl);
    EXPECT_EQ(difference(d.canvas(), d.input().colour), "");
}

TEST_F(ModelToolTest, TheToolboxNeedsNoScrollingAtTheDefaultWindowSize) {
    ASSERT_EQ(app->layout().toolbox.height + app->layout().menu_bar.height +
                  app->layout().info_bar.height,
              800);
    for (int k : {GLFW_KEY_B, GLFW_KEY_E, GLFW_KEY_F, GLFW_KEY_C, GLFW_KEY_D}) {
        key(k, 0);
        app->frame();
        EXPECT_EQ(app->ui().toolbox_overflow, 0) << "tool key " << k;
    }
    app->ui().brush.depth.mode = model::DepthBrushMode::NewPlane;
    app->ui().cutout.shadow = true;
    key(GLFW_KEY_D, 0);
    app->frame();
    EXPECT_EQ(app->ui().toolbox_overflow, 0);
    key(GLFW_KEY_C, 0);
    app->frame();
    EXPECT_EQ(app->ui().toolbox_overflow, 0);
}

TEST_F(ModelToolTest, StrokesInProgressUploadOnlyTheirNewDabsAndTheFrameTimeIsMeasured) {
    key(GLFW_KEY_1, kModCtrl);
    app->ui().brush.brush.radius = 10;
    app->ui().brush.colour = {0.1f, 0.6f, 0.1f};
    const Document& d = *app->document();
    // A long stroke, one sample per frame, timed frame by frame.
    const glm::dvec2 a{560, 200}, b{1200, 560};
    const int steps = 120;
    move(a);
    // The frame time with nothing painted, for comparison (drawing the window alone).
    std::vector<double> idle;
    for (int i = 0; i < 30; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        app->frame();
        idle.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
    }
    std::sort(idle.begin(), idle.end());
    on_mouse_button(window, GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, 0);
    app->frame();
    std::vector<double> ms;
    std::vector<std::uint64_t> sent;
    for (int i = 1; i <= steps; ++i) {
        on_cursor_pos(window, a.x + (b.x - a.x) * i / steps, a.y + (b.y - a.y) * i / steps);
        const std::uint64_t up = app->canvas_texture().uploaded_pixels();
        const auto t0 = std::chrono::steady_clock::now();
        app->frame();
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
        sent.push_back(app->canvas_texture().uploaded_pixels() - up);
        if (i == steps / 2) {
            // Mid-stroke the window shows the canvas as painted so far (away from the cursor's
            // outline).
            const Screenshot s = app->capture_frame();
            const glm::dvec2 cursor = (a + b) / 2.0;
            int mismatches = 0, checked = 0;
            for (int y = 60; y < 740; y += 5)
                for (int x = 320; x < 1270; x += 5) {
                    if (!well_inside(x, y) || glm::length(glm::dvec2(x, y) - cursor) < 20)
                        continue;
                    ++checked;
                    mismatches += !near(pixel(s, x, y), expected_at(x, y));
                }
            EXPECT_GT(checked, 10000);
            EXPECT_EQ(mismatches, 0);
        }
    }
    on_mouse_button(window, GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, 0);
    app->frame();
    ASSERT_EQ(d.operations().size(), 1u);
    // Late in the stroke a frame uploads the tiles of its newest dabs, not the whole stroke
    // (which by then spans some 10 x 6 tiles).
    std::sort(sent.begin() + steps / 2, sent.end());
    const std::uint64_t late = sent[std::size_t(steps * 3 / 4)];
    EXPECT_LE(late, 6u * 64u * 64u) << "pixels uploaded by a late frame of the stroke";
    // The first and last 20 frames apart: each frame paints only its new dabs, so the later
    // frames of a long stroke should cost what the first ones do.
    auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
    };
    const double early = median({ms.begin(), ms.begin() + 20});
    const double later = median({ms.end() - 20, ms.end()});
    std::sort(ms.begin(), ms.end());
    std::printf("[ frame time ] painting a %dx%d canvas at 100%%: median %.2f ms, 90th "
                "percentile %.2f ms over %d frames; first 20 frames %.2f ms, last 20 %.2f ms; "
                "idle frames %.2f ms\n",
                d.canvas().width(), d.canvas().height(), ms[ms.size() / 2], ms[ms.size() * 9 / 10],
                steps, early, later, idle[idle.size() / 2]);
    expect_framebuffer_shows_canvas(shot(), 9);
    key(GLFW_KEY_Z, kModCtrl);
    EXPECT_EQ(difference(d.canvas(), d.input().colour), "");
}

TEST_F(ModelToolTest, AFillRunsBesideTheWindowWithProgressAndEscCancelsIt) {
    key(GLFW_KEY_F, 0);
    app->ui().brush.colour = {1, 0, 1};
    const Document& d = *app->document();
    const std::vector<Operation> redo_before = d.undone_operations();
    const glm::dvec2 street = screen_of(480, 560);
    // The click and Esc in the same frame: the fill starts, and is cancelled before it ends.
    move(street);
    on_mouse_button(window, GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, 0);
    on_key(window, GLFW_KEY_ESCAPE, 0, GLFW_PRESS, 0);
    app->frame();
    EXPECT_TRUE(app->filling());
    EXPECT_TRUE(app->busy());
    EXPECT_TRUE(app->ui().widgets.count("Cancel fill")) << "no progress window";
    on_mouse_button(window, GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, 0);
    on_key(window, GLFW_KEY_ESCAPE, 0, GLFW_RELEASE, 0);
    ASSERT_TRUE(app->run_until_idle());
    EXPECT_FALSE(app->filling());
    EXPECT_EQ(app->status(), "Fill cancelled");
    EXPECT_EQ(difference(d.canvas(), d.input().colour), "");
    EXPECT_FALSE(d.can_undo());
    EXPECT_EQ(d.undone_operations(), redo_before) << "a cancelled fill is no redo step";
    expect_framebuffer_shows_canvas(shot(), 13);
    // Without Esc it lands, and the window shows it.
    click(street);
    ASSERT_TRUE(app->run_until_idle());
    ASSERT_TRUE(d.can_undo());
    EXPECT_NE(app->status().find("Filled with colour in"), std::string::npos) << app->status();
    expect_framebuffer_shows_canvas(shot(), 13);
    key(GLFW_KEY_Z, kModCtrl);
    EXPECT_EQ(difference(d.canvas(), d.input().colour), "");
}

TEST_F(ModelToolTest, ATransparentPasteChangesOnlyTheMaterial) {
    key(GLFW_KEY_C, 0);
    app->frame();
    click_widget("cutout:Person");
    click_widget("Transparent");
    ASSERT_EQ(app->ui().cutout.colour, model::CutoutColour::Transparent);
    const Document& d = *app->document();
    const ModelBytes before = model_bytes(d);
    click(screen_of(480, 560));
    ASSERT_TRUE(app->cutout_tool().active()) << app->status();
    click_widget("Commit cut-out");
    EXPECT_FALSE(app->cutout_tool().active());
    ASSERT_EQ(d.operations().size(), 1u);
    const std::uint32_t person = d.materials().find("Person");
    ASSERT_NE(person, 0u);
    int owned = 0;
    for (std::uint32_t m : d.material().pixels())
        owned += m == person;
    EXPECT_GT(owned, 100);
    EXPECT_EQ(d.canvas(), before.canvas);
    EXPECT_EQ(d.depth(), before.depth);
    key(GLFW_KEY_Z, kModCtrl);
    EXPECT_TRUE(model_bytes(d) == before);
}

TEST_F(ModelToolTest, ThePerspectiveBrushCursorIsTheDiscLyingOnTheSurface) {
    app->ui().brush.brush.space = paint::BrushSpace::Perspective;
    app->ui().brush.brush.radius = 1.5f;
    const glm::dvec2 at{480.5, 540.5}; // the street, near the camera
    const glm::dvec2 cursor = app->view().image_to_screen(at);
    const Screenshot without = shot();
    move(cursor);
    const Screenshot s = app->capture_frame();
    const std::vector<glm::dvec2> outline = perspective_footprint(*app->document(), at, 1.5, 48);
    ASSERT_EQ(outline.size(), 48u);
    // The white outline (lighter than the picture without the cursor) is drawn along the
    // projected disc...
    auto light_near = [&](glm::dvec2 screen) {
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
                if (pixel(s, int(screen.x) + dx, int(screen.y) + dy)[0] >
                    pixel(without, int(screen.x) + dx, int(screen.y) + dy)[0] + 40)
                    return true;
        return false;
    };
    int drawn = 0;
    double half_width = 0, half_height = 0;
    for (const glm::dvec2& p : outline) {
        const glm::dvec2 q = app->view().image_to_screen(p);
        drawn += light_near(q);
        half_width = std::max(half_width, std::abs(q.x - cursor.x));
        half_height = std::max(half_height, std::abs(q.y - cursor.y));
    }
    EXPECT_GE(drawn, 44);
    // ...which lies flat on the street: where a circle of its width would reach above the
    // cursor there is street, not outline.
    ASSERT_LT(half_height, 0.7 * half_width);
    EXPECT_FALSE(light_near(cursor - glm::dvec2{0, 0.5 * (half_width + half_height)}));
    park_cursor();
}

TEST_F(ModelToolTest, ExtendingThePlaneUnderTheFirstPixelCarriesItsMaterialAndDepth) {
    const Document& d = *app->document();
    key(GLFW_KEY_D, 0);
    const std::uint32_t street = d.materials().find("Street");
    ASSERT_NE(street, 0u);
    // A column where the street meets a building face above it.
    int x = -1, top = -1;
    for (int cx = 300; cx < 700 && x < 0; cx += 10) {
        int y = 590;
        while (y > 300 && d.material().at(cx, y) == street)
            --y;
        if (y < 590 && y > 400 && std::isfinite(d.depth().at(cx, y - 15)) &&
            d.material().at(cx, y - 15) != street && d.material().at(cx, y - 15) != 0) {
            x = cx;
            top = y;
        }
    }
    ASSERT_GE(x, 0) << "no building standing on the street";
    const ModelBytes before = model_bytes(d);
    Document expected(d.input());
    attach_geometry(expected, std::make_shared<const Geometry>(*d.geometry()));
    app->ui().brush.depth = {.mode = model::DepthBrushMode::ExtendPlane, .radius = 4};
    drag(GLFW_MOUSE_BUTTON_LEFT, screen_of(x, top + 8), screen_of(x, top - 15), 8);
    const std::vector<Operation> ops = d.operations();
    ASSERT_EQ(ops.size(), 1u);
    EXPECT_EQ(ops[0].depth_stroke.mode, model::DepthBrushMode::ExtendPlane);
    // The street now runs on under where the building was: its material, farther away.
    EXPECT_EQ(d.material().at(x, top - 10), street);
    EXPECT_GT(d.depth().at(x, top - 10), before.depth.at(x, top - 10));
    expected.apply(ops[0]);
    EXPECT_TRUE(model_bytes(d) == model_bytes(expected));
    key(GLFW_KEY_Z, kModCtrl);
    EXPECT_TRUE(model_bytes(d) == before);
}

// ---- Files: save, save as, export, unsaved changes, autosave and recovery --------------------

class FileTest : public AppTest {
protected:
    void SetUp() override {
        AppTest::SetUp();
        dir = scratch() / "files";
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
    }
    /// Characters typed, as the keyboard's character callback reports them.
    void type(const std::string& text) {
        for (const char c : text)
            on_char(window, static_cast<unsigned char>(c));
        app->frame();
    }
    /// Ctrl+S (or Ctrl+Shift+S) into the Save As dialog, `path` typed over the suggestion, Enter.
    void save_through_dialog(const std::filesystem::path& path, int mods = kModCtrl) {
        key(GLFW_KEY_S, mods);
        app->frame();
        ASSERT_TRUE(app->ui().file_popup_open) << "no Save As dialog";
        type(path.string());
        key(GLFW_KEY_ENTER, 0);
        ASSERT_TRUE(app->run_until_idle());
    }
    void paint_stroke(glm::dvec2 from = {650, 300}, glm::dvec2 to = {900, 420}) {
        app->ui().brush.colour = {1, 0, 0};
        app->ui().brush.brush.radius = 6;
        key(GLFW_KEY_B, 0);
        drag(GLFW_MOUSE_BUTTON_LEFT, from, to, 20);
        app->frame(); // the journal and the title follow the finished stroke
    }
    std::string title() const { return app->title(); }
    std::filesystem::path dir;
};

TEST_F(FileTest, CtrlSAsksWhereTheFirstTimeThenSavesAndTheReopenedDocumentIsTheSame) {
    key(GLFW_KEY_1, kModCtrl);
    EXPECT_FALSE(app->dirty());
    paint_stroke();
    EXPECT_TRUE(app->dirty());
    EXPECT_NE(title().find("city (built-in sample) *"), std::string::npos) << title();
    const std::filesystem::path file = dir / "city.capriccio";
    save_through_dialog(file);
    EXPECT_FALSE(app->status_is_error()) << app->status();
    ASSERT_TRUE(std::filesystem::exists(file));
    EXPECT_FALSE(app->dirty());
    EXPECT_EQ(app->save_path(), file);
    EXPECT_EQ(title(), "Capriccio - city.capriccio") << "the document's name, no mark";
    EXPECT_EQ(app->journal(), journal_path(file)) << "autosave goes on beside the new file";
    const Plane<Rgba> painted = app->document()->canvas();

    // A second Ctrl+S writes straight to the file.
    paint_stroke({650, 450}, {800, 450});
    EXPECT_TRUE(app->dirty());
    key(GLFW_KEY_S, kModCtrl);
    app->frame();
    EXPECT_FALSE(app->ui().file_popup_open) << "the document has a file: no dialog";
    ASSERT_TRUE(app->run_until_idle());
    EXPECT_FALSE(app->dirty());
    const Plane<Rgba> twice = app->document()->canvas();

    // Opened again through File > Open (the same command), the canvas and the history are back.
    open_letting_changes_go({.kind = CommandKind::OpenSample, .argument = "boxes"});
    ASSERT_TRUE(app->run_until_idle());
    EXPECT_FALSE(std::filesystem::exists(journal_path(file))) << "a clean close keeps no journal";
    app->ui().show_open_dialog = true;
    app->frame();
    app->frame();
    type(file.string());
    key(GLFW_KEY_ENTER, 0);
    ASSERT_TRUE(app->run_until_idle());
    ASSERT_EQ(app->document_source().path, file) << app->status();
    EXPECT_TRUE(app->ui().recovery_question.empty()) << "nothing unsaved: nothing to recover";
    EXPECT_EQ(difference(app->document()->canvas(), twice), "");
    EXPECT_EQ(app->document()->operations().size(), 2u);
    EXPECT_FALSE(app->dirty());
    key(GLFW_KEY_1, kModCtrl);
    expect_framebuffer_shows_canvas(shot(), 13);
    // Undo survives the save: one step back is the first save's canvas, two the input.
    key(GLFW_KEY_Z, kModCtrl);
    EXPECT_EQ(difference(app->document()->canvas(), painted), "");
    EXPECT_TRUE(app->dirty());
    key(GLFW_KEY_Z, kModCtrl);
    EXPECT_EQ(app->document()->canvas(), app->document()->input().colour);
}

TEST_F(FileTest, PaintingGoesOnDuringASaveAndNothingIsLost) {
    paint_stroke();
    const Plane<Rgba> at_save = app->document()->canvas();
    const std::filesystem::path file = dir / "city.capriccio";
    app->execute({.kind = CommandKind::SaveAs, .argument = file.string()});
    EXPECT_TRUE(app->saving());
    // The save copied the document; this stroke lands while it is written (or just after).
    paint_stroke({650, 450}, {800, 450});
    EXPECT_EQ(app->document()->operations().size(), 2u) << "painting did not wait";
    ASSERT_TRUE(app->run_until_idle());
    EXPECT_FALSE(app->status_is_error()) << app->status();
    EXPECT_TRUE(app->dirty()) << "the second stroke is not in the file";
    EXPECT_NE(app->title().find(" *"), std::string::npos) << app->title();
    // The file has what was there when Save was chosen; the journal beside it the rest.
    EXPECT_EQ(difference(::capriccio::open_document(file)->canvas(), at_save), "");
    const RecoveredDocument r = recover_journal(journal_path(file));
    EXPECT_EQ(r.events, 1u);
    EXPECT_EQ(difference(r.document->canvas(), app->document()->canvas()), "");
    // Save As refuses to write a document over a picture.
    app->execute({.kind = CommandKind::SaveAs, .argument = (dir / "city.png").string()});
    app->frame();
    EXPECT_EQ(app->ui().error_title, "Could not save");
    EXPECT_FALSE(std::filesystem::exists(dir / "city.png"));
    key(GLFW_KEY_ESCAPE, 0);
    key(GLFW_KEY_Z, kModCtrl);
    key(GLFW_KEY_Z, kModCtrl);
}

TEST_F(FileTest, AFailingSaveSaysWhyAndLeavesTheDocumentDirtyAndTheFileAsItWas) {
    paint_stroke();
    const Plane<Rgba> canvas = app->document()->canvas();
    // A folder that does not exist (the tests run as root, for whom no folder is read-only).
    save_through_dialog(dir / "no such folder" / "city.capriccio");
    EXPECT_TRUE(app->status_is_error());
    EXPECT_NE(app->status().find("no such folder"), std::string::npos) << app->status();
    EXPECT_EQ(app->ui().error_popup, app->status());
    EXPECT_EQ(app->ui().error_title, "Could not save");
    app->frame();
    EXPECT_TRUE(app->ui().error_popup_shown);
    EXPECT_TRUE(app->dirty());
    EXPECT_TRUE(app->save_path().empty());
    EXPECT_EQ(app->document()->canvas(), canvas);
    key(GLFW_KEY_ENTER, 0);
    app->frame();
    EXPECT_FALSE(app->ui().error_popup_shown);

    // Saved once, then a save that cannot replace the file (a folder stands in its way of the
    // temporary's rename): the old file is still whole and opens.
    const std::filesystem::path file = dir / "city.capriccio";
    save_through_dialog(file);
    ASSERT_FALSE(app->dirty()) << app->status();
    const auto bytes = std::filesystem::file_size(file);
    paint_stroke({650, 450}, {800, 450});
    const std::filesystem::path blocked = dir / "blocked.capriccio";
    std::filesystem::create_directories(blocked / "occupied");
    save_through_dialog(blocked, kModCtrl | kModShift);
    EXPECT_TRUE(app->status_is_error()) << app->status();
    EXPECT_TRUE(app->dirty());
    EXPECT_EQ(app->save_path(), file) << "the document is still its old file";
    EXPECT_EQ(std::filesystem::file_size(file), bytes);
    EXPECT_TRUE(std::filesystem::is_directory(blocked / "occupied"));
    key(GLFW_KEY_ESCAPE, 0);
    key(GLFW_KEY_Z, kModCtrl);
    key(GLFW_KEY_Z, kModCtrl);
}

TEST_F(FileTest, QuitAndOpenWithUnsavedChangesAskSaveDiscardOrCancel) {
    paint_stroke();
    const Document* painted = app->document();
    // Quit: Esc cancels, the window stays open with its changes.
    key(GLFW_KEY_Q, kModCtrl);
    app->frame();
    EXPECT_FALSE(app->ui().unsaved_question.empty());
    EXPECT_FALSE(app->should_close());
    key(GLFW_KEY_ESCAPE, 0);
    app->frame();
    EXPECT_TRUE(app->ui().unsaved_question.empty());
    EXPECT_FALSE(app->should_close());
    EXPECT_TRUE(app->dirty());
    // Open (a dropped file): "Save" asks where, saves, then opens the file.
    const auto boxes = dir / "boxes.epix.exr";
    save_epix(render_sample_scene("boxes", {.width = 320, .height = 200}), boxes);
    const std::string path = boxes.string();
    const char* paths[] = {path.c_str()};
    on_drop(window, 1, paths);
    app->frame();
    EXPECT_EQ(app->document(), painted) << "nothing opens before the answer";
    ASSERT_FALSE(app->ui().unsaved_question.empty());
    ASSERT_TRUE(app->ui().widgets.count("Save changes"));
    const glm::dvec2 save = app->ui().widgets.at("Save changes").centre();
    move(save);
    on_mouse_button(window, GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, 0);
    app->frame();
    on_mouse_button(window, GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, 0);
    app->frame();
    app->frame();
    ASSERT_TRUE(app->ui().file_popup_open) << "a sample has no file yet: Save As";
    app->frame(); // the path field takes the keyboard focus
    const auto saved = dir / "city.capriccio";
    type(saved.string());
    key(GLFW_KEY_ENTER, 0);
    ASSERT_TRUE(app->run_until_idle());
    ASSERT_TRUE(std::filesystem::exists(saved)) << app->status() << " / " << app->ui().save_path;
    EXPECT_EQ(app->document_source().path, boxes) << app->status();
    EXPECT_EQ(::capriccio::open_document(saved)->operations().size(), 1u);
    // Quit again with changes: N lets them go and the window closes.
    paint_stroke({650, 400}, {800, 420});
    ASSERT_TRUE(app->dirty());
    key(GLFW_KEY_Q, kModCtrl);
    app->frame();
    EXPECT_FALSE(app->should_close());
    key(GLFW_KEY_N, 0);
    app->frame();
    EXPECT_TRUE(app->should_close());
    EXPECT_EQ(app->ui().brush.tool, Tool::Brush) << "N answered the question, not picked a tool";
    glfwSetWindowShouldClose(window, GLFW_FALSE);
    key(GLFW_KEY_Z, kModCtrl);
}

TEST_F(FileTest, TheWindowsCloseButtonAsksToo) {
    paint_stroke();
    // What the window manager's close button does.
    glfwSetWindowShouldClose(window, GLFW_TRUE);
    app->frame();
    EXPECT_FALSE(app->should_close()) << "the close is taken back";
    EXPECT_FALSE(app->ui().unsaved_question.empty());
    EXPECT_NE(app->ui().unsaved_question.find("quitting"), std::string::npos);
    key(GLFW_KEY_ESCAPE, 0);
    EXPECT_FALSE(app->should_close());
    EXPECT_TRUE(app->dirty());
    key(GLFW_KEY_Z, kModCtrl);
    // Without changes it closes at once.
    glfwSetWindowShouldClose(window, GLFW_TRUE);
    app->frame();
    EXPECT_TRUE(app->should_close());
    EXPECT_TRUE(app->ui().unsaved_question.empty());
    glfwSetWindowShouldClose(window, GLFW_FALSE);
}

TEST_F(FileTest, ExportWritesTheFormatItsExtensionNames) {
    key(GLFW_KEY_1, kModCtrl);
    paint_stroke();
    key(GLFW_KEY_E, kModCtrl | kModShift);
    app->frame();
    ASSERT_TRUE(app->ui().file_popup_open);
    EXPECT_NE(app->ui().export_path.find(".png"), std::string::npos) << app->ui().export_path;
    const auto png = dir / "city.png";
    type(png.string());
    key(GLFW_KEY_ENTER, 0);
    // The file is written on another thread: painting goes on, and the file holds the canvas
    // as it was when the export was asked for.
    app->ui().brush.colour = {0, 0, 1};
    drag(GLFW_MOUSE_BUTTON_LEFT, {650, 300}, {900, 420}, 20);
    ASSERT_TRUE(app->run_until_idle());
    EXPECT_FALSE(app->status_is_error()) << app->status();
    EXPECT_NE(app->status().find("Exported city.png"), std::string::npos) << app->status();
    const Png read = read_png(png);
    ASSERT_EQ(read.width, 960);
    ASSERT_EQ(read.height, 600);
    const glm::dvec2 q = glm::floor(app->view().screen_to_image({775, 360}));
    EXPECT_TRUE(near(read.at(int(q.x), int(q.y)), {255, 0, 0}));
    EXPECT_TRUE(near(srgb8(app->document()->canvas().at(int(q.x), int(q.y))), {0, 0, 255}));
    EXPECT_TRUE(near(read.at(5, 590), srgb8(app->document()->canvas().at(5, 590))));
    EXPECT_TRUE(app->dirty()) << "an export is not a save";
    // An extension no format has: the message, no file.
    app->execute({.kind = CommandKind::Export, .argument = (dir / "city.xyz").string()});
    ASSERT_TRUE(app->run_until_idle());
    EXPECT_EQ(app->ui().error_title, "Could not export");
    EXPECT_NE(app->status().find("xyz"), std::string::npos) << app->status();
    EXPECT_FALSE(std::filesystem::exists(dir / "city.xyz"));
    key(GLFW_KEY_ESCAPE, 0);
    key(GLFW_KEY_Z, kModCtrl); // the blue stroke
    key(GLFW_KEY_Z, kModCtrl); // the red one
}

TEST_F(FileTest, AKilledSessionIsRecoveredAsItWasOnScreenOrDiscarded) {
    // Another capriccio-app paints on a picture file and is killed (-9) while it runs on.
    const auto picture = dir / "city.epix.exr";
    save_epix(render_sample_scene("city", {.width = 960, .height = 600}), picture);
    const auto script = dir / "paint.script";
    const auto painted_png = dir / "painted.png";
    const auto pid_file = dir / "pid";
    {
        std::ofstream out(script);
        out << "wait\nkey ctrl+1\ndrag left 700 300 900 360 12\nmove 60 760\nframes 2\n"
            << "screenshot " << painted_png.string() << "\nframes 1000000000\n";
    }
    const std::string command = "\"" + std::string(CAPRICCIO_APP) + "\" \"" + picture.string() +
                                "\" --script \"" + script.string() +
                                "\" > /dev/null 2>&1 & echo $! > \"" + pid_file.string() + "\"";
    ASSERT_EQ(std::system(command.c_str()), 0);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!std::filesystem::exists(painted_png) && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    std::this_thread::sleep_for(std::chrono::milliseconds(500)); // the PNG written whole
    int pid = 0;
    std::ifstream(pid_file) >> pid;
    ASSERT_GT(pid, 0);
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    ASSERT_TRUE(std::filesystem::exists(painted_png)) << "the other app never painted";
    ASSERT_TRUE(std::filesystem::exists(journal_path(picture)));

    // Opened again: the question, and Recover gives the canvas that was on screen.
    app->execute({.kind = CommandKind::Open, .argument = picture.string()});
    ASSERT_TRUE(app->run_until_idle());
    ASSERT_FALSE(app->ui().recovery_question.empty()) << app->status();
    EXPECT_NE(app->ui().recovery_question.find("1 change"), std::string::npos)
        << app->ui().recovery_question;
    EXPECT_EQ(app->document()->canvas(), app->document()->input().colour) << "until the answer";
    ASSERT_TRUE(app->ui().widgets.count("Recover"));
    const glm::dvec2 recover = app->ui().widgets.at("Recover").centre();
    move(recover);
    on_mouse_button(window, GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, 0);
    app->frame();
    on_mouse_button(window, GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, 0);
    app->frame();
    ASSERT_TRUE(app->run_until_idle());
    EXPECT_TRUE(app->ui().recovery_question.empty());
    EXPECT_TRUE(app->dirty()) << "recovered work is not saved yet";
    ASSERT_EQ(app->document()->operations().size(), 1u);
    key(GLFW_KEY_1, kModCtrl);
    const Screenshot s = shot();
    const Png before = read_png(painted_png);
    ASSERT_EQ(before.width, s.width);
    ASSERT_EQ(before.height, s.height);
    const ScreenRect r = app->view().image_rect();
    int mismatches = 0, checked = 0;
    for (int y = int(r.y) + 1; y < int(r.y + r.height) - 1; y += 3)
        for (int x = int(r.x) + 1; x < int(r.x + r.width) - 1; x += 3) {
            mismatches += !near(pixel(s, x, y), before.at(x, y));
            ++checked;
        }
    EXPECT_GT(checked, 10000);
    EXPECT_EQ(mismatches, 0) << "of " << checked << " pixels";
    const BrushState brush;
    EXPECT_TRUE(
        near(pixel(s, 800, 330), srgb8({brush.colour.r, brush.colour.g, brush.colour.b, 1})));
    // The new journal holds the recovered work at once: another crash would lose nothing.
    const RecoveredDocument again = recover_journal(journal_path(picture));
    EXPECT_EQ(again.document->canvas(), app->document()->canvas());

    // Discard: the picture as it was, and the journal starts empty.
    const auto copy = dir / "journal.copy";
    std::filesystem::copy_file(journal_path(picture), copy);
    open_letting_changes_go({.kind = CommandKind::OpenSample, .argument = "city"});
    ASSERT_TRUE(app->run_until_idle());
    EXPECT_FALSE(std::filesystem::exists(journal_path(picture))) << "its changes were let go";
    std::filesystem::copy_file(copy, journal_path(picture));
    app->execute({.kind = CommandKind::Open, .argument = picture.string()});
    ASSERT_TRUE(app->run_until_idle());
    ASSERT_FALSE(app->ui().recovery_question.empty());
    app->execute({.kind = CommandKind::AnswerRecovery, .argument = "discard"});
    app->frame();
    EXPECT_EQ(app->document()->canvas(), app->document()->input().colour);
    EXPECT_FALSE(app->dirty());
    EXPECT_EQ(recover_journal(journal_path(picture)).events, 0u);
}

// File > Import model: the converter renders the model beside it while the window goes on, and
// the picture it wrote is opened; a second import never replaces the first; a missing or broken
// model is one message and the document stays; Cancel ends the converter and leaves no picture.
TEST_F(FileTest, ImportModelRendersItBesideTheModelAndOpensIt) {
    // The converter is the `capriccio` beside capriccio-app; this test binary lives elsewhere.
    const std::string search =
        std::filesystem::path(CAPRICCIO_APP).parent_path().string() + ":" + std::getenv("PATH");
    ::setenv("PATH", search.c_str(), 1);
    const std::filesystem::path models =
        std::filesystem::path(CAPRICCIO_SOURCE_DIR) / "samples" / "models";
    for (const char* f : {"courtyard.obj", "courtyard.mtl"})
        std::filesystem::copy_file(models / f, dir / f);
    const auto model = dir / "courtyard.obj";

    key(GLFW_KEY_I, kModCtrl);
    app->frame();
    ASSERT_TRUE(app->ui().file_popup_open) << "no Import dialog";
    app->ui().import_size[0] = 320;
    app->ui().import_size[1] = 200;
    type(model.string());
    key(GLFW_KEY_ENTER, 0);
    ASSERT_TRUE(app->run_until_idle());
    ASSERT_FALSE(app->status_is_error()) << app->status();
    EXPECT_EQ(app->document_source().path, dir / "courtyard.epix.exr");
    const Document& d = *app->document();
    EXPECT_EQ(d.canvas().width(), 320);
    EXPECT_EQ(d.canvas().height(), 200);
    for (const char* m : {"Paving", "Plaster", "Water"})
        EXPECT_NE(d.materials().find(m), 0u) << m;
    expect_framebuffer_shows_canvas(shot(), 11);

    app->execute({.kind = CommandKind::ImportModel, .argument = model.string()});
    ASSERT_TRUE(app->run_until_idle());
    EXPECT_EQ(app->document_source().path, dir / "courtyard-2.epix.exr");
    EXPECT_TRUE(std::filesystem::exists(dir / "courtyard.epix.exr"));

    const Document* before = app->document();
    app->execute({.kind = CommandKind::ImportModel, .argument = (dir / "absent.obj").string()});
    app->frame();
    EXPECT_TRUE(app->status_is_error());
    EXPECT_NE(app->ui().error_popup.find("absent.obj"), std::string::npos) << app->ui().error_popup;
    key(GLFW_KEY_ENTER, 0);
    app->frame();
    {
        std::ofstream broken(dir / "broken.obj");
        broken << "v 0 0 0\nf 1 2 3 4 5 6 7 8 9\n";
    }
    app->execute({.kind = CommandKind::ImportModel, .argument = (dir / "broken.obj").string()});
    ASSERT_TRUE(app->run_until_idle());
    EXPECT_TRUE(app->status_is_error()) << app->status();
    EXPECT_FALSE(app->ui().error_popup.empty());
    EXPECT_EQ(app->document(), before);
    EXPECT_FALSE(std::filesystem::exists(dir / "broken.epix.exr"));
    key(GLFW_KEY_ENTER, 0);
    app->frame();

    app->ui().import_size[0] = 3840;
    app->ui().import_size[1] = 2160;
    app->ui().import_shadows = true;
    app->execute({.kind = CommandKind::ImportModel, .argument = model.string()});
    EXPECT_TRUE(app->busy());
    key(GLFW_KEY_ESCAPE, 0);
    ASSERT_TRUE(app->run_until_idle());
    EXPECT_EQ(app->status(), "Import cancelled");
    EXPECT_EQ(app->document(), before);
    EXPECT_FALSE(std::filesystem::exists(dir / "courtyard-3.epix.exr"));
}

} // namespace
} // namespace capriccio::app
