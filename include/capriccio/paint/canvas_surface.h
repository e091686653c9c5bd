#pragma once
/// The paint pipeline on an RGBA canvas: footprint × lock mask → stroke alpha → paint mode.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "capriccio/core/epix.h"
#include "capriccio/paint/colour_source.h"
#include "capriccio/paint/dab_footprint.h"
#include "capriccio/paint/lock.h"
#include "capriccio/paint/paint_mode.h"
#include "capriccio/paint/surface.h"

namespace capriccio::paint {

/// What a fill does with the stroke alpha.
enum class FillAlpha {
    Accumulate, ///< reads and raises it, as a dab does (the accumulation lock keeps it)
    /// It is zero before the fill and nobody reads it after (an operation without the
    /// accumulation lock): the fill leaves it as it is, and the same canvas results.
    Discard,
};

/// What one paint operation does besides its geometry.
struct PaintSettings {
    PaintMode mode = PaintMode::Gouache;
    LockSpec locks;
    bool operator==(const PaintSettings&) const = default;
};

/// A Surface over a canvas the size of `input`.
///
/// Each pixel keeps the effect e it has received (in `stroke_alpha`, zero before a stroke): with
/// lock mask m it is m·a for a stroke alpha a, which a dab of coverage c raises to
/// a' = max(a, min(a + flow·c·(1 − a), opacity)), so e' = max(e, min(e + flow·c·(m − e),
/// m·opacity)); the canvas moves towards the mode's target by t = (e' − e)/(1 − e). So a stroke
/// never changes a pixel by more than its opacity however its dabs overlap, and when
/// `stroke_alpha` is kept across strokes (the accumulation lock) neither do several strokes,
/// whatever their other locks: a pixel a lock held back has received nothing.
class CanvasSurface final : public Surface {
public:
    /// Every reference must outlive the surface. `observer` may be null.
    CanvasSurface(const EPix& input, const LockSources& sources, Plane<Rgba>& canvas,
                  Plane<float>& stroke_alpha, const ColourSource& colour,
                  const PaintSettings& settings, WriteObserver* observer);

    /// Threads the dabs' rows may use (0 or less: every core; 1 until set). The result does not
    /// depend on it.
    void set_threads(int threads) noexcept { m_threads = threads; }

    void begin_stroke(float x, float y) override;
    void draw_dab(const Dab& dab) override;
    /// Paints the dabs as draw_dab would one after the other, spreading their rows over the
    /// threads. `before_write` is called for every dab's bounds before any pixel is written.
    void draw_dabs(std::span<const Dab> dabs) override;
    Rgba sample_colour(int x, int y) const override;
    float pixels_per_unit(float x, float y) const override;
    void end_stroke() override {}

    /// Applies the pipeline at once with coverage 1 and the given opacity to every pixel the
    /// locks (captured at pixel (x, y)) let through; without locks, to the whole image. Works
    /// tile by tile on `threads` threads (≤ 0: every core); `observer->before_write` is called
    /// for every tile holding a pixel with a non-zero mask, from several threads at once but
    /// never twice for one tile. The result does not depend on `threads`.
    void fill(int x, int y, float opacity, int threads, FillAlpha alpha = FillAlpha::Accumulate);

    /// The lock captured by the last begin_stroke or fill.
    const CapturedLock& lock() const noexcept { return m_lock; }
    /// Union of the pixels written since construction.
    const Rect& touched() const noexcept { return m_touched; }

private:
    /// The source of the colour: the input for erase, else the operation's colour.
    const ColourSource& colour_source() const noexcept;

    const EPix& m_input;
    LockSources m_sources;
    Plane<Rgba>& m_canvas;
    Plane<float>& m_stroke_alpha;
    const ColourSource& m_colour;
    ImageColour m_input_colour;
    PaintSettings m_settings;
    WriteObserver* m_observer;
    CapturedLock m_lock;
    Rect m_touched;
    int m_threads = 1;
    struct QueuedDab {
        DabFootprint footprint;
        float opacity, flow;
    };
    std::vector<QueuedDab> m_batch;       ///< the dabs draw_dabs is painting (kept for its memory)
    std::optional<Rgba> m_uniform_colour; ///< a uniform source's colour (from construction)
};

} // namespace capriccio::paint
