// Neighbourhood effects against OpenCV in the same run, on a 3840 × 2160 RGBA float image: the
// Gaussian blur at sigma 2 and 8 (ours: three extended boxes, cost independent of sigma), the
// depth-dependent blur, and the z-buffer edges against OpenCV's Sobel dx + dy on the depth.
// OpenCV's peers are built only when OpenCV is found (CAPRICCIO_HAVE_OPENCV).
#include "bench_support.h"
#include "capriccio/effects/effect.h"
#include "capriccio/geometry/geometry.h"
#include "capriccio/samples/sample_scenes.h"
#include "effects/gaussian_blur.h"

#include <algorithm>
#include <cmath>

#include <benchmark/benchmark.h>

#if CAPRICCIO_HAVE_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#endif

using namespace capriccio;

namespace {

const EPix& city_4k() {
    static const EPix e = render_sample_scene("city", {.width = 3840, .height = 2160});
    return e;
}

const Geometry& city_4k_geometry() {
    static const Geometry g = derive_geometry(city_4k());
    return g;
}

/// The depth with the sky at a finite far value, as a filter peer needs it.
const Plane<float>& finite_depth() {
    static const Plane<float> d = [] {
        Plane<float> p = city_4k().depth;
        for (float& v : p.pixels())
            v = std::isfinite(v) ? v : 1e4f;
        return p;
    }();
    return d;
}

void BM_OursGaussianBlur(benchmark::State& state) {
    Plane<Rgba> image = city_4k().colour;
    const double sigma = double(state.range(0));
    const int threads = int(state.range(1));
    for (auto _ : state) {
        effects::gaussian_blur(image, sigma, threads);
        benchmark::DoNotOptimize(image.data());
    }
    state.SetLabel(threads == 1 ? "1 thread" : "every core");
}
BENCHMARK(BM_OursGaussianBlur)
    ->ArgsProduct({{2, 8, 32}, {1, 0}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_OursDepthBlur(benchmark::State& state) {
    const Plane<Rgba>& image = city_4k().colour;
    // Distance blur: sharp to 20, growing to 8 px at 120 and beyond.
    Plane<float> sigma(image.width(), image.height());
    for (std::size_t i = 0; i < sigma.size(); ++i) {
        const float z = city_4k().depth.data()[i];
        sigma.data()[i] =
            std::isfinite(z) ? 8.0f * std::clamp((z - 20.0f) / 100.0f, 0.0f, 1.0f) : 8.0f;
    }
    const int threads = int(state.range(0));
    // The output and the coarse levels are reused, as the uniform blur works in place; one
    // untimed round first faults their memory in (176 MB at this size), as the uniform blur's
    // image was before it.
    Plane<Rgba> out(image.width(), image.height());
    effects::VariableBlurLevels levels;
    effects::variable_blur(image, sigma, out, levels, threads);
    for (auto _ : state) {
        effects::variable_blur(image, sigma, out, levels, threads);
        benchmark::DoNotOptimize(out.data());
    }
    state.SetLabel(threads == 1 ? "1 thread" : "every core");
}
BENCHMARK(BM_OursDepthBlur)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_OursEdgesEffect(benchmark::State& state) {
    const EPix& e = city_4k();
    const Geometry& g = city_4k_geometry();
    const int threads = int(state.range(0));
    const effects::EffectContext context = bench::picture_context(e, &g, threads);
    for (auto _ : state)
        benchmark::DoNotOptimize(effects::make_effect("edges", context, {}));
    state.SetLabel(threads == 1 ? "1 thread" : "every core");
}
BENCHMARK(BM_OursEdgesEffect)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

#if CAPRICCIO_HAVE_OPENCV

cv::Mat as_mat(const Plane<Rgba>& p) {
    return cv::Mat(p.height(), p.width(), CV_32FC4, const_cast<Rgba*>(p.data())).clone();
}

void BM_OpenCVGaussianBlur(benchmark::State& state) {
    const cv::Mat src = as_mat(city_4k().colour);
    cv::Mat dst;
    const double sigma = double(state.range(0));
    const int threads = int(state.range(1));
    const int before = cv::getNumThreads();
    cv::setNumThreads(threads == 1 ? 1 : before);
    for (auto _ : state) {
        cv::GaussianBlur(src, dst, cv::Size(0, 0), sigma, sigma, cv::BORDER_REFLECT);
        benchmark::DoNotOptimize(dst.data);
    }
    cv::setNumThreads(before);
    state.SetLabel(threads == 1 ? "1 thread" : "every core");
}
BENCHMARK(BM_OpenCVGaussianBlur)
    ->ArgsProduct({{2, 8, 32}, {1, 0}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_OpenCVSobelDxDy(benchmark::State& state) {
    const Plane<float>& d = finite_depth();
    const cv::Mat depth(d.height(), d.width(), CV_32F, const_cast<float*>(d.data()));
    cv::Mat dx, dy;
    const int threads = int(state.range(0));
    const int before = cv::getNumThreads();
    cv::setNumThreads(threads == 1 ? 1 : before);
    for (auto _ : state) {
        cv::Sobel(depth, dx, CV_32F, 1, 0);
        cv::Sobel(depth, dy, CV_32F, 0, 1);
        benchmark::DoNotOptimize(dx.data);
        benchmark::DoNotOptimize(dy.data);
    }
    cv::setNumThreads(before);
    state.SetLabel(threads == 1 ? "1 thread" : "every core");
}
BENCHMARK(BM_OpenCVSobelDxDy)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

#endif

} // namespace
