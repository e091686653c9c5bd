// Grading and solid-texture effects' speed: colour_row over a 3840 × 2160 depth on one core, in
// the 64-pixel tile rows a fill asks for, against a plain colour for comparison.
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "capriccio/effects/effect.h"
#include "capriccio/samples/sample_scenes.h"

using namespace capriccio;

namespace {

const EPix& city_4k() {
    static const EPix e = render_sample_scene("city", {.width = 3840, .height = 2160});
    return e;
}

std::unique_ptr<paint::ColourSource> make(const std::string& effect,
                                          const effects::EffectParams& params) {
    const EPix& e = city_4k();
    const effects::EffectContext context{.input = e,
                                         .canvas = e.colour,
                                         .depth = e.depth,
                                         .material = e.material,
                                         .colour = {0.7f, 0.75f, 0.85f}};
    return effects::make_effect(effect, context, params);
}

/// Every pixel of the 4K picture through `source`, in spans of `span` pixels.
void run_rows(benchmark::State& state, const paint::ColourSource& source, int span = 64) {
    const EPix& e = city_4k();
    std::vector<Rgba> out(std::size_t(e.width()));
    for (auto _ : state) {
        for (int y = 0; y < e.height(); ++y)
            for (int x0 = 0; x0 < e.width(); x0 += span)
                source.colour_row(y, x0, std::min(x0 + span, e.width()), out.data() + x0);
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.counters["Mpx/s"] = benchmark::Counter(double(e.width()) * double(e.height()) *
                                                     double(state.iterations()) * 1e-6,
                                                 benchmark::Counter::kIsRate);
}

void BM_FlatColourRow_4K(benchmark::State& state) {
    run_rows(state, paint::FlatColour({0.7f, 0.75f, 0.85f, 1}));
}
BENCHMARK(BM_FlatColourRow_4K)->Unit(benchmark::kMillisecond);

void BM_ColourEffectRow_4K(benchmark::State& state) {
    run_rows(state, *make("colour", {}));
}
BENCHMARK(BM_ColourEffectRow_4K)->Unit(benchmark::kMillisecond);

void BM_FogLinearRow_4K(benchmark::State& state) {
    run_rows(state, *make("fog", {}));
}
BENCHMARK(BM_FogLinearRow_4K)->Unit(benchmark::kMillisecond);

void BM_FogExponentialRow_4K(benchmark::State& state) {
    run_rows(state, *make("fog", {{"falloff", std::string("exponential")}}));
}
BENCHMARK(BM_FogExponentialRow_4K)->Unit(benchmark::kMillisecond);

void BM_FogExponentialFullRows_4K(benchmark::State& state) {
    run_rows(state, *make("fog", {{"falloff", std::string("exponential")}}), 3840);
}
BENCHMARK(BM_FogExponentialFullRows_4K)->Unit(benchmark::kMillisecond);

void BM_MistRow_4K(benchmark::State& state) {
    run_rows(state, *make("mist", {}));
}
BENCHMARK(BM_MistRow_4K)->Unit(benchmark::kMillisecond);

void BM_HeightGradeRow_4K(benchmark::State& state) {
    run_rows(state, *make("height_grade", {}));
}
BENCHMARK(BM_HeightGradeRow_4K)->Unit(benchmark::kMillisecond);

void BM_HaloRow_4K(benchmark::State& state) {
    run_rows(state, *make("halo", {}));
}
BENCHMARK(BM_HaloRow_4K)->Unit(benchmark::kMillisecond);

void BM_StackedPlanesRow_4K(benchmark::State& state) {
    run_rows(state, *make("stacked_planes", {}));
}
BENCHMARK(BM_StackedPlanesRow_4K)->Unit(benchmark::kMillisecond);

void BM_NoiseRow_4K(benchmark::State& state) {
    run_rows(state, *make("noise", {}));
}
BENCHMARK(BM_NoiseRow_4K)->Unit(benchmark::kMillisecond);

} // namespace
