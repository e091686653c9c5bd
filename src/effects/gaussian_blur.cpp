#include "gaussian_blur.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "capriccio/core/parallel_for.h"
#include "core/simd_clones.h"
#include "gaussian_kernel_blur.h"
#include "mirror_index.h"

namespace capriccio::effects {
namespace {

/// One extended box: 2r+1 taps of weight 1 and one tap of weight `alpha` at each end, scaled
/// by `norm`. Three of them give a Gaussian of the requested variance exactly.
struct ExtendedBox {
    int r = 0;
    float alpha = 0;
    float norm = 1;
    int pad() const noexcept { return r + 1; }
};

ExtendedBox extended_box(double sigma) {
    const double v = sigma * sigma / 3.0; // variance of each of the three passes
    const int r = int(std::floor((std::sqrt(12.0 * v + 1.0) - 1.0) / 2.0));
    const double box_v = r * (r + 1.0) / 3.0;
    const double alpha = (2.0 * r + 1.0) * (v - box_v) / (2.0 * ((r + 1.0) * (r + 1.0) - v));
    return {r, float(alpha), float(1.0 / (2.0 * r + 1.0 + 2.0 * alpha))};
}

/// Fills the `pad` entries of `stride` floats before and after the n interior entries of `buf`
/// (which points at the first padding entry) with their mirror images.
void fill_padding(float* buf, int n, int pad, int stride) {
    float* interior = buf + std::ptrdiff_t(pad) * stride;
    for (int i = -pad; i < 0; ++i)
        std::copy_n(interior + std::ptrdiff_t(mirror(i, n)) * stride, stride,
                    interior + std::ptrdiff_t(i) * stride);
    for (int i = n; i < n + pad; ++i)
        std::copy_n(interior + std::ptrdiff_t(mirror(i, n)) * stride, stride,
                    interior + std::ptrdiff_t(i) * stride);
}

/// One extended box along a padded sequence of n entries of W floats each (a row's pixels:
/// W = 4, or a strip of rows: W = strip width). `in` and `out` point at entry 0 and have
/// k.pad() entries of padding on each side. W is a constant so the inner loops vectorise.
template <int W>
void box_pass(const float* __restrict in, float* __restrict out, int n, const ExtendedBox& k) {
    float s[W] = {};
    for (int j = -k.r; j <= k.r; ++j)
        for (int c = 0; c < W; ++c)
            s[c] += in[std::ptrdiff_t(j) * W + c];
    const float alpha = k.alpha, norm = k.norm;
    for (int x = 0; x < n; ++x) {
        const float* lo = in + std::ptrdiff_t(x - k.r - 1) * W; // the end taps
        const float* hi = in + std::ptrdiff_t(x + k.r + 1) * W;
        const float* leave = lo + W; // entry x − r leaves the running sum
        float* o = out + std::ptrdiff_t(x) * W;
        for (int c = 0; c < W; ++c) {
            o[c] = norm * (s[c] + alpha * (lo[c] + hi[c]));
            s[c] += hi[c] - leave[c];
        }
    }
}

/// Three passes ping-ponging between two padded buffers; the result ends in `a`.
template <int W>
void three_passes(std::vector<float>& a, std::vector<float>& b, int n, const ExtendedBox& k) {
    const int pad = k.pad();
    const std::ptrdiff_t origin = std::ptrdiff_t(pad) * W;
    for (int pass = 0; pass < 3; ++pass) {
        fill_padding(a.data(), n, pad, W);
        box_pass<W>(a.data() + origin, b.data() + origin, n, k);
        std::swap(a, b);
    }
}

/// The row passes from `src` into `dst` (the same plane, or one of its size).
void blur_rows(const Plane<Rgba>& src, Plane<Rgba>& dst, const ExtendedBox& k, int threads) {
    const int w = src.width(), h = src.height();
    parallel_for(
        0, h,
        [&](int y0, int y1) {
            const std::size_t len = std::size_t(w + 2 * k.pad()) * 4;
            std::vector<float> a(len), b(len);
            for (int y = y0; y < y1; ++y) {
                const float* in = reinterpret_cast<const float*>(src.row(y).data());
                std::copy_n(in, std::size_t(w) * 4, a.data() + k.pad() * 4);
                three_passes<4>(a, b, w, k);
                std::copy_n(a.data() + k.pad() * 4, std::size_t(w) * 4,
                            reinterpret_cast<float*>(dst.row(y).data()));
            }
        },
        threads, 8);
}

/// One extended box of the rows' sums `sum` (n floats) into `out`: `lo` and `hi` are the end
/// taps' rows, `leave` the row that leaves the running sum. `ahead`, when not null (the image's
/// next `hi` in the first pass; the rings are in the cache), is fetched into the cache
/// meanwhile: when it was added, sigma 32 went 77–78 → 69–70 ms at 3840×2160 and sigma 8
/// stayed within this machine's noise.
inline void box_row(const float* __restrict lo, const float* __restrict hi,
                    const float* __restrict leave, float* __restrict sum, float* __restrict out,
                    const float* ahead, int n, const ExtendedBox& k) noexcept {
    const float alpha = k.alpha, norm = k.norm;
    for (int i = 0; ahead && i < n; i += 16)
        __builtin_prefetch(ahead + i);
    for (int i = 0; i < n; ++i) {
        out[i] = norm * (sum[i] + alpha * (lo[i] + hi[i]));
        sum[i] += hi[i] - leave[i];
    }
}

/// The column passes of the `width` floats from float c0 of every row, in place. The three
/// boxes run down the rows together, each r + 1 rows behind the one before, and keep the rows
/// the next one still reads in rings of 2r + 3 rows (which hold every row of a shorter image).
/// So the image is read and written once, in order: gathering short pieces of every row into a
/// column buffer had cost more than the sums, as every row lies in another page.
CAPRICCIO_SIMD_CLONES
void blur_strip(float* data, std::ptrdiff_t stride, int h, int c0, int width, const ExtendedBox& k,
                std::vector<float>& scratch) {
    const int ring = 2 * k.r + 3, lag = k.r + 1;
    scratch.assign(std::size_t(2 * ring + 3) * std::size_t(width), 0.0f);
    float* rings[2] = {scratch.data(), scratch.data() + std::ptrdiff_t(ring) * width};
    float* sums[3];
    for (int p = 0; p < 3; ++p)
        sums[p] = scratch.data() + std::ptrdiff_t(2 * ring + p) * width;
    // Row i of pass p's input (mirrored): the image for the first pass, else a ring.
    auto input = [&](int p, int i) -> const float* {
        const int m = mirror(i, h);
        return p == 0 ? data + m * stride + c0 : rings[p - 1] + std::ptrdiff_t(m % ring) * width;
    };
    auto output = [&](int p, int j) {
        return p == 2 ? data + j * stride + c0 : rings[p] + std::ptrdiff_t(j % ring) * width;
    };
    for (int t = 0; t < h + 2 * lag; ++t)
        for (int p = 0; p < 3; ++p) {
            const int j = t - p * lag; // the row pass p makes at this step
            if (j < 0 || j >= h)
                continue;
            if (j == 0) // the running sum of rows −r … r
                for (int i = -k.r; i <= k.r; ++i) {
                    const float* row = input(p, i);
                    for (int c = 0; c < width; ++c)
                        sums[p][c] += row[c];
                }
            box_row(input(p, j - k.r - 1), input(p, j + k.r + 1), input(p, j - k.r), sums[p],
                    output(p, j), p == 0 ? input(p, j + k.r + 2) : nullptr, width, k);
        }
}

void blur_columns(Plane<Rgba>& image, const ExtendedBox& k, int threads) {
    const int w = image.width(), h = image.height();
    const int floats = 4 * w;
    // Strips narrow enough that their rings and sums stay in the core's cache (256 KB), and
    // at least one per thread.
    const int scratch_rows = 2 * (2 * k.r + 3) + 3;
    const int fit = std::max(64, 65536 / scratch_rows / 16 * 16);
    const int cores = resolve_thread_count(threads);
    const int share = (floats + cores - 1) / cores;
    const int strip = std::min(fit, (share + 15) / 16 * 16);
    const int strips = (floats + strip - 1) / strip;
    float* data = reinterpret_cast<float*>(image.data());
    parallel_for(
        0, strips,
        [&](int s0, int s1) {
            std::vector<float> scratch;
            for (int s = s0; s < s1; ++s)
                blur_strip(data, floats, h, s * strip, std::min(strip, floats - s * strip), k,
                           scratch);
        },
        threads, 1);
}

/// Half the size into `dst`: the mean of each 2 × 2 block (the last row or column repeated
/// when odd). `dst`'s memory is reused when it has the size already.
void half_size(const Plane<Rgba>& src, Plane<Rgba>& dst, int threads) {
    const int w = (src.width() + 1) / 2, h = (src.height() + 1) / 2;
    if (dst.width() != w || dst.height() != h)
        dst = Plane<Rgba>(w, h);
    parallel_for(
        0, h,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                const Rgba* r0 = src.row(2 * y).data();
                const Rgba* r1 = src.row(std::min(2 * y + 1, src.height() - 1)).data();
                Rgba* out = dst.row(y).data();
                for (int x = 0; x < w; ++x) {
                    const int a = 2 * x, b = std::min(2 * x + 1, src.width() - 1);
                    out[x] = {0.25f * (r0[a].r + r0[b].r + r1[a].r + r1[b].r),
                              0.25f * (r0[a].g + r0[b].g + r1[a].g + r1[b].g),
                              0.25f * (r0[a].b + r0[b].b + r1[a].b + r1[b].b),
                              0.25f * (r0[a].a + r0[b].a + r1[a].a + r1[b].a)};
                }
            }
        },
        threads, 8);
}

