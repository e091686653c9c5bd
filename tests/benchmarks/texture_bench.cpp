// Texture speed: the perspective texture and threshold effects' rows over a 1920 × 1080 city,
// on one core (the colour source alone, as a fill or a stroke calls it), and mip-map sampling.
#include "capriccio/document/document.h"
#include "capriccio/document/document_geometry.h"
#include "capriccio/effects/effect.h"
#include "capriccio/effects/texture.h"
#include "capriccio/samples/sample_scenes.h"

#include <vector>

#include <benchmark/benchmark.h>

using namespace capriccio;

namespace {

Document& city_hd() {
    static Document doc = [] {
        Document d(render_sample_scene("city", {.width = 1920, .height = 1080}));
        attach_geometry(d);
        return d;
    }();
    return doc;
}

void run_rows(benchmark::State& state, const std::string& effect,
              const effects::EffectParams& params) {
    Document& doc = city_hd();
    const effects::EffectContext context{.input = doc.input(),
                                         .canvas = doc.canvas(),
                                         .depth = doc.depth(),
                                         .material = doc.material(),
                                         .geometry = doc.geometry(),
                                         .colour = {0.7f, 0.4f, 0.3f}};
    const auto source = effects::make_effect(effect, context, params);
    const int w = doc.input().width(), h = doc.input().height();
    // Fills call 64-pixel tile rows.
    std::vector<Rgba> row(64);
    for (auto _ : state) {
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; x += 64) {
                source->colour_row(y, x, std::min(w, x + 64), row.data());
                benchmark::DoNotOptimize(row.data());
            }
        benchmark::ClobberMemory();
    }
    state.counters["Mpx/s"] = benchmark::Counter(
        double(w) * double(h) * double(state.iterations()) * 1e-6, benchmark::Counter::kIsRate);
}

void BM_TexturePerspectiveRows_City1080p(benchmark::State& state) {
    run_rows(state, "texture", {{"texture", std::string("bricks")}, {"size", 2.5}});
}
BENCHMARK(BM_TexturePerspectiveRows_City1080p)->Unit(benchmark::kMillisecond);

void BM_TexturePaperRows_City1080p(benchmark::State& state) {
    run_rows(state, "texture",
             {{"texture", std::string("paper")}, {"mapping", std::string("paper")}});
}
BENCHMARK(BM_TexturePaperRows_City1080p)->Unit(benchmark::kMillisecond);

void BM_ThresholdPerspectiveRows_City1080p(benchmark::State& state) {
    run_rows(state, "threshold",
             {{"texture", std::string("engraving")},
              {"mapping", std::string("perspective")},
              {"function", std::string("sigmoid")}});
}
BENCHMARK(BM_ThresholdPerspectiveRows_City1080p)->Unit(benchmark::kMillisecond);

} // namespace
