// A live stroke on a 3840 × 2160 document: what one frame of painting costs at the end of a long
// stroke. Extending the document's pending stroke paints only the frame's new dabs; the way the
// app worked before (undo the partial stroke, apply it again with the new samples) is timed
// beside it on the same stroke, and grows with the stroke's length.
#include "bench_support.h"
#include "capriccio/document/document.h"
#include "capriccio/samples/sample_scenes.h"

#include <cmath>

#include <benchmark/benchmark.h>

using namespace capriccio;
using namespace capriccio::paint;

namespace {

const EPix& city_4k() {
    return bench::city(3840, 2160);
}

/// A sample of a stroke looping round the middle of the picture, `step` pixels of path apart,
/// its radius swinging slowly so that it keeps reaching fresh tiles (and stays in the picture).
StrokeSample loop(int i, float step) {
    const double path = double(i) * double(step);
    const double a = 2 * M_PI * path / 2400.0;
    const double r = 600.0 + 250.0 * std::sin(path / 9000.0);
    return {.x = float(1920.0 + r * std::cos(a)),
            .y = float(1200.0 + 0.6 * r * std::sin(a)),
            .pressure = 0.8f,
            .time = 0.005 * i};
}

/// Ink through a plane and material lock with a soft round brush of radius `radius` px: the
/// issue's locked stroke.
Operation stroke(float radius, int samples, float step) {
    Operation op;
    op.paint = {.mode = PaintMode::Ink, .locks = {.material = true, .plane = true}};
    op.colour.flat = {0.8f, 0.3f, 0.2f, 1};
    op.brush = {.radius = radius, .hardness = 0.5f, .opacity = 0.7f, .flow = 0.5f, .spacing = 0.1f};
    for (int i = 0; i < samples; ++i)
        op.samples.push_back(loop(i, step));
    return op;
}

// One frame = 4 pen samples 8 px apart (a pen at 240 Hz moving 1900 px/s, at 60 frames a second),
// appended to a stroke that already has 2000 samples (16 000 px of path).
constexpr int kLongStroke = 2000, kFrameSamples = 4;
constexpr float kStep = 8.0f;

void BM_StrokeExtendOneFrame_4K(benchmark::State& state) {
    const float radius = float(state.range(0));
    Document doc(city_4k());
    doc.set_plane_ids(*city_4k().object);
    doc.begin(stroke(radius, kLongStroke, kStep));
    int next = kLongStroke;
    std::size_t tiles = 0, frames = 0;
    std::vector<StrokeSample> frame(kFrameSamples);
    for (auto _ : state) {
        for (StrokeSample& s : frame)
            s = loop(next++, kStep);
        tiles += doc.extend_stroke(frame).size();
        ++frames;
        benchmark::ClobberMemory();
    }
    // About 2 · 8 px / (2 · spacing · radius) dabs per sample.
    state.counters["dabs/frame"] =
        double(kFrameSamples) * double(kStep) / (2 * 0.1 * double(radius));
    state.counters["tiles/frame"] = double(tiles) / double(std::max<std::size_t>(frames, 1));
    state.counters["stroke px"] = double(next) * double(kStep);
    doc.commit();
}
BENCHMARK(BM_StrokeExtendOneFrame_4K)->Arg(32)->Arg(64)->Unit(benchmark::kMicrosecond);

// The same frame the old way: undo the partial stroke and apply it whole with the new samples.
void BM_StrokeReapplyOneFrame_4K(benchmark::State& state) {
    const float radius = float(state.range(0));
    Document doc(city_4k());
    doc.set_plane_ids(*city_4k().object);
    const Operation long_stroke = stroke(radius, kLongStroke, kStep);
    Operation op = long_stroke;
    doc.apply(op);
    for (auto _ : state) {
        op.samples.resize(long_stroke.samples.size());
        for (int i = 0; i < kFrameSamples; ++i)
            op.samples.push_back(loop(kLongStroke + i, kStep));
        doc.undo();
        doc.apply(op);
        benchmark::ClobberMemory();
    }
    state.counters["stroke px"] = double(op.samples.size()) * double(kStep);
}
BENCHMARK(BM_StrokeReapplyOneFrame_4K)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

} // namespace
