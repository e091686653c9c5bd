// Edit > Tablet in a real window (under Xvfb), driven through the same GLFW callbacks as a
// mouse: the pressure curve's point dragged with the mouse shapes the pressure of a stroke made
// with a (mock) tablet through the app's whole tablet path (transport, reader thread, decoder,
// service, mapper, input queue, tool controller), is saved to the settings file and drawn where
// it was moved; a broken settings file is one message and the defaults.
#include "app.h"
#include "capriccio/tablet/pen_settings_file.h"
#include "curve_editor.h"
#include "glfw_callbacks.h"
#include "mock_pen.h"

#include <GLFW/glfw3.h>
#include <gtest/gtest.h>
#include <imgui.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>
#include <utility>

#include <unistd.h>

namespace capriccio::app {

/// The suite's App (gui_app_test.cpp); null without a window.
App* gui_test_app() noexcept;

namespace {

using namespace std::chrono_literals;

/// Reports the test hands over one at a time; a quiet tablet's timeouts between them.
struct ReportFeed {
    std::mutex mutex;
    std::condition_variable cv;
    std::deque<std::vector<std::uint8_t>> reports;

    void push(std::vector<std::uint8_t> r) {
        {
            std::lock_guard lock(mutex);
            reports.push_back(std::move(r));
        }
        cv.notify_all();
    }
    bool empty() {
        std::lock_guard lock(mutex);
        return reports.empty();
    }
};

class FedTransport final : public tablet::TabletTransport {
public:
    explicit FedTransport(std::shared_ptr<ReportFeed> feed) : m_feed(std::move(feed)) {}
    tablet::ReadResult read(std::span<std::uint8_t> buffer,
                            std::chrono::milliseconds timeout) override {
        std::unique_lock lock(m_feed->mutex);
        if (!m_feed->cv.wait_for(lock, timeout, [&] { return !m_feed->reports.empty(); }))
            return {tablet::ReadStatus::Timeout, 0};
        const std::vector<std::uint8_t> r = std::move(m_feed->reports.front());
        m_feed->reports.pop_front();
        const std::size_t n = std::min(buffer.size(), r.size());
        std::copy_n(r.begin(), n, buffer.begin());
        return {tablet::ReadStatus::Report, n};
    }

private:
    std::shared_ptr<ReportFeed> m_feed;
};

/// The mock tablet (tests/support/mock_pen.h), X in 0..1600 and Y in 0..1000: the tablet has
/// the window's 16:10 shape.
tablet::PenReportLayout layout() {
    return test::mock_pen_layout(1600, 1000, 1000);
}

constexpr double kPressureMax = 1000;

/// The report of the pen at window point `at` (the tablet covers the 1280 x 800 window).
std::vector<std::uint8_t> report(glm::dvec2 at, bool tip, int pressure) {
    const int x = int(std::lround(at.x / 1280 * 1600)), y = int(std::lround(at.y / 800 * 1000));
    return test::mock_pen_report(tip, true, x, y, pressure);
}

class FedBus final : public tablet::TabletBus {
public:
    explicit FedBus(std::shared_ptr<ReportFeed> feed) : m_feed(std::move(feed)) {}
    std::vector<tablet::TabletDeviceInfo> scan() override { return {info()}; }
    tablet::OpenedTablet open(const tablet::TabletDeviceInfo& d) override {
        return {.info = d,
                .transport = std::make_unique<FedTransport>(m_feed),
                .decoder = tablet::PenDecoder({layout()})};
    }
    bool watch(std::function<void(const tablet::TabletDeviceInfo&)>) override { return false; }
    static tablet::TabletDeviceInfo info() {
        return {.vid = 0x256C,
                .pid = 0x006D,
                .bus = 1,
                .address = 9,
                .name = "Mock Pen Tablet",
                .protocol = "hid"};
    }

private:
    std::shared_ptr<ReportFeed> m_feed;
};

/// A bus whose tablet refuses to open, as without the udev rule.
class RefusingBus final : public tablet::TabletBus {
public:
    std::vector<tablet::TabletDeviceInfo> scan() override { return {FedBus::info()}; }
    tablet::OpenedTablet open(const tablet::TabletDeviceInfo&) override {
        throw tablet::TabletOpenError(tablet::TabletOpenError::Reason::PermissionDenied,
                                      "LIBUSB_ERROR_ACCESS");
    }
    bool watch(std::function<void(const tablet::TabletDeviceInfo&)>) override { return false; }
};

using Rgb8 = std::array<int, 3>;

Rgb8 pixel(const Screenshot& s, glm::dvec2 at) {
    const std::uint8_t* p = s.at(int(at.x), int(at.y));
    return {p[0], p[1], p[2]};
}

/// The curve's handle colour (tablet_panel.cpp kHandle).
bool handle_colour(const Rgb8& c) {
    return std::abs(c[0] - 255) <= 3 && std::abs(c[1] - 160) <= 3 && std::abs(c[2] - 40) <= 3;
}

class TabletPanelTest : public ::testing::Test {
protected:
    void SetUp() override {
        app = gui_test_app();
        if (!app)
            GTEST_SKIP() << "no window";
        window = app->window_handle();
        ASSERT_TRUE(app->run_until_idle());
        ASSERT_TRUE(app->document());
        app->ui() = UiState{};
        dir = std::filesystem::temp_directory_path() /
              ("capriccio-gui-tablet-" + std::to_string(::getpid()));
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
        settings_file = dir / "capriccio" / "tablet.json";
        app->load_tablet_settings(settings_file); // none yet: the defaults
        // Two clicks a few frames apart are a double-click even where frames are slow
        // (software OpenGL, sanitizers).
        double_click_time = std::exchange(ImGui::GetIO().MouseDoubleClickTime, 2.0f);
        app->frame();
    }
    void TearDown() override {
        if (!app)
            return;
        // Leave the app as the other tests expect it: no paint, no tablet, no window open.
        while (app->document() && app->document()->can_undo())
            app->execute({.kind = CommandKind::Undo});
        app->tablet().use_bus(nullptr, "the tablet test is over");
        app->ui() = UiState{};
        app->load_tablet_settings({}); // as the suite starts: no settings file
        ImGui::GetIO().MouseDoubleClickTime = double_click_time;
        app->frame();
        std::filesystem::remove_all(dir);
    }

