// How the whole-image operations scale with the image, from 480 × 270 to 3840 × 2160, each timed
// in the same loop as its peer library on the same data and as memcpy of the canvas bytes:
// a locked fill (OpenImageIO's ImageBufAlgo::fill), undo and redo of it, geometry derivation,
// the Gaussian blur (OpenCV GaussianBlur), z-buffer edges (OpenCV Sobel dx + dy, and Canny),
// and EPix save and load (OpenImageIO writing and reading the same channels of the same file).
// `make bench` plots these rows against the image size (docs/performance.md).
#include "bench_support.h"
#include "capriccio/document/document.h"
#include "capriccio/document/document_geometry.h"
#include "capriccio/effects/effect.h"
#include "capriccio/geometry/geometry.h"
#include "capriccio/io/epix_file.h"
#include "capriccio/io/load.h"
#include "effects/gaussian_blur.h"

#include <cmath>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#if CAPRICCIO_HAVE_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#endif

using namespace capriccio;
using bench::Peer;

namespace {

std::size_t canvas_bytes(const EPix& e) {
    return e.colour.size() * sizeof(Rgba);
}

OIIO::ImageBuf rgba_buffer(const EPix& e) {
    OIIO::ImageBuf buf(OIIO::ImageSpec(e.width(), e.height(), 4, OIIO::TypeDesc::FLOAT));
    buf.set_pixels(buf.roi(), OIIO::TypeDesc::FLOAT, e.colour.data());
    return buf;
}

void BM_Scale_LockedFill(benchmark::State& state) {
    const EPix& e = bench::city(state);
    Document doc(e);
    Operation op;
    op.kind = OperationKind::Fill;
    op.paint = {.mode = paint::PaintMode::Gouache, .locks = {.material = true}};
    op.colour.flat = {0.8f, 0.3f, 0.2f, 1};
    op.fill_x = float(e.width()) * 0.5f;
    op.fill_y = float(e.height()) * 0.8f;
    OIIO::ImageBuf buf = rgba_buffer(e);
    const float colour[4] = {0.8f, 0.3f, 0.2f, 1};
    bench::time_against(
        state,
        {.name = "OIIO ImageBufAlgo::fill",
         .run = [&] { OIIO::ImageBufAlgo::fill(buf, colour); },
         .copy_bytes = canvas_bytes(e)},
        [&] { doc.apply(op); }, [&] { doc.undo(); });
    bench::count_pixels(state, double(e.colour.size()));
    state.SetLabel("material lock, with its undo tiles; vs OIIO ImageBufAlgo::fill");
}
BENCHMARK(BM_Scale_LockedFill)
    ->Apply(bench::every_size)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

void BM_Scale_UndoRedoFill(benchmark::State& state) {
    const EPix& e = bench::city(state);
    Document doc(e);
    Operation op;
    op.kind = OperationKind::Fill;
    op.colour.flat = {0.8f, 0.3f, 0.2f, 1};
    doc.apply(op);
    bench::time_against(state, {.copy_bytes = canvas_bytes(e)}, [&] {
        doc.undo();
        doc.redo();
    });
    state.SetLabel("undo then redo of a whole-image fill");
}
BENCHMARK(BM_Scale_UndoRedoFill)
    ->Apply(bench::every_size)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

void BM_Scale_DeriveGeometry(benchmark::State& state) {
    const EPix& e = bench::city(state);
    bench::time_against(state, {.copy_bytes = canvas_bytes(e)},
                        [&] { benchmark::DoNotOptimize(derive_geometry(e)); });
    bench::count_pixels(state, double(e.colour.size()));
    state.SetLabel("normals, planes, orientations, curvature, edges");
}
BENCHMARK(BM_Scale_DeriveGeometry)
    ->Apply(bench::every_size)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

#if CAPRICCIO_HAVE_OPENCV
cv::Mat rgba_mat(const EPix& e) {
    return cv::Mat(e.height(), e.width(), CV_32FC4, const_cast<Rgba*>(e.colour.data())).clone();
}

/// The depth with the sky at a finite far value, as a filter peer needs it.
cv::Mat finite_depth(const EPix& e) {
    cv::Mat d(e.height(), e.width(), CV_32F);
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            const float z = e.depth.at(x, y);
            d.at<float>(y, x) = std::isfinite(z) ? z : 1e4f;
        }
    return d;
}
#endif

