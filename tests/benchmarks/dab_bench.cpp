// Dab latency by radius, paint mode and locks on a 3840 × 2160 canvas (a dab's cost does not
// depend on the image's size, only on its footprint), and stroke throughput through the document
// (undo tiles included) at 1920 × 1080 and 3840 × 2160.
#include "bench_support.h"
#include "capriccio/document/document.h"
#include "capriccio/paint/canvas_surface.h"

#include <array>
#include <cmath>

using namespace capriccio;
using namespace capriccio::paint;

namespace {

constexpr std::array kModes = {PaintMode::Gouache, PaintMode::Ink, PaintMode::Multiply,
                               PaintMode::Erase};

/// The lock sets of the rows, from none to everything a dab checks at once.
LockSpec lock_set(int index) {
    switch (index) {
    case 0:
        return {};
    case 1:
        return {.material = true};
    case 2:
        return {.material = true, .plane = true};
    default:
        return {.material = true, .plane = true, .accumulation = true};
    }
}

const char* lock_set_name(int index) {
    static constexpr std::array names = {"no lock", "material", "plane+material",
                                         "plane+material+accumulation"};
    return names[std::size_t(index)];
}

/// Plane ids standing in for the geometry module's: the sample's object ids.
const Plane<std::uint32_t>& plane_ids(const EPix& e) {
    static const Plane<std::uint32_t> ids = *e.object;
    return ids;
}

void BM_Dab(benchmark::State& state) {
    const EPix& e = bench::city(3840, 2160);
    const auto radius = float(state.range(0));
    const PaintMode mode = kModes[std::size_t(state.range(1))];
    const int locks = int(state.range(2));
    Plane<Rgba> canvas = e.colour;
    Plane<float> alpha(e.width(), e.height(), 0.0f);
    LockSources sources = LockSources::from(e);
    sources.plane = &plane_ids(e);
    sources.material_coverage = nullptr;
    const FlatColour colour({0.8f, 0.3f, 0.2f, 1});
    CanvasSurface surface(e, sources, canvas, alpha, colour,
                          {.mode = mode, .locks = lock_set(locks)}, nullptr);
    // On the tower's lit face, where every lock passes over most of the footprint.
    const float x = 1920.5f, y = 1500.5f;
    surface.begin_stroke(x, y);
    const Dab dab{
        .x = x, .y = y, .radius = radius, .opacity = 0.6f, .flow = 0.3f, .hardness = 0.3f};
    for (auto _ : state) {
        surface.draw_dab(dab);
        benchmark::ClobberMemory();
    }
    state.counters["dabs/s"] =
        benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
    state.SetLabel("r" + std::to_string(int(radius)) + " " + std::string(paint_mode_name(mode)) +
                   " " + lock_set_name(locks));
}
// Every radius in ink with plane + material (the painting engine's target row), then every mode
// and every lock set at radius 32.
BENCHMARK(BM_Dab)
    ->ArgsProduct({{4, 16, 32, 64, 128}, {1}, {2}})
    ->ArgsProduct({{32}, {0, 2, 3}, {2}})
    ->ArgsProduct({{32}, {1}, {0, 1, 3}})
    ->Unit(benchmark::kMicrosecond);

/// A stroke of `dabs` dabs: a circle 0.28 of the image's height across, spacing 0.1 radius.
Operation stroke(const EPix& e, float radius, int dabs) {
    Operation op;
    op.paint = {.mode = PaintMode::Ink, .locks = {.material = true}};
    op.colour.flat = {0.8f, 0.3f, 0.2f, 1};
    op.brush = {.radius = radius, .hardness = 0.5f, .opacity = 0.7f, .flow = 0.5f, .spacing = 0.1f};
    const double circle = 0.28 * e.height(), length = dabs * 0.1 * radius;
    const int steps = int(std::ceil(length / 4.0));
    for (int i = 0; i <= steps; ++i) {
        const double a = length / circle * i / steps;
        op.samples.push_back({.x = float(e.width() * 0.5 + circle * std::cos(a)),
                              .y = float(e.height() * 0.6 + circle * std::sin(a))});
    }
    return op;
}

void BM_StrokeThroughput(benchmark::State& state) {
    const EPix& e = bench::city(int(state.range(0)), int(state.range(1)));
    const auto radius = float(state.range(2));
    Document doc(e, {.threads = int(state.range(3))});
    const Operation op = stroke(e, radius, 1000);
    doc.apply(op); // untimed: the undo tiles' memory faulted in once
    doc.undo();
    for (auto _ : state) {
        doc.apply(op);
        state.PauseTiming();
        doc.undo();
        state.ResumeTiming();
    }
    state.counters["dabs/s"] =
        benchmark::Counter(1000.0 * double(state.iterations()), benchmark::Counter::kIsRate);
    state.SetLabel("1000 dabs r" + std::to_string(int(radius)) + " ink, material lock, " +
                   (state.range(3) == 1 ? std::string("one thread") : "every core"));
}
// On one thread and on every core (as the application paints).
BENCHMARK(BM_StrokeThroughput)
    ->ArgsProduct({{1920}, {1080}, {16, 64}, {1, 0}})
    ->ArgsProduct({{3840}, {2160}, {16, 64}, {1, 0}})
    ->Unit(benchmark::kMillisecond);

} // namespace