    void move(glm::dvec2 p) {
        on_cursor_pos(window, p.x, p.y);
        app->frame();
    }
    void press(int button) {
        on_mouse_button(window, button, GLFW_PRESS, 0);
        app->frame();
    }
    void release(int button) {
        on_mouse_button(window, button, GLFW_RELEASE, 0);
        app->frame();
    }
    void click(glm::dvec2 p, int button = GLFW_MOUSE_BUTTON_LEFT) {
        move(p);
        press(button);
        release(button);
    }
    void drag(glm::dvec2 from, glm::dvec2 to, int steps = 8) {
        move(from);
        press(GLFW_MOUSE_BUTTON_LEFT);
        for (int i = 1; i <= steps; ++i)
            move(from + (to - from) * (double(i) / steps));
        release(GLFW_MOUSE_BUTTON_LEFT);
    }
    ScreenRect widget(const std::string& label) {
        const auto it = app->ui().widgets.find(label);
        EXPECT_NE(it, app->ui().widgets.end()) << label << " is not drawn";
        return it == app->ui().widgets.end() ? ScreenRect{} : it->second;
    }
    /// Opens Edit > Tablet with the mouse, as a user does.
    void open_panel() {
        click(widget("menu:Edit").centre());
        app->frame();
        click(widget("menu:Tablet...").centre());
        ASSERT_TRUE(app->ui().show_tablet_panel);
        app->frame();
    }
    /// Runs frames until the reader thread has delivered every report fed and the app took them.
    void deliver(ReportFeed& feed) {
        for (int i = 0; i < 200 && !feed.empty(); ++i)
            std::this_thread::sleep_for(1ms);
        ASSERT_TRUE(feed.empty());
        std::this_thread::sleep_for(20ms); // the last report's sample reaches the queue
        app->frame();
        app->frame();
    }