/// One row of the binomial blur of sigma 1 (below): the vertical pass of the five rows a … e
/// into `mid` (2 mirrored pixels of padding on each side, filled here), then the horizontal
/// pass into `out`. Plain loops over the floats of the row, so they vectorise.
CAPRICCIO_SIMD_CLONES
void binomial_row(const float* a, const float* b, const float* c, const float* d, const float* e,
                  float* __restrict mid, float* __restrict out, int w) noexcept {
    const int n = 4 * w;
    float* m = mid + 8;
    for (int i = 0; i < n; ++i)
        m[i] = (a[i] + e[i]) + 4.0f * (b[i] + d[i]) + 6.0f * c[i];
    for (int k = 0; k < 4; ++k) { // pixels −1, −2, w, w + 1 mirror 0, 1, w − 1, w − 2
        m[k - 4] = m[mirror(0, w) * 4 + k];
        m[k - 8] = m[mirror(1, w) * 4 + k];
        m[n + k] = m[mirror(w, w) * 4 + k];
        m[n + 4 + k] = m[mirror(w + 1, w) * 4 + k];
    }
    constexpr float kNorm = 1.0f / 256.0f; // (1 + 4 + 6 + 4 + 1)², both passes at once
    for (int i = 0; i < n; ++i)
        out[i] = ((m[i - 8] + m[i + 8]) + 4.0f * (m[i - 4] + m[i + 4]) + 6.0f * m[i]) * kNorm;
}

