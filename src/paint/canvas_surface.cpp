#include "capriccio/paint/canvas_surface.h"

#include "capriccio/core/parallel_for.h"
#include "capriccio/paint/dab_footprint.h"
#include "core/simd_clones.h"
#include "paint/composite_kernel.h"

#include <algorithm>
#include <cmath>

namespace capriccio::paint {
namespace {

constexpr int kFillTile = 64;  // fills work in the history's 64 × 64 tiles
constexpr int kSpanGroup = 16; // pixels in the widest vector (AVX-512 floats)
/// Batches of dabs covering this many pixels or more spread their rows over threads, in
/// bands of kDabBand rows: handing work over costs a few µs.
constexpr std::size_t kThreadedDabPixels = 8192;
constexpr int kDabBand = 16;

/// Where a pass takes the effect each pixel has received and the coverage.
enum class Received {
    Dab,  ///< both per pixel: the stroke alpha is read and raised
    Fill, ///< coverage 1, the stroke alpha read and raised (the accumulation lock keeps it)
    /// Coverage 1 and nothing received before (e = 0), the stroke alpha neither read nor
    /// written: the same floats as Fill on a zero stroke alpha (e2 − 0 and the division by 1
    /// are exact).
    Fresh,
};

/// Raises the effect each pixel has received and composites what that adds, in one pass (see
/// CanvasSurface), so the canvas is read and written once; branch-free. With a = e/m the stroke
/// alpha, e' is m·a' for a' = max(a, min(a + f·c·(1 − a), o)), without the division. Where the
/// lock holds the pixel back (m = 0) nothing is received, so a later operation under the
/// accumulation lock with another lock may still paint it. `Uniform`: colour_px[0] is every
/// pixel's colour.
template <PaintMode M, bool Uniform, Received R>
inline void paint_pixels(float* __restrict received, const float* __restrict coverage,
                         const float* __restrict mask, float opacity, float flow,
                         const Rgba* colour_px, Rgba* canvas_px, int n) noexcept {
    float* __restrict canvas = reinterpret_cast<float*>(canvas_px);
    const float* __restrict colour = reinterpret_cast<const float*>(colour_px);
    const float flat[4] = {colour[0], colour[1], colour[2], colour[3]};
    for (int i = 0; i < n; ++i) {
        const float e = R == Received::Fresh ? 0.0f : received[i], m = mask[i];
        const float c = R == Received::Dab ? coverage[i] : 1.0f;
        const float grown = std::min(e + flow * c * (m - e), m * opacity);
        const float e2 = std::max(e, grown);
        const float rest = 1.0f - e;
        // Unconditional division: GCC will not speculate a guarded one, and e2 − e ≤ rest.
        const float effect = std::min((e2 - e) / std::max(rest, 1e-7f), 1.0f);
        if constexpr (R != Received::Fresh)
            received[i] = e2;
        kernel::blend<M>(canvas + 4 * i, Uniform ? flat : colour + 4 * i, effect);
    }
}

template <bool Uniform, Received R>
inline void paint_pixels(PaintMode mode, float* received, const float* coverage, const float* mask,
                         float opacity, float flow, const Rgba* colour, Rgba* canvas,
                         int n) noexcept {
    kernel::with_mode(mode, [&](auto m) {
        paint_pixels<decltype(m)::value, Uniform, R>(received, coverage, mask, opacity, flow,
                                                     colour, canvas, n);
    });
}

/// Where dabs and fills paint, and with what: shared by their rows on every thread.
struct PaintTarget {
    const CapturedLock& lock;
    const LockSources& sources;
    Plane<Rgba>& canvas;
    Plane<float>& stroke_alpha;
    const ColourSource& colour;
    const Rgba* uniform_colour; ///< every pixel's colour, or null: ask `colour` per span
    PaintMode mode;
};

/// Pixels [x0, x1) of row y through paint_pixels; `colour_row` is scratch for a source that is
/// not uniform.
template <Received R>
inline void paint_span(const PaintTarget& t, Rgba* colour_row, int y, int x0, int x1,
                       const float* coverage, const float* mask, float opacity,
                       float flow) noexcept {
    const int n = x1 - x0;
    float* received = t.stroke_alpha.row(y).data() + x0;
    Rgba* canvas = t.canvas.row(y).data() + x0;
    if (t.uniform_colour) {
        paint_pixels<true, R>(t.mode, received, coverage, mask, opacity, flow, t.uniform_colour,
                              canvas, n);
    } else {
        t.colour.colour_row(y, x0, x1, colour_row);
        paint_pixels<false, R>(t.mode, received, coverage, mask, opacity, flow, colour_row, canvas,
                               n);
    }
}

/// What the rows of one dab need, on one thread (its scratch rows included).
struct DabRows {
    const PaintTarget& to;
    const DabFootprint& footprint;
    float reach; ///< pixels from the centre beyond which a paper dab covers nothing
    float opacity, flow;
    float *coverage, *mask; ///< scratch, a row long
    Rgba* colour_row;       ///< scratch, a row long
};

/// Rows [y0, y1) of a dab. A paper dab covers a disc: each row only needs the span where the
/// coverage may be non-zero. Outside it the coverage is 0, which leaves the stroke alpha and
/// the canvas exactly as they are, so skipping those pixels changes no byte. The span is
/// widened by a pixel on each side to stay clear of rounding.
CAPRICCIO_SIMD_CLONES
void paint_dab_rows(const DabRows& d, int y0, int y1) noexcept {
    const DabFootprint& f = d.footprint;
    const Rect& b = f.bounds;
    const int width = d.to.canvas.width();
    for (int y = y0; y < y1; ++y) {
        int x0 = b.x0, x1 = b.x1;
        if (!f.perspective) {
            const float dy = float(y) + 0.5f - f.cy;
            const float h2 = d.reach * d.reach - dy * dy;
            if (h2 <= 0.0f)
                continue;
            const float half = std::sqrt(h2) + 1.0f;
            x0 = std::max(x0, int(std::floor(f.cx - half)));
            x1 = std::min(x1, int(std::ceil(f.cx + half)));
            if (x0 >= x1)
                continue;
            // Whole groups of pixels where the image allows: the added pixels have coverage
            // 0 too, and the row loops then have no scalar remainder (a third of a small
            // dab's time before).
            x0 &= ~(kSpanGroup - 1);
            x1 = std::min(width, (x1 + kSpanGroup - 1) & ~(kSpanGroup - 1));
        }
        dab_coverage_row(f, y, x0, x1, d.coverage);
        lock_mask_row(d.to.lock, d.to.sources, y, x0, x1, d.mask);
        paint_span<Received::Dab>(d.to, d.colour_row, y, x0, x1, d.coverage, d.mask, d.opacity,
                                  d.flow);
    }
}

/// What the rows of a fill need, on one thread (its scratch included).
struct FillRows {
    const PaintTarget& to;
    float opacity;
    bool fresh; ///< Received::Fresh, else Received::Fill
    WriteObserver* observer;
    float* mask;      ///< scratch, a row long
    Rgba* colour_row; ///< scratch, a row long
    /// Per tile of the row's tile row: scratch, and whether the observer was told of it.
    std::uint8_t *any, *announced;
};

/// Row y of a fill, a row at a time so that its mask stays in the cache (a band's mask first
/// was an extra write and read of every pixel's). A tile of the history is announced the
/// first time one of its rows has a pixel with a non-zero mask, and only such rows' tile-wide
/// spans are painted: no pixel of a tile changes before its announcement, and spans the lock
/// holds back wholly are neither read nor written.
CAPRICCIO_SIMD_CLONES
void paint_fill_row(const FillRows& d, int y) {
    const int w = d.to.canvas.width();
    const int tiles = (w + kFillTile - 1) / kFillTile;
    lock_mask_row(d.to.lock, d.to.sources, y, 0, w, d.mask);
    for (int tx = 0; tx < tiles; ++tx) {
        // An integer reduction (a float max one does not vectorise).
        const int x0 = tx * kFillTile, x1 = std::min(w, x0 + kFillTile);
        int a = 0;
        for (int i = x0; i < x1; ++i)
            a |= int(d.mask[i] > 0.0f);
        d.any[tx] = std::uint8_t(a);
    }
    const int ty = y / kFillTile;
    for (int tx = 0; tx < tiles;) {
        if (!d.any[tx]) {
            ++tx;
            continue;
        }
        const int first = tx;
        for (; tx < tiles && d.any[tx]; ++tx)
            if (!d.announced[tx]) {
                d.announced[tx] = 1;
                if (d.observer)
                    d.observer->before_write(
                        Rect{tx * kFillTile, ty * kFillTile, std::min(w, (tx + 1) * kFillTile),
                             std::min(d.to.canvas.height(), (ty + 1) * kFillTile)});
            }
        const int x0 = first * kFillTile, x1 = std::min(w, tx * kFillTile);
        if (d.fresh)
            paint_span<Received::Fresh>(d.to, d.colour_row, y, x0, x1, nullptr, d.mask + x0,
                                        d.opacity, 1.0f);
        else
            paint_span<Received::Fill>(d.to, d.colour_row, y, x0, x1, nullptr, d.mask + x0,
                                       d.opacity, 1.0f);
    }
}

} // namespace

CanvasSurface::CanvasSurface(const EPix& input, const LockSources& sources, Plane<Rgba>& canvas,
                             Plane<float>& stroke_alpha, const ColourSource& colour,
                             const PaintSettings& settings, WriteObserver* observer)
    : m_input(input), m_sources(sources), m_canvas(canvas), m_stroke_alpha(stroke_alpha),
      m_colour(colour), m_input_colour(input.colour), m_settings(settings), m_observer(observer) {
    // A uniform colour is one pixel's: the source is fixed for the surface's life.
    if (colour_source().uniform())
        colour_source().colour_row(0, 0, 1, &m_uniform_colour.emplace());
}

void CanvasSurface::begin_stroke(float x, float y) {
    m_lock = capture_lock(m_settings.locks, m_sources, int(std::floor(x)), int(std::floor(y)));
}

Rgba CanvasSurface::sample_colour(int x, int y) const {
    return m_canvas.at(std::clamp(x, 0, m_canvas.width() - 1),
                       std::clamp(y, 0, m_canvas.height() - 1));
}

float CanvasSurface::pixels_per_unit(float x, float y) const {
    const Plane<float>& depth = m_sources.depth ? *m_sources.depth : m_input.depth;
    return paint::pixels_per_unit(m_input.camera, depth, int(std::floor(x)), int(std::floor(y)));
}

const ColourSource& CanvasSurface::colour_source() const noexcept {
    return m_settings.mode == PaintMode::Erase ? m_input_colour : m_colour;
}

void CanvasSurface::draw_dab(const Dab& dab) {
    draw_dabs({&dab, 1});
}

void CanvasSurface::draw_dabs(std::span<const Dab> dabs) {
    const Plane<float>& depth = m_sources.depth ? *m_sources.depth : m_input.depth;
    m_batch.clear();
    std::size_t pixels = 0, widest = 0;
    for (const Dab& dab : dabs) {
        const DabFootprint f = dab_footprint(dab, m_input.camera, depth, m_sources.normal);
        if (!f.valid)
            continue;
        // Every dab's tiles are recorded before any is painted: the painting below writes
        // each pixel in dab order, but not the dabs one after the other.
        if (m_observer)
            m_observer->before_write(f.bounds);
        m_touched = m_touched.united(f.bounds);
        m_batch.push_back({.footprint = f, .opacity = dab.opacity, .flow = dab.flow});
        pixels += std::size_t(f.bounds.width()) * std::size_t(f.bounds.height());
        widest = std::max(widest, std::size_t(f.bounds.width()));
    }
    if (m_batch.empty())
        return;
    const std::size_t n = widest + 2 * kSpanGroup;
    const ColourSource& source = colour_source();
    const PaintTarget target{m_lock,         m_sources,
                             m_canvas,       m_stroke_alpha,
                             source,         m_uniform_colour ? &*m_uniform_colour : nullptr,
                             m_settings.mode};
    // Rows of the image go to threads in bands, band b to thread b mod T: each thread paints
    // the rows of every dab that fall in its bands, dab after dab, so every pixel receives the
    // dabs in their order (the result does not depend on T) and the threads meet once per
    // batch rather than once per dab.
    const int threads = pixels < kThreadedDabPixels ? 1 : resolve_thread_count(m_threads);
    auto paint_bands = [&](int first, int last) {
        // Per thread, kept between batches (the pool's threads live on).
        struct Rows {
            std::vector<float> coverage, mask;
            std::vector<Rgba> colour;
        };
        static thread_local Rows r;
        if (r.coverage.size() < n) {
            r.coverage.resize(n);
            r.mask.resize(n);
            r.colour.resize(n);
        }
        for (const QueuedDab& q : m_batch) {
            const DabFootprint& f = q.footprint;
            const DabRows job{.to = target,
                              .footprint = f,
                              .reach = f.radius_px * f.edge + 1.0f,
                              .opacity = q.opacity,
                              .flow = q.flow,
                              .coverage = r.coverage.data(),
                              .mask = r.mask.data(),
                              .colour_row = r.colour.data()};
            if (threads == 1) {
                paint_dab_rows(job, f.bounds.y0, f.bounds.y1);
                continue;
            }
            for (int t = first; t < last; ++t) {
                const int b0 = f.bounds.y0 / kDabBand;
                for (int band = b0 + ((t - b0 % threads) % threads + threads) % threads;
                     band * kDabBand < f.bounds.y1; band += threads)
                    paint_dab_rows(job, std::max(f.bounds.y0, band * kDabBand),
                                   std::min(f.bounds.y1, (band + 1) * kDabBand));
            }
        }
    };
    if (threads == 1)
        paint_bands(0, 1);
    else
        parallel_for(0, threads, paint_bands, threads, 1);
}

void CanvasSurface::fill(int x, int y, float opacity, int threads, FillAlpha alpha) {
    m_lock = capture_lock(m_settings.locks, m_sources, x, y);
    const int w = m_canvas.width(), h = m_canvas.height();
    const int tiles_x = (w + kFillTile - 1) / kFillTile, tiles_y = (h + kFillTile - 1) / kFillTile;
    const ColourSource& source = colour_source();
    const PaintTarget target{m_lock,         m_sources,
                             m_canvas,       m_stroke_alpha,
                             source,         m_uniform_colour ? &*m_uniform_colour : nullptr,
                             m_settings.mode};
    parallel_for(
        0, tiles_y,
        [&](int ty0, int ty1) {
            const auto width = std::size_t(w), tiles = std::size_t(tiles_x);
            std::vector<float> mask(width);
            std::vector<Rgba> colour(width);
            std::vector<std::uint8_t> any(tiles), announced(tiles);
            const FillRows job{.to = target,
                               .opacity = std::clamp(opacity, 0.0f, 1.0f),
                               .fresh = alpha == FillAlpha::Discard,
                               .observer = m_observer,
                               .mask = mask.data(),
                               .colour_row = colour.data(),
                               .any = any.data(),
                               .announced = announced.data()};
            for (int ty = ty0; ty < ty1; ++ty) {
                std::fill(announced.begin(), announced.end(), std::uint8_t(0));
                for (int yy = ty * kFillTile; yy < std::min(h, (ty + 1) * kFillTile); ++yy)
                    paint_fill_row(job, yy);
            }
        },
        threads, 1);
    m_touched = m_touched.united(Rect::of_size(w, h));
}

} // namespace capriccio::paint