void BM_Scale_GaussianBlurSigma8(benchmark::State& state) {
    const EPix& e = bench::city(state);
    Plane<Rgba> image = e.colour;
    Peer peer{.copy_bytes = canvas_bytes(e)};
#if CAPRICCIO_HAVE_OPENCV
    const cv::Mat src = rgba_mat(e);
    cv::Mat dst;
    peer.name = "OpenCV GaussianBlur (both on every core)";
    peer.run = [&] { cv::GaussianBlur(src, dst, cv::Size(0, 0), 8, 8, cv::BORDER_REFLECT); };
#endif
    bench::time_against(state, peer, [&] { effects::gaussian_blur(image, 8.0, 0); });
    bench::count_pixels(state, double(e.colour.size()));
}
BENCHMARK(BM_Scale_GaussianBlurSigma8)
    ->Apply(bench::every_size)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

/// Our z-buffer edges (from derived geometry) against a peer that finds edges in the depth.
void edges_against(benchmark::State& state, bool canny) {
    const EPix& e = bench::city(state);
    const Geometry g = derive_geometry(e);
    const effects::EffectContext context = bench::picture_context(e, &g, 0);
    Peer peer{.copy_bytes = canvas_bytes(e)};
#if CAPRICCIO_HAVE_OPENCV
    const cv::Mat depth = finite_depth(e);
    cv::Mat grey, dx, dy, out;
    cv::normalize(depth, grey, 0, 255, cv::NORM_MINMAX, CV_8U);
    if (canny) {
        peer.name = "OpenCV Canny (both on every core)";
        peer.run = [&] { cv::Canny(grey, out, 20, 60); };
    } else {
        peer.name = "OpenCV Sobel dx + dy (both on every core)";
        peer.run = [&] {
            cv::Sobel(depth, dx, CV_32F, 1, 0);
            cv::Sobel(depth, dy, CV_32F, 0, 1);
        };
    }
#else
    (void)canny;
#endif
    bench::time_against(
        state, peer, [&] { benchmark::DoNotOptimize(effects::make_effect("edges", context, {})); });
    bench::count_pixels(state, double(e.colour.size()));
}

void BM_Scale_EdgesVsSobel(benchmark::State& state) {
    edges_against(state, false);
}
BENCHMARK(BM_Scale_EdgesVsSobel)
    ->Apply(bench::every_size)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

void BM_Scale_EdgesVsCanny(benchmark::State& state) {
    edges_against(state, true);
}
BENCHMARK(BM_Scale_EdgesVsCanny)
    ->Apply(bench::every_size)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

std::filesystem::path epix_path(const EPix& e, const char* what) {
    return bench::scratch_dir() / (std::string(what) + std::to_string(e.width()) + "x" +
                                   std::to_string(e.height()) + ".epix.exr");
}

void BM_Scale_SaveEpix(benchmark::State& state) {
    const EPix& e = bench::city(state);
    const auto ours = epix_path(e, "ours"), theirs = epix_path(e, "oiio");
    save_epix(e, ours);
    // The peer writes the very channels (names, types, compression) our file holds.
    const OIIO::ImageBuf same(ours.string());
    OIIO::ImageBuf peer_buf(same.spec());
    OIIO::ImageBufAlgo::copy(peer_buf, same);
    bench::time_against(state,
                        {.name = "OIIO write of the same channels",
                         .run = [&] { peer_buf.write(theirs.string()); },
                         .copy_bytes = canvas_bytes(e)},
                        [&] { save_epix(e, ours); });
    bench::count_pixels(state, double(e.colour.size()));
}
BENCHMARK(BM_Scale_SaveEpix)
    ->Apply(bench::every_size)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

void BM_Scale_LoadEpix(benchmark::State& state) {
    const EPix& e = bench::city(state);
    const auto path = epix_path(e, "load");
    save_epix(e, path);
    bench::time_against(state,
                        {.name = "OIIO read of every channel",
                         .run =
                             [&] {
                                 auto in = OIIO::ImageInput::open(path.string());
                                 const OIIO::ImageSpec& spec = in->spec();
                                 std::vector<unsigned char> pixels(spec.image_bytes(true));
                                 in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UNKNOWN,
                                                pixels.data());
                                 benchmark::DoNotOptimize(pixels.data());
                             },
                         .copy_bytes = canvas_bytes(e)},
                        [&] { benchmark::DoNotOptimize(load(path)); });
    bench::count_pixels(state, double(e.colour.size()));
}
BENCHMARK(BM_Scale_LoadEpix)
    ->Apply(bench::every_size)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

} // namespace
