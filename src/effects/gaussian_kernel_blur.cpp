#include "gaussian_kernel_blur.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "capriccio/core/parallel_for.h"
#include "core/simd_clones.h"
#include "mirror_index.h"

namespace capriccio::effects {
namespace {

/// Weights w[0] … w[R] of offsets 0, ±1, … ±R, summing to 1: exp(−k² / 2s²) with the width s
/// found by bisection so that the variance Σ k² w is sigma² (the samples of a Gaussian of
/// sigma itself have a smaller one when sigma is under a pixel or so).
std::vector<float> gaussian_taps(double sigma) {
    const int radius = std::max(1, int(std::ceil(3.0 * sigma)));
    auto weights = [radius](double s) { // exp(−k² / 2s²), unnormalised
        std::vector<double> w(std::size_t(radius) + 1);
        for (int k = 0; k <= radius; ++k)
            w[std::size_t(k)] = std::exp(-double(k) * k / (2.0 * s * s));
        return w;
    };
    auto variance = [radius](const std::vector<double>& w) {
        double total = w[0], second = 0;
        for (int k = 1; k <= radius; ++k) {
            total += 2.0 * w[std::size_t(k)];
            second += 2.0 * double(k) * k * w[std::size_t(k)];
        }
        return second / total;
    };
    double lo = 1e-3, hi = 1e3; // the variance grows with s, to radius(radius + 1)/3 > sigma²
    for (int i = 0; i < 100; ++i) {
        const double mid = std::sqrt(lo * hi);
        (variance(weights(mid)) < sigma * sigma ? lo : hi) = mid;
    }
    const std::vector<double> w = weights(std::sqrt(lo * hi));
    double total = w[0];
    for (int k = 1; k <= radius; ++k)
        total += 2.0 * w[std::size_t(k)];
    std::vector<float> taps;
    for (double v : w)
        taps.push_back(float(v / total));
    return taps;
}

/// One row of the result: the column kernel of the 2R + 1 rows `rows` (centre rows[R]) into
/// `mid` (R mirrored pixels of padding on each side, filled here), then the row kernel into
/// `out`; w pixels. R is a constant so that each float's taps add up in a register.
template <int R>
CAPRICCIO_SIMD_CLONES_NOINLINE void kernel_row(const float* const* rows, const float* taps,
                                               float* __restrict mid, float* __restrict out,
                                               int w) noexcept {
    const int n = 4 * w;
    float* __restrict m = mid + 4 * R;
    float t[R + 1];
    const float* r[2 * R + 1];
    for (int k = 0; k <= R; ++k)
        t[k] = taps[k];
    for (int k = 0; k <= 2 * R; ++k)
        r[k] = rows[k];
    for (int i = 0; i < n; ++i) {
        float s = t[0] * r[R][i];
#pragma GCC unroll 16
        for (int k = 1; k <= R; ++k)
            s += t[k] * (r[R - k][i] + r[R + k][i]);
        m[i] = s;
    }
    for (int p = 1; p <= R; ++p)
        for (int c = 0; c < 4; ++c) {
            m[4 * -p + c] = m[4 * mirror(-p, w) + c];
            m[4 * (w - 1 + p) + c] = m[4 * mirror(w - 1 + p, w) + c];
        }
    for (int i = 0; i < n; ++i) {
        float s = t[0] * m[i];
#pragma GCC unroll 16
        for (int k = 1; k <= R; ++k)
            s += t[k] * (m[i - 4 * k] + m[i + 4 * k]);
        out[i] = s;
    }
}

using KernelRow = void (*)(const float* const*, const float*, float*, float*, int) noexcept;

/// kernel_row by radius, for every radius that sigmas up to kKernelBlurLargestSigma take
/// (⌈3σ⌉ ≤ 9; a radius is at least 1).
constexpr KernelRow kKernelRows[] = {nullptr,        &kernel_row<1>, &kernel_row<2>, &kernel_row<3>,
                                     &kernel_row<4>, &kernel_row<5>, &kernel_row<6>, &kernel_row<7>,
                                     &kernel_row<8>, &kernel_row<9>};
static_assert(std::size(kKernelRows) - 1 >= 3.0 * kKernelBlurLargestSigma);

/// A band of rows y0 … y1 − 1 that one thread writes, with copies of the R original rows on
/// either side that its neighbours overwrite meanwhile.
struct Band {
    int y0 = 0, y1 = 0;
    std::vector<float> above, below;
};

} // namespace

void kernel_blur(Plane<Rgba>& image, double sigma, int threads) {
    const int w = image.width(), h = image.height();
    if (!(sigma > 0.0) || image.empty())
        return;
    if (!(sigma <= kKernelBlurLargestSigma)) // no kernel_row beyond its radius
        throw std::invalid_argument("kernel_blur: sigma " + std::to_string(sigma) +
                                    " is beyond the kernel's largest, 3");
    const std::vector<float> taps = gaussian_taps(sigma);
    const int radius = int(taps.size()) - 1;
    const KernelRow row = kKernelRows[radius];
    const std::size_t n = std::size_t(w) * 4;
    float* data = reinterpret_cast<float*>(image.data());
    auto image_row = [&](int y) { return data + std::ptrdiff_t(y) * std::ptrdiff_t(n); };

    // Bands of at least R + 1 rows, so that only the first and last mirror rows of their own.
    const int count = std::clamp(h / (radius + 1), 1, resolve_thread_count(threads));
    std::vector<Band> bands;
    bands.resize(std::size_t(count));
    for (int b = 0; b < count; ++b) {
        Band& band = bands[std::size_t(b)];
        band.y0 = int(std::int64_t(h) * b / count);
        band.y1 = int(std::int64_t(h) * (b + 1) / count);
        const int above = std::min(radius, band.y0), below = std::min(radius, h - band.y1);
        band.above.resize(std::size_t(above) * n);
        band.below.resize(std::size_t(below) * n);
        std::copy_n(image_row(band.y0 - above), band.above.size(), band.above.data());
        std::copy_n(image_row(band.y1), band.below.size(), band.below.data());
    }
    parallel_for(
        0, count,
        [&](int b0, int b1) {
            // The original rows y − R … y, which this band has overwritten or is about to.
            std::vector<float> ring(std::size_t(radius + 1) * n);
            std::vector<float> mid(n + std::size_t(8 * radius));
            std::vector<const float*> rows(std::size_t(2 * radius + 1));
            for (int b = b0; b < b1; ++b) {
                const Band& band = bands[std::size_t(b)];
                auto original = [&](int y, int m) -> const float* {
                    if (m < band.y0)
                        return band.above.data() + std::size_t(m - (band.y0 - radius)) * n;
                    if (m >= band.y1)
                        return band.below.data() + std::size_t(m - band.y1) * n;
                    if (m <= y)
                        return ring.data() + std::size_t(m % (radius + 1)) * n;
                    return image_row(m);
                };
                for (int y = band.y0; y < band.y1; ++y) {
                    std::copy_n(image_row(y), n, ring.data() + std::size_t(y % (radius + 1)) * n);
                    for (int k = -radius; k <= radius; ++k)
                        rows[std::size_t(k + radius)] = original(y, mirror(y + k, h));
                    row(rows.data(), taps.data(), mid.data(), image_row(y), w);
                }
            }
        },
        threads, 1);
}

} // namespace capriccio::effects
