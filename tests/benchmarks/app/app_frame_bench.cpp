// The application's frame time while painting: a real 1920 × 1080 window (under xvfb-run with
// Mesa's software OpenGL in `make bench`), a 1920 × 1080 or 3840 × 2160 document fitted to it, and
// a long stroke fed one cursor sample per frame through the same GLFW callbacks as a mouse. Each
// iteration is one frame (input, painting the new dabs, upload, UI, draw). Idle frames are the
// comparison: what drawing the window costs with nothing painted.
#include "app.h"
#include "capriccio/core/error.h"
#include "capriccio/io/epix_file.h"
#include "capriccio/samples/sample_scenes.h"
#include "glfw_callbacks.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <vector>

#include <GLFW/glfw3.h>
#include <benchmark/benchmark.h>
#include <unistd.h>

using namespace capriccio;
using namespace capriccio::app;

namespace {

/// The app on the `city` sample at `width × height`, saved to a scratch folder of its own and
/// opened. The folder (with the autosave journal the app keeps beside the file) goes with it:
/// a journal left from an earlier run would greet the next app with the recovery question.
class BenchApp {
public:
    BenchApp(benchmark::State& state, int width, int height)
        : m_dir(std::filesystem::temp_directory_path() /
                ("capriccio-app-bench-" + std::to_string(::getpid()) + "-" +
                 std::to_string(++s_count))) {
        std::filesystem::create_directories(m_dir);
        const auto file = m_dir / "city.epix.exr";
        save_epix(render_sample_scene("city", {.width = width, .height = height}), file);
        try {
            m_app = std::make_unique<App>(
                AppOptions{.file = file, .width = 1920, .height = 1080, .vsync = false});
        } catch (const Error& e) {
            state.SkipWithError(
                (std::string("no window (run under xvfb-run): ") + e.what()).c_str());
            return;
        }
        // Opening and deriving the geometry of 4K take seconds on a loaded machine.
        if (!m_app->run_until_idle(100000) || !m_app->document()) {
            state.SkipWithError("the document did not open");
            m_app.reset();
        }
    }
    ~BenchApp() {
        m_app.reset();
        std::error_code ec;
        std::filesystem::remove_all(m_dir, ec);
    }
    BenchApp(const BenchApp&) = delete;
    BenchApp& operator=(const BenchApp&) = delete;
    App* get() const noexcept { return m_app.get(); }

private:
    static inline int s_count = 0;
    std::filesystem::path m_dir;
    std::unique_ptr<App> m_app;
};

/// Times each frame; counters: the median and 95th percentile frame, in milliseconds.
template <class Step>
void time_frames(benchmark::State& state, App& app, Step&& step) {
    std::vector<double> ms;
    int i = 0;
    const std::uint64_t drawn = app.canvas_view().drawn_pixels();
    for (auto _ : state) {
        step(i++);
        const auto t0 = std::chrono::steady_clock::now();
        app.frame();
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        state.SetIterationTime(s);
        ms.push_back(s * 1e3);
    }
    std::sort(ms.begin(), ms.end());
    state.counters["median_ms"] = ms[ms.size() / 2];
    state.counters["p95_ms"] = ms[ms.size() * 95 / 100];
    // Canvas pixels filtered from the texture per frame (the rest comes from the view cache).
    state.counters["redrawn_px"] = double(app.canvas_view().drawn_pixels() - drawn) /
                                   double(std::max<std::size_t>(ms.size(), 1));
}

/// A stroke of `tool` back and forth across the middle of the canvas, 4 screen pixels a frame.
void paint_frames(benchmark::State& state, Tool tool) {
    const BenchApp bench(state, int(state.range(0)), int(state.range(1)));
    App* app = bench.get();
    if (!app)
        return;
    GLFWwindow* window = app->window_handle();
    app->ui().brush.tool = tool;
    app->ui().brush.brush.radius = 24;
    app->ui().brush.depth.radius = 24;
    const double x0 = 420, x1 = 1180, y = 420;
    on_cursor_pos(window, x0, y);
    app->frame();
    on_mouse_button(window, GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, 0);
    time_frames(state, *app, [&](int i) {
        const double t = std::fmod(i * 4.0, 2 * (x1 - x0));
        on_cursor_pos(window, t < x1 - x0 ? x0 + t : x1 - (t - (x1 - x0)),
                      y + 30 * std::sin(i * 0.05));
    });
    // The frame that ends the stroke commits it (a z-buffer stroke derives its geometry then).
    on_mouse_button(window, GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, 0);
    const auto t0 = std::chrono::steady_clock::now();
    app->frame();
    state.counters["release_ms"] =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    state.SetLabel("one cursor sample per frame, brush radius 24 screen px");
}

void BM_AppFramePainting(benchmark::State& state) {
    paint_frames(state, Tool::Brush);
}
BENCHMARK(BM_AppFramePainting)
    ->Args({1920, 1080})
    ->Args({3840, 2160})
    ->Iterations(300)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

/// The z-buffer brush: its stroke changes the depth (and the geometry derived from it).
void BM_AppFrameDepthBrush(benchmark::State& state) {
    paint_frames(state, Tool::DepthBrush);
}
BENCHMARK(BM_AppFrameDepthBrush)
    ->Args({3840, 2160})
    ->Iterations(300)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

void BM_AppFrameIdle(benchmark::State& state) {
    const BenchApp bench(state, int(state.range(0)), int(state.range(1)));
    App* app = bench.get();
    if (!app)
        return;
    time_frames(state, *app, [](int) {});
}
BENCHMARK(BM_AppFrameIdle)
    ->Args({3840, 2160})
    ->Iterations(100)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

} // namespace