    App* app = nullptr;
    GLFWwindow* window = nullptr;
    std::filesystem::path dir, settings_file;
    float double_click_time = 0;
};

TEST_F(TabletPanelTest, ADraggedCurvePointShapesThePenPressureAndIsSaved) {
    auto feed = std::make_shared<ReportFeed>();
    app->tablet().use_bus(std::make_unique<FedBus>(feed));
    open_panel();
    // The panel names the tablet in use and what it can do.
    ASSERT_EQ(app->tablet().active().size(), 1u);
    const ScreenRect plot = widget("tablet:curve");
    ASSERT_GT(plot.width, 100);
    const CurvePlot screen{plot};
    const auto at = [&](float x, float y) { return screen.to_screen({x, y}); };

    // The pen comes near first: the curve is edited while its tablet is in use.
    const ScreenRect image = app->view().image_rect();
    const glm::dvec2 start{image.x + image.width * 0.75, image.y + image.height * 0.5};
    ASSERT_FALSE(over_tablet_panel(app->ui(), start));
    feed->push(report(start, false, 0));
    deliver(*feed);
    ASSERT_TRUE(app->tablet().pen_pressure());

    // Drag the top-right point (1, 1) down to (1, 0.6), beyond the plot's right edge (it
    // clamps); then double-click adds (0.25, 0.8).
    drag(at(1, 1), at(1, 0.6f) + glm::dvec2(12, 0));
    ASSERT_EQ(app->tablet().settings().pressure_curve.points.size(), 2u);
    const paint::CurvePoint moved = app->tablet().settings().pressure_curve.points[1];
    EXPECT_FLOAT_EQ(moved.x, 1.0f);
    EXPECT_NEAR(moved.y, 0.6f, 1e-5);
    click(at(0.25f, 0.8f));
    click(at(0.25f, 0.8f));
    const paint::Curve curve = app->tablet().settings().pressure_curve;
    ASSERT_EQ(curve.points.size(), 3u) << "the double-click added no point";
    EXPECT_NEAR(curve.points[1].x, 0.25f, 1e-5);
    EXPECT_NEAR(curve.points[1].y, 0.8f, 1e-5);

    // Saved as it is now.
    const auto saved = tablet::read_pen_settings(settings_file);
    ASSERT_TRUE(saved);
    EXPECT_EQ(saved->pressure_curve, curve);

    // Drawn: the handles where the points are, none left where the moved one was.
    move({60, 760}); // over the toolbox: no point is highlighted
    const Screenshot before_pen = app->capture_frame();
    EXPECT_TRUE(handle_colour(pixel(before_pen, at(0.25f, 0.8f))));
    EXPECT_TRUE(handle_colour(pixel(before_pen, at(1, 0.6f) - glm::dvec2(1, 0))));
    EXPECT_FALSE(handle_colour(pixel(before_pen, at(1, 1) + glm::dvec2(-2, 2))));

    // A pen stroke on the canvas, right of the panel, at known raw pressures.
    const std::vector<int> pressures{100, 250, 400, 550, 850, 1000, 700};
    for (std::size_t i = 0; i < pressures.size(); ++i)
        feed->push(
            report(start + glm::dvec2(12.0 * double(i), 3.0 * double(i)), true, pressures[i]));
    deliver(*feed);
    // The live marker: the pen's pressure now (700 of 1000) on the curve, in the panel.
    ASSERT_TRUE(app->tablet().pen_pressure());
    EXPECT_FLOAT_EQ(*app->tablet().pen_pressure(), 0.7f);
    const Screenshot with_pen = app->capture_frame();
    const Rgb8 marker = pixel(with_pen, at(0.7f, curve(0.7f)));
    EXPECT_NEAR(marker[0], 90, 3);
    EXPECT_NEAR(marker[1], 200, 3);
    EXPECT_NEAR(marker[2], 255, 3);
    feed->push(report(start + glm::dvec2(100, 20), false, 0)); // lifted
    deliver(*feed);
    ASSERT_TRUE(app->document()->can_undo()) << "the pen painted nothing";
    const Operation stroke = app->document()->operations().back();
    ASSERT_EQ(stroke.kind, OperationKind::Stroke);
    // Every sample's pressure is the edited curve at the pen's: the press, the moves, the lift.
    std::vector<int> expected = pressures;
    expected.push_back(0);
    ASSERT_EQ(stroke.samples.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i)
        EXPECT_NEAR(stroke.samples[i].pressure, curve(float(expected[i] / kPressureMax)), 1e-6)
            << "sample " << i;
    // Not the identity: 0.1 gave 0.32, 1.0 gave 0.6.
    EXPECT_NEAR(stroke.samples[0].pressure, 0.32f, 1e-5);
    EXPECT_NEAR(stroke.samples[5].pressure, 0.6f, 1e-5);
}

TEST_F(TabletPanelTest, RightClickRemovesAPointResetRestoresAndButtonsBind) {
    open_panel();
    const CurvePlot screen{widget("tablet:curve")};
    const auto at = [&](float x, float y) { return screen.to_screen({x, y}); };
    click(at(0.5f, 0.2f));
    click(at(0.5f, 0.2f));
    ASSERT_EQ(app->tablet().settings().pressure_curve.points.size(), 3u);
    click(at(0.5f, 0.2f), GLFW_MOUSE_BUTTON_RIGHT);
    EXPECT_EQ(app->tablet().settings().pressure_curve, paint::Curve::identity());
    drag(at(0, 0), at(0.3f, 0.1f));
    EXPECT_NE(app->tablet().settings().pressure_curve, paint::Curve::identity());
    click(widget("tablet:reset").centre());
    EXPECT_EQ(app->tablet().settings().pressure_curve, paint::Curve::identity());
    // Side button 1 to pan, picked in its combo.
    click(widget("tablet:barrel1").centre());
    app->frame();
    // The combo's list opens below it: Train (right), Pan (middle), Paint (left).
    const ScreenRect combo = widget("tablet:barrel1");
    click({combo.x + 40, combo.y + combo.height * 2.5});
    EXPECT_EQ(app->tablet().settings().barrel1, tablet::PointerButton::Middle);
    click(widget("tablet:keep aspect").centre());
    EXPECT_FALSE(app->tablet().settings().keep_aspect);
    const auto saved = tablet::read_pen_settings(settings_file);
    ASSERT_TRUE(saved);
    EXPECT_EQ(saved->barrel1, tablet::PointerButton::Middle);
    EXPECT_FALSE(saved->keep_aspect);
    EXPECT_EQ(saved->pressure_curve, paint::Curve::identity());
    // A click on the panel over the canvas painted nothing.
    EXPECT_FALSE(app->document()->can_undo());
}

TEST_F(TabletPanelTest, ABrokenSettingsFileIsOneMessageAndTheDefaults) {
    std::filesystem::create_directories(settings_file.parent_path());
    std::ofstream(settings_file)
        << R"({"capriccio_tablet": 1, "pressure_curve": [[0.9, 0], [0.1, 1]]})";
    app->load_tablet_settings(settings_file);
    app->frame();
    const std::string message = app->ui().error_popup;
    EXPECT_NE(message.find(settings_file.string()), std::string::npos) << message;
    EXPECT_NE(message.find("x must increase"), std::string::npos) << message;
    EXPECT_TRUE(app->ui().error_popup_shown);
    EXPECT_EQ(app->ui().error_title, "Tablet settings not read");
    EXPECT_EQ(app->tablet().settings().pressure_curve, paint::Curve::identity());
    EXPECT_TRUE(app->status_is_error());
    // OK closes it; the panel still says why, and the next change saves over the file.
    on_key(window, GLFW_KEY_ENTER, 0, GLFW_PRESS, 0);
    app->frame();
    on_key(window, GLFW_KEY_ENTER, 0, GLFW_RELEASE, 0);
    app->frame();
    EXPECT_TRUE(app->ui().error_popup.empty());
    open_panel();
    click(widget("tablet:keep aspect").centre());
    const auto saved = tablet::read_pen_settings(settings_file);
    ASSERT_TRUE(saved);
    EXPECT_FALSE(saved->keep_aspect);
    // A folder in the file's place is one message too.
    std::filesystem::remove(settings_file);
    std::filesystem::create_directories(settings_file);
    app->load_tablet_settings(settings_file);
    EXPECT_NE(app->ui().error_popup.find("not a regular file"), std::string::npos);
    app->ui().error_popup.clear();
}

TEST_F(TabletPanelTest, WithoutPermissionThePanelNamesTheUdevRule) {
    app->tablet().use_bus(std::make_unique<RefusingBus>());
    app->frame();
    open_panel();
    EXPECT_TRUE(app->tablet().active().empty());
    const std::string& why = app->tablet().last_message();
    EXPECT_NE(why.find("no permission"), std::string::npos) << why;
    EXPECT_NE(why.find("70-capriccio-tablets.rules"), std::string::npos) << why;
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(CAPRICCIO_SOURCE_DIR) /
                                        tablet::kUdevRulePath));
}

} // namespace
} // namespace capriccio::app
