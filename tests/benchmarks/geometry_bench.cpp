// Geometry derivation against the time to copy the RGBA float canvas, at 1920×1080 and
// 3840×2160 (issue 3's targets: normals ≤ 2× the copy; full ≤ 25 / 100 ms; 256² update ≤ 2 ms).
#include "capriccio/geometry/geometry.h"
#include "capriccio/samples/sample_scenes.h"
#include "geometry/geometry_internal.h"

#include <benchmark/benchmark.h>
#include <cstring>
#include <map>

using namespace capriccio;

namespace {

const EPix& scene(int w, int h) {
    static std::map<std::pair<int, int>, EPix> cache;
    auto it = cache.find({w, h});
    if (it == cache.end()) {
        SampleOptions o;
        o.width = w;
        o.height = h;
        it = cache.emplace(std::pair{w, h}, render_sample_scene("city", o)).first;
    }
    return it->second;
}

void set_pixels(benchmark::State& state, int w, int h) {
    state.counters["Mpx/s"] = benchmark::Counter(double(w) * h * 1e-6 * double(state.iterations()),
                                                 benchmark::Counter::kIsRate);
}

void BM_CopyCanvas(benchmark::State& state) {
    const int w = int(state.range(0)), h = int(state.range(1));
    const EPix& e = scene(w, h);
    Plane<Rgba> out(w, h);
    for (auto _ : state) {
        std::memcpy(out.data(), e.colour.data(), e.colour.size() * sizeof(Rgba));
        benchmark::DoNotOptimize(out.data());
    }
    set_pixels(state, w, h);
}

/// The per-pixel buffers (positions and normals from the depth, curvature and the three edge
/// strengths) without the plane segmentation.
void BM_PixelBuffers(benchmark::State& state) {
    const int w = int(state.range(0)), h = int(state.range(1));
    const EPix& e = scene(w, h);
    Geometry g = derive_geometry(e);
    const auto setup = geometry_detail::make_setup(e, g.options);
    for (auto _ : state) {
        geometry_detail::derive_pixels(g, e, setup, Rect::of_size(w, h));
        benchmark::DoNotOptimize(g.normal.data());
    }
    set_pixels(state, w, h);
}

/// Everything: per-pixel buffers, planes, orientations.
void BM_DeriveGeometry(benchmark::State& state) {
    const int w = int(state.range(0)), h = int(state.range(1));
    const EPix& e = scene(w, h);
    for (auto _ : state)
        benchmark::DoNotOptimize(derive_geometry(e));
    set_pixels(state, w, h);
}

void BM_UpdateGeometry256(benchmark::State& state) {
    const int w = int(state.range(0)), h = int(state.range(1));
    const EPix& e = scene(w, h);
    Geometry g = derive_geometry(e);
    const Rect r{w / 2 - 128, h / 2 - 128, w / 2 + 128, h / 2 + 128};
    for (auto _ : state) {
        update_geometry(g, e, r);
        benchmark::DoNotOptimize(g.normal.data());
    }
    set_pixels(state, 256, 256);
}

} // namespace

BENCHMARK(BM_CopyCanvas)->Args({3840, 2160})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PixelBuffers)->Args({3840, 2160})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DeriveGeometry)
    ->Args({1920, 1080})
    ->Args({3840, 2160})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_UpdateGeometry256)
    ->Args({1920, 1080})
    ->Args({3840, 2160})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
