// Every effect of the library, as a whole-image fill through the document (the effect made for
// the operation, its rows and the undo tiles), at 1920 × 1080 and 3840 × 2160, in Mpixel/s.
// Registered from the effect registry, so a new effect is timed without a new line here.
#include "bench_support.h"
#include "capriccio/document/document.h"
#include "capriccio/document/document_geometry.h"
#include "capriccio/effects/effect.h"

#include <memory>

using namespace capriccio;

namespace {

/// The `city` document at `width × height` with its geometry, made once per size.
Document& city_document(int width, int height) {
    static std::map<std::pair<int, int>, std::unique_ptr<Document>> cache;
    auto& doc = cache[{width, height}];
    if (!doc) {
        doc = std::make_unique<Document>(bench::city(width, height));
        attach_geometry(*doc);
    }
    return *doc;
}

void effect_fill(benchmark::State& state, const std::string& effect) {
    Document& doc = city_document(int(state.range(0)), int(state.range(1)));
    Operation op;
    op.kind = OperationKind::Fill;
    op.colour.kind = ColourKind::Effect;
    op.colour.effect = effect;
    op.colour.flat = {0.8f, 0.6f, 0.4f, 1};
    // Untimed first: the undo tiles' memory is faulted in once, as in a session's second fill.
    doc.apply(op);
    doc.undo();
    for (auto _ : state) {
        ++op.seed; // a new operation each time: the effect is made again, not taken from the cache
        doc.apply(op);
        state.PauseTiming();
        doc.undo();
        state.ResumeTiming();
    }
    bench::count_pixels(state, double(doc.canvas().size()));
}

const bool registered = [] {
    for (const effects::EffectInfo* e : effects::effect_registry())
        benchmark::RegisterBenchmark(("BM_EffectFill/" + e->name).c_str(), effect_fill, e->name)
            ->Apply(bench::hd_and_uhd)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
    return true;
}();

} // namespace