/// The blur of sigma 1 exactly: the binomial kernel (1 4 6 4 1) / 16, whose variance is 1,
/// along both axes, with mirrored borders as elsewhere here. A third of the time of the three
/// extended boxes at this size, which carry a row or column strip in and out of scratch.
void binomial_blur(const Plane<Rgba>& src, Plane<Rgba>& dst, int threads) {
    const int w = src.width(), h = src.height();
    parallel_for(
        0, h,
        [&](int y0, int y1) {
            std::vector<float> mid(std::size_t(w + 4) * 4);
            auto row = [&](int y) {
                return reinterpret_cast<const float*>(src.row(mirror(y, h)).data());
            };
            for (int y = y0; y < y1; ++y)
                binomial_row(row(y - 2), row(y - 1), row(y), row(y + 1), row(y + 2), mid.data(),
                             reinterpret_cast<float*>(dst.row(y).data()), w);
        },
        threads, 8);
}

/// Where full-resolution pixel i samples a level `scale` times smaller of n pixels.
struct Tap {
    int i0 = 0, i1 = 0;
    float f = 0;
};
Tap tap(int i, int scale, int n) {
    const double u = std::clamp((i + 0.5) / scale - 0.5, 0.0, double(n - 1));
    const int i0 = int(u);
    return {i0, std::min(i0 + 1, n - 1), float(u - i0)};
}

inline Rgba mix(const Rgba& a, const Rgba& b, float t) noexcept {
    return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t,
            a.a + (b.a - a.a) * t};
}

/// The largest sigma, NaNs ignored, as std::max over the plane gives it (0 when none is
/// positive): an integer maximum of the bits, which vectorises (positive floats order as their
/// bits, and every negative one's bits are negative).
float largest_sigma(const Plane<float>& sigma) noexcept {
    const float* s = sigma.data();
    std::int32_t largest = 0;
    for (std::size_t i = 0; i < sigma.size(); ++i) {
        std::int32_t bits;
        std::memcpy(&bits, s + i, sizeof(bits));
        bits = bits > 0x7f800000 ? 0 : bits; // NaN (positive bits): ignored
        largest = std::max(largest, bits);
    }
    float out;
    std::memcpy(&out, &largest, sizeof(out));
    return out;
}

/// For x ≥ 1 and finite: std::ilogb(x), from the exponent bits.
inline int exponent_of(float x) noexcept {
    std::int32_t bits;
    std::memcpy(&bits, &x, sizeof(bits));
    return (bits >> 23) - 127;
}

} // namespace

void gaussian_blur(Plane<Rgba>& image, double sigma, int threads) {
    if (!(sigma > 0.0) || image.empty())
        return;
    if (sigma <= kKernelBlurLargestSigma) {
        kernel_blur(image, sigma, threads);
        return;
    }
    const ExtendedBox k = extended_box(sigma);
    blur_rows(image, image, k, threads);
    blur_columns(image, k, threads);
}

void variable_blur(const Plane<Rgba>& image, const Plane<float>& sigma, Plane<Rgba>& out,
                   int threads) {
    VariableBlurLevels levels;
    variable_blur(image, sigma, out, levels, threads);
}

