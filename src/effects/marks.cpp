#include "marks.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "capriccio/core/parallel_for.h"
#include "capriccio/core/random.h"
#include "capriccio/geometry/geometry.h"

namespace capriccio::effects {
namespace {

constexpr int kMaxSegments = 64;
constexpr int kBandRows = 32;

/// A hash of two integers to [0, 1): the grain's lattice and per-pixel tooth.
inline float hash01(std::uint32_t a, std::uint32_t b) noexcept {
    std::uint32_t h = a * 0x9e3779b1u ^ (b + 0x7f4a7c15u) * 0x85ebca6bu;
    h ^= h >> 15;
    h *= 0x2c1b3c6du;
    h ^= h >> 12;
    h *= 0x297a2d39u;
    h ^= h >> 15;
    return float(h >> 8) * 0x1.0p-24f;
}

/// Smooth value noise along a mark, in [0, 1).
inline float value_noise(std::uint32_t seed, float s) noexcept {
    const float f = std::floor(s);
    const float t = s - f, smooth = t * t * (3.0f - 2.0f * t);
    const auto i = std::uint32_t(std::int32_t(f) + 0x40000);
    return hash01(seed, i) + (hash01(seed, i + 1) - hash01(seed, i)) * smooth;
}

/// Coverage of a pixel `d` px from the centre line of a stroke `w` wide (a box filter).
inline float stroke_overlap(float d, float w) noexcept {
    const float half = 0.5f * w;
    return std::clamp(std::min(d + 0.5f, half) - std::max(d - 0.5f, -half), 0.0f, 1.0f);
}

/// Half the extent of a mark in any direction, with the anti-aliasing fringe.
float mark_reach(const Mark& m, const MarkStyle& style) noexcept {
    return 0.5f * style.length + m.wobble + 0.5f * style.width + 1.0f;
}

} // namespace

std::vector<Mark> scatter_marks(int width, int height, const MarkStyle& style, std::uint64_t seed) {
    std::vector<Mark> marks;
    if (!(style.density > 0.0f) || width <= 0 || height <= 0)
        return marks;
    const double cell = std::sqrt(1000.0 / double(style.density));
    const int cols = int(std::ceil(double(width) / cell));
    const int rows = int(std::ceil(double(height) / cell));
    std::vector<std::pair<double, Mark>> keyed;
    keyed.reserve(std::size_t(cols) * std::size_t(rows));
    const double two_pi = 2.0 * std::numbers::pi;
    for (int j = 0; j < rows; ++j)
        for (int i = 0; i < cols; ++i) {
            SplitMix64 r =
                random_stream(seed, std::uint64_t(j) * std::uint64_t(cols) + std::uint64_t(i));
            Mark m;
            m.centre = {float((i + r.uniform()) * cell), float((j + r.uniform()) * cell)};
            const double deg = double(style.direction) + double(style.spread) * r.uniform(-1, 1);
            const double rad = deg * std::numbers::pi / 180.0;
            m.along = {float(std::cos(rad)), float(-std::sin(rad))};
            m.wobble =
                0.25f * (1.0f - style.straightness) * style.length * float(r.uniform(0.5, 1.0));
            m.waves[0] = float(r.uniform(0.5, 1.2));
            m.waves[1] = float(r.uniform(1.5, 3.0));
            m.phases[0] = float(r.uniform(0, two_pi));
            m.phases[1] = float(r.uniform(0, two_pi));
            m.noise = std::uint32_t(r.uniform() * 4294967296.0);
            m.shade = float(r.uniform(-1, 1));
            const double key = r.uniform();
            if (m.centre.x < float(width) && m.centre.y < float(height))
                keyed.emplace_back(key, m);
        }
    // A random paint order, so no direction of the grid shows in which mark lies on top.
    std::stable_sort(keyed.begin(), keyed.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    marks.reserve(keyed.size());
    for (const auto& [key, m] : keyed)
        marks.push_back(m);
    return marks;
}

void rasterize_mark(const Mark& mark, const MarkStyle& style, const Plane<std::uint32_t>* clip,
                    int width, int y0, int y1, std::vector<MarkPixel>& out) {
    // The path as a polyline, its middle exactly at the centre.
    const int segments = std::clamp(int(std::ceil(style.length / 2.0f)), 2, kMaxSegments);
    std::array<glm::vec2, kMaxSegments + 1> points;
    std::array<float, kMaxSegments + 1> arc;
    const glm::vec2 side{-mark.along.y, mark.along.x};
    const float two_pi = 2.0f * std::numbers::pi_v<float>;
    auto offset = [&](float t) { // t in [-0.5, 0.5] of the length
        return mark.wobble * (0.65f * std::sin(two_pi * mark.waves[0] * t + mark.phases[0]) +
                              0.35f * std::sin(two_pi * mark.waves[1] * t + mark.phases[1]));
    };
    const float middle = offset(0.0f);
    for (int i = 0; i <= segments; ++i) {
        const float t = float(i) / float(segments) - 0.5f;
        points[std::size_t(i)] =
            mark.centre + mark.along * (t * style.length) + side * (offset(t) - middle);
        arc[std::size_t(i)] =
            i == 0 ? 0.0f
                   : arc[std::size_t(i - 1)] +
                         std::hypot(points[std::size_t(i)].x - points[std::size_t(i - 1)].x,
                                    points[std::size_t(i)].y - points[std::size_t(i - 1)].y);
    }
    const float reach = mark_reach(mark, style);
    const int ya = std::max(y0, int(std::floor(mark.centre.y - reach)));
    const int yb = std::min(y1, int(std::ceil(mark.centre.y + reach)) + 1);
    const int xa = std::max(0, int(std::floor(mark.centre.x - reach)));
    const int xb = std::min(width, int(std::ceil(mark.centre.x + reach)) + 1);
    std::uint32_t keep = 0;
    if (clip)
        keep = clip->at(mark_pixel_x(mark, clip->width()), mark_pixel_y(mark, clip->height()));
    // The grain's lattice is about a stroke width long, so breaks look like the paper's tooth.
    const float grain_period = std::max(1.5f, style.width);
    // Only pixels whose centre lies within half the width plus half a pixel of the path can be
    // covered: each row visits the span of the segments' boxes widened by that much (and a
    // pixel more, for rounding), instead of the whole square the mark could turn in.
    const float near_path = 0.5f * style.width + 0.5f + 1.0f;
    for (int y = ya; y < yb; ++y) {
        const float cy = float(y) + 0.5f;
        float lo = 1e30f, hi = -1e30f;
        for (int i = 0; i < segments; ++i) {
            const glm::vec2 a = points[std::size_t(i)], b = points[std::size_t(i + 1)];
            if (cy < std::min(a.y, b.y) - near_path || cy > std::max(a.y, b.y) + near_path)
                continue;
            lo = std::min(lo, std::min(a.x, b.x) - near_path);
            hi = std::max(hi, std::max(a.x, b.x) + near_path);
        }
        if (!(lo <= hi))
            continue;
        const int row_xa = std::max(xa, int(std::floor(lo - 0.5f)));
        const int row_xb = std::min(xb, int(std::ceil(hi - 0.5f)) + 1);
        const std::uint32_t* ids = clip ? clip->row(y).data() : nullptr;
        for (int x = row_xa; x < row_xb; ++x) {
            if (ids && ids[x] != keep)
                continue;
            const glm::vec2 p{float(x) + 0.5f, float(y) + 0.5f};
            float best = 1e30f, along = 0.0f;
            for (int i = 0; i < segments; ++i) {
                const glm::vec2 a = points[std::size_t(i)], b = points[std::size_t(i + 1)];
                const glm::vec2 ab = b - a, ap = p - a;
                const float len2 = std::max(ab.x * ab.x + ab.y * ab.y, 1e-12f);
                const float t = std::clamp((ap.x * ab.x + ap.y * ab.y) / len2, 0.0f, 1.0f);
                const float dx = ap.x - t * ab.x, dy = ap.y - t * ab.y;
                const float d2 = dx * dx + dy * dy;
                if (d2 < best) {
                    best = d2;
                    along =
                        arc[std::size_t(i)] + t * (arc[std::size_t(i + 1)] - arc[std::size_t(i)]);
                }
            }
            float c = stroke_overlap(std::sqrt(best), style.width);
            if (c <= 0.0f)
                continue;
            if (style.grain > 0.0f) {
                const float n =
                    0.65f * value_noise(mark.noise, along / grain_period) +
                    0.35f * hash01(mark.noise ^ std::uint32_t(x) * 0x27d4eb2du, std::uint32_t(y));
                c *= std::clamp((n - style.grain) * 4.0f + 1.0f, 0.0f, 1.0f);
                if (c <= 0.0f)
                    continue;
            }
            out.push_back({x, y, c});
        }
    }
}

Plane<Rgba> render_marks(const std::vector<Mark>& marks, const MarkStyle& style, int width,
                         int height, const Plane<std::uint32_t>* clip, int threads) {
    Plane<Rgba> layer(width, height);
    const int bands = (height + kBandRows - 1) / kBandRows;
    // Each band lists the marks that reach it, in paint order.
    std::vector<std::vector<std::uint32_t>> in_band(std::size_t(std::max(bands, 0)));
    for (std::size_t i = 0; i < marks.size(); ++i) {
        const float reach = mark_reach(marks[i], style);
        const int b0 = std::max(0, int(std::floor(marks[i].centre.y - reach)) / kBandRows);
        const int b1 = std::min(bands - 1, int(std::ceil(marks[i].centre.y + reach)) / kBandRows);
        for (int b = b0; b <= b1; ++b)
            in_band[std::size_t(b)].push_back(std::uint32_t(i));
    }
    parallel_for(
        0, bands,
        [&](int band0, int band1) {
            std::vector<MarkPixel> pixels;
            for (int b = band0; b < band1; ++b) {
                const int y0 = b * kBandRows, y1 = std::min(height, y0 + kBandRows);
                for (std::uint32_t index : in_band[std::size_t(b)]) {
                    const Mark& m = marks[index];
                    pixels.clear();
                    rasterize_mark(m, style, clip, width, y0, y1, pixels);
                    // Over, premultiplied: each mark covers those below it.
                    for (const MarkPixel& p : pixels) {
                        Rgba& d = layer.at(p.x, p.y);
                        const float keep = 1.0f - p.coverage;
                        d = {d.r * keep + m.colour.r * p.coverage,
                             d.g * keep + m.colour.g * p.coverage,
                             d.b * keep + m.colour.b * p.coverage, d.a * keep + p.coverage};
                    }
                }
                for (int y = y0; y < y1; ++y)
                    for (Rgba& d : layer.row(y))
                        if (d.a > 0.0f) {
                            const float inv = 1.0f / d.a;
                            d = {d.r * inv, d.g * inv, d.b * inv, std::min(d.a, 1.0f)};
                        }
            }
        },
        threads, 1);
    return layer;
}

Plane<std::uint32_t> plane_clip_ids(const Geometry& geometry,
                                    const Plane<std::uint32_t>& material) {
    Plane<std::uint32_t> ids(material.width(), material.height());
    for (int y = 0; y < ids.height(); ++y)
        for (int x = 0; x < ids.width(); ++x) {
            const std::uint32_t plane = geometry.plane_id.at(x, y);
            ids.at(x, y) = plane ? plane : (0x80000000u | material.at(x, y));
        }
    return ids;
}

} // namespace capriccio::effects
