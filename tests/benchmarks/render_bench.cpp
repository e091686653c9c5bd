// `capriccio render` on Sponza (66,454 triangles, 20 materials, 11 textures) at 1920×1080 with
// sun shadows, down the atrium: issue 10's target is ≤ 3 s for the whole render (context, upload,
// three passes, read-back), model loading timed apart. Needs ../shared/data and a display
// (xvfb-run).
#include "capriccio/render/model.h"
#include "capriccio/render/render_model.h"

#include <benchmark/benchmark.h>
#include <filesystem>

using namespace capriccio;

namespace {

std::filesystem::path sponza() {
    return std::filesystem::path(CAPRICCIO_SOURCE_DIR) /
           "../shared/data/models/dabrovic-sponza-3ds/sponza.3ds";
}

void BM_LoadSponza(benchmark::State& state) {
    if (!std::filesystem::exists(sponza())) {
        state.SkipWithError("../shared/data/models is absent");
        return;
    }
    for (auto _ : state)
        benchmark::DoNotOptimize(render::load_model(sponza()));
}

void BM_RenderSponza(benchmark::State& state) {
    std::string why;
    if (!std::filesystem::exists(sponza()) || !render::render_available(&why)) {
        state.SkipWithError(why.empty() ? "../shared/data/models is absent" : why.c_str());
        return;
    }
    const render::Model model = render::load_model(sponza());
    render::RenderSettings s;
    // Down the length of the atrium from one end, at the height of the first gallery.
    const glm::dvec3 lo = model.bounds_min, hi = model.bounds_max, c = 0.5 * (lo + hi);
    s.camera = Camera::look_at({lo.x + 2, c.y, lo.z + 2}, {hi.x - 2, c.y, c.z}, {0, 0, 1}, 60,
                               int(state.range(0)), int(state.range(1)));
    s.lighting.shadows = state.range(2) != 0;
    for (auto _ : state)
        benchmark::DoNotOptimize(render::render_model(model, s));
    state.counters["Mpx/s"] = benchmark::Counter(double(state.range(0)) * double(state.range(1)) *
                                                     1e-6 * double(state.iterations()),
                                                 benchmark::Counter::kIsRate);
}

} // namespace

BENCHMARK(BM_LoadSponza)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderSponza)
    ->Args({1920, 1080, 1})
    ->Args({1920, 1080, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
