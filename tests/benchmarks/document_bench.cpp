// Documents: appending one operation to the journal (written, and written + fdatasync), the
// snapshot a background save copies on the painting thread, saving and opening a 3840 × 2160
// document, and OpenImageIO reading the same pixels (the input EPix inside it) in the same run.
#include "bench_support.h"
#include "capriccio/document/document.h"
#include "capriccio/document/document_file.h"
#include "capriccio/document/document_journal.h"
#include "capriccio/samples/sample_scenes.h"
#include "io/zip_archive.h"

#include <filesystem>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <benchmark/benchmark.h>

using namespace capriccio;

namespace {

Operation stroke(int i) {
    Operation op;
    op.kind = OperationKind::Stroke;
    op.colour.flat = {0.8f, 0.3f, 0.1f, 1};
    op.brush = {.radius = 24, .hardness = 0.6f};
    for (int k = 0; k < 64; ++k) // a typical hand stroke: 64 tablet samples
        op.samples.push_back({.x = float(200 + 40 * k),
                              .y = float(300 + 10 * i + k),
                              .pressure = 0.5f + 0.005f * float(k),
                              .time = 0.008 * k});
    op.seed = std::uint64_t(i);
    return op;
}

/// A 4K city document with a few strokes and a checkpoint.
Document& document_4k() {
    static Document d = [] {
        Document doc(render_sample_scene("city", {.width = 3840, .height = 2160}));
        for (int i = 0; i < 4; ++i)
            doc.apply(stroke(i));
        Operation cp;
        cp.kind = OperationKind::Checkpoint;
        cp.name = "first";
        doc.apply(cp);
        return doc;
    }();
    return d;
}

std::filesystem::path saved_4k() {
    static const std::filesystem::path file = [] {
        const auto f = bench::scratch_dir() / "city4k.capriccio";
        save_document(document_4k(), f);
        return f;
    }();
    return file;
}

void BM_JournalAppend(benchmark::State& state) {
    const bool sync = state.range(0) != 0;
    DocumentJournal journal(bench::scratch_dir() / "bench.capriccio.journal",
                            {.document = {}, .generation = {}, .input = "x.epix.exr"}, sync);
    const Operation op = stroke(1);
    for (auto _ : state)
        journal.append_apply(op);
    journal.discard();
    state.SetLabel(sync ? "write + fdatasync" : "write (survives kill -9)");
}
BENCHMARK(BM_JournalAppend)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_SnapshotDocument4K(benchmark::State& state) {
    Document& d = document_4k();
    for (auto _ : state)
        benchmark::DoNotOptimize(snapshot_document(d));
    state.SetLabel("the copy a background save makes on the painting thread");
}
BENCHMARK(BM_SnapshotDocument4K)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_SaveDocument4K(benchmark::State& state) {
    const DocumentSnapshot s = snapshot_document(document_4k());
    const auto f = bench::scratch_dir() / "save4k.capriccio";
    for (auto _ : state)
        save_document(s, f);
}
BENCHMARK(BM_SaveDocument4K)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_OpenDocument4K(benchmark::State& state) {
    const auto f = saved_4k();
    for (auto _ : state)
        benchmark::DoNotOptimize(open_document(f));
    state.SetLabel("read input + replay 5 operations");
}
BENCHMARK(BM_OpenDocument4K)->Unit(benchmark::kMillisecond)->Iterations(3);

/// The peer: OpenImageIO reading all channels of the same input EPix, extracted from the file.
void BM_OiioReadSamePixels4K(benchmark::State& state) {
    const auto exr = bench::scratch_dir() / "input4k.exr";
    io::ZipReader(saved_4k()).extract("input.epix.exr", exr, std::uint64_t(4) << 30);
    for (auto _ : state) {
        auto in = OIIO::ImageInput::open(exr.string());
        const OIIO::ImageSpec& spec = in->spec();
        std::vector<float> pixels(std::size_t(spec.width) * std::size_t(spec.height) *
                                  std::size_t(spec.nchannels));
        in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data());
        benchmark::DoNotOptimize(pixels.data());
    }
}
BENCHMARK(BM_OiioReadSamePixels4K)->Unit(benchmark::kMillisecond)->Iterations(3);

} // namespace
