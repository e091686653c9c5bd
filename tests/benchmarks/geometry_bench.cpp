// Geometry derivation against the time to copy the RGBA float canvas, at 1920×1080 and
// 3840×2160 (issue 3's targets: normals ≤ 2× the copy; full ≤ 25 / 100 ms; 256² update ≤ 2 ms).
#include "capriccio/geometry/geometry.h"
#include "capriccio/samples/sample_scenes.h"
#include "geometry/geometry_internal.h"
#include "quantised_depth.h"

#include <algorithm>
#include <benchmark/benchmark.h>
#include <cmath>
#include <cstring>
#include <map>
#include <tuple>

using namespace capriccio;

namespace {

/// The city sample without its normal pass, so that the normals come from the depth; with
/// `bits`, its depth rounded to that many bits between its nearest and farthest surface.
const EPix& scene(int w, int h, int bits = 0) {
    static std::map<std::tuple<int, int, int>, EPix> cache;
    auto it = cache.find({w, h, bits});
    if (it == cache.end()) {
        SampleOptions o;
        o.width = w;
        o.height = h;
        EPix e = render_sample_scene("city", o);
        e.normal.reset();
        if (bits > 0)
            e = test::quantised(std::move(e), bits);
        it = cache.emplace(std::tuple{w, h, bits}, std::move(e)).first;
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

/// Everything: per-pixel buffers, planes, orientations; and the megabytes the result holds
/// (issue 3: at most 200 at 3840×2160).
void BM_DeriveGeometry(benchmark::State& state) {
    const int w = int(state.range(0)), h = int(state.range(1));
    const EPix& e = scene(w, h);
    std::size_t bytes = 0;
    for (auto _ : state) {
        const Geometry g = derive_geometry(e);
        bytes = geometry_bytes(g);
        benchmark::DoNotOptimize(g.normal.data());
    }
    set_pixels(state, w, h);
    state.counters["MB"] = double(bytes) * 1e-6;
}

/// Everything from 16-bit depth: smoothing before differentiation, and the planes fitted to the
/// depth.
void BM_DeriveGeometryQuantised16(benchmark::State& state) {
    const int w = int(state.range(0)), h = int(state.range(1));
    const EPix& e = scene(w, h, 16);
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
BENCHMARK(BM_DeriveGeometryQuantised16)
    ->Args({1920, 1080})
    ->Args({3840, 2160})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_UpdateGeometry256)
    ->Args({1920, 1080})
    ->Args({3840, 2160})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
