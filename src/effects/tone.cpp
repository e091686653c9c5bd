#include "tone.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "capriccio/core/parallel_for.h"
#include "effect_support.h"

namespace capriccio::effects {

Plane<float> tone_plane(const Plane<Rgba>& image, int threads) {
    Plane<float> tone(image.width(), image.height());
    parallel_for(
        0, image.height(),
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                const Rgba* in = image.row(y).data();
                float* out = tone.row(y).data();
                for (int x = 0; x < image.width(); ++x) {
                    const Rgba& p = in[x];
                    const float over_white = luminance({p.r, p.g, p.b}) + (1.0f - p.a);
                    out[x] = std::clamp(linear_to_srgb(std::max(over_white, 0.0f)), 0.0f, 1.0f);
                }
            }
        },
        threads);
    return tone;
}

namespace {

std::vector<float> gaussian_kernel(float sigma) {
    const int radius = std::max(1, int(std::ceil(3.0f * sigma)));
    std::vector<float> k(std::size_t(2 * radius + 1));
    float sum = 0;
    for (int i = -radius; i <= radius; ++i) {
        const float w = std::exp(-0.5f * float(i * i) / (sigma * sigma));
        k[std::size_t(i + radius)] = w;
        sum += w;
    }
    for (float& w : k)
        w /= sum;
    return k;
}

/// One box blur of radius r along rows (edges clamped): a running sum, O(1) per pixel.
void box_rows(const Plane<float>& in, Plane<float>& out, int r, int threads) {
    const int w = in.width();
    parallel_for(
        0, in.height(),
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                const float* src = in.row(y).data();
                float* dst = out.row(y).data();
                double sum = 0;
                for (int i = -r - 1; i < r; ++i)
                    sum += src[std::clamp(i, 0, w - 1)];
                for (int x = 0; x < w; ++x) {
                    sum +=
                        double(src[std::min(x + r, w - 1)]) - double(src[std::max(x - r - 1, 0)]);
                    dst[x] = float(sum / double(2 * r + 1));
                }
            }
        },
        threads);
}

/// One box blur of radius r along columns: a running sum of whole rows.
void box_columns(const Plane<float>& in, Plane<float>& out, int r, int threads) {
    const int w = in.width(), h = in.height();
    const float scale = 1.0f / float(2 * r + 1);
    // Bands of columns, each with its own running sum.
    parallel_for(
        0, w,
        [&](int x0, int x1) {
            const int n = x1 - x0;
            std::vector<double> sum(std::size_t(n), 0.0);
            for (int i = -r - 1; i < r; ++i) {
                const float* src = in.row(std::clamp(i, 0, h - 1)).data() + x0;
                for (int x = 0; x < n; ++x)
                    sum[std::size_t(x)] += src[x];
            }
            for (int y = 0; y < h; ++y) {
                const float* add = in.row(std::min(y + r, h - 1)).data() + x0;
                const float* drop = in.row(std::max(y - r - 1, 0)).data() + x0;
                float* dst = out.row(y).data() + x0;
                for (int x = 0; x < n; ++x) {
                    sum[std::size_t(x)] += double(add[x]) - double(drop[x]);
                    dst[x] = float(sum[std::size_t(x)]) * scale;
                }
            }
        },
        threads, 64);
}

} // namespace

Plane<float> gaussian_blur(const Plane<float>& plane, float sigma, int threads) {
    if (!(sigma > 0.0f))
        return plane;
    const int w = plane.width(), h = plane.height();
    if (sigma > 2.0f) {
        // Three box blurs of equal width have the Gaussian's variance (within a rounding of
        // the width) at a cost that does not grow with sigma.
        const int r =
            std::max(1, int(std::lround((std::sqrt(4.0f * sigma * sigma + 1.0f) - 1.0f) * 0.5f)));
        Plane<float> a = plane, b(w, h);
        for (int pass = 0; pass < 3; ++pass) {
            box_rows(a, b, r, threads);
            std::swap(a, b);
        }
        for (int pass = 0; pass < 3; ++pass) {
            box_columns(a, b, r, threads);
            std::swap(a, b);
        }
        return a;
    }
    const std::vector<float> k = gaussian_kernel(sigma);
    const int radius = int(k.size() / 2);
    // Horizontal pass into `across`, vertical pass into `out`; rows are independent.
    Plane<float> across(w, h), out(w, h);
    parallel_for(
        0, h,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                const float* in = plane.row(y).data();
                float* o = across.row(y).data();
                for (int x = 0; x < w; ++x) {
                    float s = 0;
                    for (int i = -radius; i <= radius; ++i)
                        s += k[std::size_t(i + radius)] * in[std::clamp(x + i, 0, w - 1)];
                    o[x] = s;
                }
            }
        },
        threads);
    parallel_for(
        0, h,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                float* o = out.row(y).data();
                std::fill(o, o + w, 0.0f);
                for (int i = -radius; i <= radius; ++i) {
                    const float* in = across.row(std::clamp(y + i, 0, h - 1)).data();
                    const float kw = k[std::size_t(i + radius)];
                    for (int x = 0; x < w; ++x)
                        o[x] += kw * in[x];
                }
            }
        },
        threads);
    return out;
}

Plane<glm::vec2> tone_gradient_axis(const Plane<float>& tone, float smoothing, glm::vec2 fallback,
                                    int threads) {
    const int w = tone.width(), h = tone.height();
    const Plane<float> smooth = gaussian_blur(tone, smoothing, threads);
    // Structure tensor g gᵀ of the central-difference gradient.
    Plane<float> jxx(w, h), jxy(w, h), jyy(w, h);
    parallel_for(
        0, h,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                const float* up = smooth.row(std::max(y - 1, 0)).data();
                const float* mid = smooth.row(y).data();
                const float* down = smooth.row(std::min(y + 1, h - 1)).data();
                const float sy = (y > 0 && y < h - 1) ? 0.5f : 1.0f;
                for (int x = 0; x < w; ++x) {
                    const int xl = std::max(x - 1, 0), xr = std::min(x + 1, w - 1);
                    const float gx = (mid[xr] - mid[xl]) / float(std::max(xr - xl, 1));
                    const float gy = (down[x] - up[x]) * sy;
                    jxx.at(x, y) = gx * gx;
                    jxy.at(x, y) = gx * gy;
                    jyy.at(x, y) = gy * gy;
                }
            }
        },
        threads);
    const float average = 2.0f * std::max(smoothing, 1.0f);
    jxx = gaussian_blur(jxx, average, threads);
    jxy = gaussian_blur(jxy, average, threads);
    jyy = gaussian_blur(jyy, average, threads);
    // A gradient of 0.0003 per pixel (a tone step of 0.03 over 100 px) equals the fallback's
    // pull: a gentle shading already turns the lines, 8-bit banding noise barely does.
    constexpr float kFallbackWeight = 0.0003f * 0.0003f;
    Plane<glm::vec2> axis(w, h);
    parallel_for(
        0, h,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y)
                for (int x = 0; x < w; ++x) {
                    const float a = jxx.at(x, y) + kFallbackWeight * fallback.x * fallback.x;
                    const float b = jxy.at(x, y) + kFallbackWeight * fallback.x * fallback.y;
                    const float c = jyy.at(x, y) + kFallbackWeight * fallback.y * fallback.y;
                    // The major eigenvector of [[a, b], [b, c]].
                    const float theta = 0.5f * std::atan2(2.0f * b, a - c);
                    axis.at(x, y) = {std::cos(theta), std::sin(theta)};
                }
        },
        threads);
    return axis;
}

} // namespace capriccio::effects
