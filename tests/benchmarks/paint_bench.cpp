// Painting engine speed at the targets' sizes: a 1000-dab stroke on a 4K document, a locked fill
// against a copy of the canvas in the same run, and undo of the stroke (dabs by radius, mode and
// locks: dab_bench.cpp).
#include "bench_support.h"
#include "capriccio/document/document.h"
#include "capriccio/paint/canvas_surface.h"
#include "capriccio/samples/sample_scenes.h"

#include <cmath>
#include <cstring>
#include <random>

#include <benchmark/benchmark.h>

using namespace capriccio;
using namespace capriccio::paint;

namespace {

const EPix& city_4k() {
    return bench::city(3840, 2160);
}

/// Plane ids standing in for the geometry module's: the sample's object ids.
const Plane<std::uint32_t>& plane_ids() {
    static const Plane<std::uint32_t> ids = *city_4k().object;
    return ids;
}

/// A document whose material lock keeps a random half of the pixels.
const EPix& random_half() {
    static const EPix e = [] {
        EPix r = city_4k();
        std::mt19937 rng(1);
        for (std::uint32_t& m : r.material.pixels())
            m = 1 + (rng() & 1u);
        r.material_coverage.reset();
        return r;
    }();
    return e;
}

std::vector<StrokeSample> circle_stroke(float cx, float cy, float radius, int turns) {
    std::vector<StrokeSample> s;
    for (int i = 0; i <= 64 * turns; ++i) {
        const double a = 2 * M_PI * i / 64.0;
        s.push_back({.x = cx + radius * float(std::cos(a)), .y = cy + radius * float(std::sin(a))});
    }
    return s;
}

Operation stroke_1000() {
    Operation op;
    op.paint = {.mode = PaintMode::Ink, .locks = {.material = true, .plane = true}};
    op.colour.flat = {0.8f, 0.3f, 0.2f, 1};
    op.brush = {.radius = 64, .hardness = 0.5f, .opacity = 0.7f, .flow = 0.5f, .spacing = 0.1f};
    // 1000 dabs at 12.8 px: 12 787 px of path, ~3.4 turns of a 600 px circle.
    op.samples = circle_stroke(1920, 1300, 600, 4);
    return op;
}

void BM_Stroke1000Dabs_r64_4K_Locked(benchmark::State& state) {
    const EPix& e = city_4k();
    Plane<Rgba> canvas = e.colour;
    Plane<float> alpha(e.width(), e.height(), 0.0f);
    LockSources sources = LockSources::from(e);
    sources.plane = &plane_ids();
    const Operation op = stroke_1000();
    const FlatColour colour(op.colour.flat);
    std::size_t dabs = 0;
    for (auto _ : state) {
        CanvasSurface surface(e, sources, canvas, alpha, colour, op.paint, nullptr);
        surface.set_threads(0); // as the application paints: every core
        surface.begin_stroke(op.samples.front().x, op.samples.front().y);
        const auto list = stroke_to_dabs(op.brush, op.samples, 0, surface);
        dabs = std::min<std::size_t>(1000, list.size());
        // As the document paints an operation: its dabs in one batch.
        surface.draw_dabs(std::span(list).first(dabs));
        benchmark::ClobberMemory();
    }
    state.counters["dabs"] = double(dabs);
}
BENCHMARK(BM_Stroke1000Dabs_r64_4K_Locked)->Unit(benchmark::kMillisecond);

void BM_DocumentStroke1000Dabs_WithUndoTiles(benchmark::State& state) {
    Document doc(city_4k());
    doc.set_plane_ids(plane_ids());
    const Operation op = stroke_1000();
    for (auto _ : state) {
        doc.apply(op);
        state.PauseTiming();
        doc.undo();
        state.ResumeTiming();
    }
}
BENCHMARK(BM_DocumentStroke1000Dabs_WithUndoTiles)->Unit(benchmark::kMillisecond);

void BM_UndoStroke1000Dabs(benchmark::State& state) {
    Document doc(city_4k());
    doc.set_plane_ids(plane_ids());
    doc.apply(stroke_1000());
    for (auto _ : state) {
        doc.undo();
        state.PauseTiming();
        doc.redo();
        state.ResumeTiming();
    }
    state.counters["history MiB"] = double(doc.history_bytes()) / (1 << 20);
}
BENCHMARK(BM_UndoStroke1000Dabs)->Unit(benchmark::kMillisecond);

void BM_CopyCanvas_4K(benchmark::State& state) {
    const Plane<Rgba>& src = city_4k().colour;
    Plane<Rgba> dst(src.width(), src.height());
    for (auto _ : state) {
        std::memcpy(dst.data(), src.data(), src.size() * sizeof(Rgba));
        benchmark::ClobberMemory();
    }
    state.counters["Mpx/s"] = benchmark::Counter(
        double(src.size()) * double(state.iterations()) * 1e-6, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CopyCanvas_4K)->Unit(benchmark::kMillisecond);

void BM_LockedFill_4K_RandomHalf(benchmark::State& state) {
    const EPix& e = random_half();
    Plane<Rgba> canvas = e.colour;
    Plane<float> alpha(e.width(), e.height(), 0.0f);
    const LockSources sources = LockSources::from(e);
    const FlatColour colour({0.8f, 0.3f, 0.2f, 1});
    CanvasSurface surface(e, sources, canvas, alpha, colour,
                          {.mode = PaintMode::Gouache, .locks = {.material = true}}, nullptr);
    for (auto _ : state) {
        // As the document fills without the accumulation lock: the stroke alpha, zero, is
        // neither read nor written.
        surface.fill(0, 0, 0.5f, int(state.range(0)), FillAlpha::Discard);
        benchmark::ClobberMemory();
    }
    state.counters["Mpx/s"] = benchmark::Counter(
        double(canvas.size()) * double(state.iterations()) * 1e-6, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LockedFill_4K_RandomHalf)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_DocumentLockedFill_4K_RandomHalf(benchmark::State& state) {
    Document doc(random_half(), {.threads = int(state.range(0))});
    Operation op;
    op.kind = OperationKind::Fill;
    op.paint = {.mode = PaintMode::Gouache, .locks = {.material = true}};
    op.fill_opacity = 0.5f;
    for (auto _ : state) {
        doc.apply(op);
        state.PauseTiming();
        doc.undo();
        state.ResumeTiming();
    }
}
BENCHMARK(BM_DocumentLockedFill_4K_RandomHalf)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

} // namespace