void variable_blur(const Plane<Rgba>& image, const Plane<float>& sigma, Plane<Rgba>& out,
                   VariableBlurLevels& levels, int threads) {
    const int w = image.width(), h = image.height();
    const float largest = largest_sigma(sigma);
    if (out.width() != w || out.height() != h)
        out = Plane<Rgba>(w, h);
    if (!(largest > 0.0f)) {
        std::copy(image.pixels().begin(), image.pixels().end(), out.pixels().begin());
        return;
    }
    // Level 0 is the image; level k ≥ 1 has sigma 2^(k−1) and is stored 2^(k−1) times smaller.
    // Level 1 is blurred in `out` itself, which each pixel then reads only at its own place.
    // Variances (in full-size pixels²) are tracked so each level gets exactly the blur that
    // brings it to its sigma, counting the 2 × 2 means and the bilinear reading back.
    binomial_blur(image, out, threads);               // level 1, from the image straight into `out`
    std::vector<Plane<Rgba>>& coarse = levels.coarse; // levels 2, 3, ...
    std::size_t used = 0;
    std::vector<float> level_sigma{0.0f, 1.0f};
    double stored_variance = 1.0;
    for (int k = 2; level_sigma.back() < largest; ++k) {
        const int scale = 1 << (k - 1);
        const double target_sigma = std::ldexp(1.0, k - 1);
        if (coarse.size() <= used)
            coarse.emplace_back();
        Plane<Rgba>& level = coarse[used];
        half_size(used == 0 ? out : coarse[used - 1], level, threads);
        stored_variance += double(scale) * scale / 16.0; // the 2 × 2 mean
        const double wanted = target_sigma * target_sigma - double(scale) * scale / 6.0;
        const double extra = std::max(0.0, wanted - stored_variance);
        gaussian_blur(level, std::sqrt(extra) / scale, threads);
        stored_variance = std::max(wanted, stored_variance);
        const bool last = level.width() == 1 && level.height() == 1;
        ++used;
        level_sigma.push_back(float(target_sigma));
        if (last)
            break;
    }
    coarse.resize(used);
    const int top = int(level_sigma.size()) - 1;
    std::vector<std::vector<Tap>> columns(coarse.size());
    for (std::size_t c = 0; c < coarse.size(); ++c)
        for (int x = 0; x < w; ++x)
            columns[c].push_back(tap(x, 2 << c, coarse[c].width()));

    parallel_for(
        0, h,
        [&](int y0, int y1) {
            // Each coarse level's row at this y, interpolated vertically once per row.
            std::vector<std::vector<Rgba>> rows(coarse.size());
            for (std::size_t c = 0; c < coarse.size(); ++c)
                rows[c].resize(std::size_t(coarse[c].width()));
            for (int y = y0; y < y1; ++y) {
                for (std::size_t c = 0; c < coarse.size(); ++c) {
                    const Tap ty = tap(y, 2 << c, coarse[c].height());
                    const Rgba* a = coarse[c].row(ty.i0).data();
                    const Rgba* b = coarse[c].row(ty.i1).data();
                    for (std::size_t i = 0; i < rows[c].size(); ++i)
                        rows[c][i] = mix(a[i], b[i], ty.f);
                }
                const float* s = sigma.row(y).data();
                const Rgba* in = image.row(y).data();
                Rgba* o = out.row(y).data(); // level 1 until written
                auto at_level = [&](int l, int x) {
                    if (l == 0)
                        return in[x];
                    if (l == 1)
                        return o[x];
                    const std::size_t c = std::size_t(l - 2);
                    const Tap& tx = columns[c][std::size_t(x)];
                    return mix(rows[c][std::size_t(tx.i0)], rows[c][std::size_t(tx.i1)], tx.f);
                };
                for (int x = 0; x < w; ++x) {
                    const float sx = s[x];
                    if (!(sx > 0.0f)) {
                        o[x] = in[x];
                    } else if (sx >= level_sigma[std::size_t(top)]) {
                        o[x] = at_level(top, x);
                    } else {
                        // Level lo has sigma ≤ s < the sigma of lo + 1.
                        const int lo = sx < 1.0f ? 0 : std::min(top - 1, 1 + exponent_of(sx));
                        const float s0 = level_sigma[std::size_t(lo)];
                        const float s1 = level_sigma[std::size_t(lo + 1)];
                        const float t = std::clamp((sx - s0) / (s1 - s0), 0.0f, 1.0f);
                        o[x] = mix(at_level(lo, x), at_level(lo + 1, x), t);
                    }
                }
            }
        },
        threads, 8);
}

Plane<Rgba> variable_blur(const Plane<Rgba>& image, const Plane<float>& sigma, int threads) {
    Plane<Rgba> out;
    variable_blur(image, sigma, out, threads);
    return out;
}

} // namespace capriccio::effects
