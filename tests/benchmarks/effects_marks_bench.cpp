// Hatching and marks: hatching's colour_row on one core (its per-pixel cost, as a brush or a
// fill calls it), and the precomputation of the mark layer and of the direction response's
// streamlines when an operation starts, on the 1920 × 1080 city sample.
#include "capriccio/document/document.h"
#include "capriccio/document/document_geometry.h"
#include "capriccio/effects/effect.h"
#include "capriccio/samples/sample_scenes.h"

#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

using namespace capriccio;
using namespace capriccio::effects;

namespace {

const Document& city_hd() {
    static const std::unique_ptr<Document> doc = [] {
        auto d = std::make_unique<Document>(
            render_sample_scene("city", {.width = 1920, .height = 1080}));
        attach_geometry(*d);
        return d;
    }();
    return *doc;
}

EffectContext context_of(const Document& doc, int threads) {
    return {.input = doc.input(),
            .canvas = doc.canvas(),
            .depth = doc.depth(),
            .material = doc.material(),
            .geometry = doc.geometry(),
            .colour = {0.05f, 0.05f, 0.08f},
            .seed = 1,
            .threads = threads};
}

void hatching_row(benchmark::State& state, const std::string& response) {
    const Document& doc = city_hd();
    auto source = make_effect("hatching", context_of(doc, 0), {{"response", response}});
    std::vector<Rgba> row(1920);
    int y = 0;
    for (auto _ : state) {
        source->colour_row(y, 0, 1920, row.data());
        benchmark::DoNotOptimize(row.data());
        y = (y + 1) % 1080;
    }
    state.counters["Mpixel/s"] =
        benchmark::Counter(double(state.iterations()) * 1920.0 / 1e6, benchmark::Counter::kIsRate);
}

void BM_HatchingRowNone(benchmark::State& state) {
    hatching_row(state, "none");
}
void BM_HatchingRowWeight(benchmark::State& state) {
    hatching_row(state, "weight");
}
void BM_HatchingRowSpacing(benchmark::State& state) {
    hatching_row(state, "spacing");
}
BENCHMARK(BM_HatchingRowNone);
BENCHMARK(BM_HatchingRowWeight);
BENCHMARK(BM_HatchingRowSpacing);

/// Making the effect: tone, gradient field and streamlines for the direction response.
void BM_HatchingDirectionPrecompute(benchmark::State& state) {
    const Document& doc = city_hd();
    for (auto _ : state)
        benchmark::DoNotOptimize(make_effect("hatching", context_of(doc, int(state.range(0))),
                                             {{"response", std::string("direction")}}));
}
BENCHMARK(BM_HatchingDirectionPrecompute)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

/// Making the effect: scattering and painting the mark layer (default marks, 12 per 1000 px²).
void BM_MarksPrecompute(benchmark::State& state) {
    const Document& doc = city_hd();
    for (auto _ : state)
        benchmark::DoNotOptimize(make_effect("marks", context_of(doc, int(state.range(0))), {}));
}
BENCHMARK(BM_MarksPrecompute)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

} // namespace
