#pragma once
/// The StrokeSink that paints on a Document: the one place where the app calls the painting
/// engine and its history.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "brush_state.h"
#include "capriccio/core/rect.h"
#include "capriccio/document/document.h"
#include "stroke_sink.h"

namespace capriccio::app {

/// Paints strokes on the current document with the current brush, and undoes and redoes. With
/// the Fill tool a press fills at once; with PickPoint it only records where it was.
///
/// A stroke in progress is the document's pending operation: once per frame (`flush`) the samples
/// received since the last frame extend it, which paints only their new dabs, so a frame costs
/// the same at the end of a long stroke as at its start; ending the stroke commits it as one
/// history entry. The z-buffer brush's DepthStroke grows the same way (the pixels near the new
/// samples); its geometry is derived again once, when it ends. Every change is reported as
/// rectangles of the canvas, so that only those tiles are uploaded.
class DocumentPainter final : public StrokeSink {
public:
    /// `brush` must outlive the painter; it is read when a stroke is applied.
    explicit DocumentPainter(const BrushState& brush) : m_brush(brush) {}

    /// Paints on `document` from now on (null: nothing); a stroke in progress is dropped.
    void set_document(Document* document);

    void begin_stroke(const paint::StrokeSample& first) override;
    void add_sample(const paint::StrokeSample& sample) override;
    void end_stroke() override;
    void cancel_stroke() override;

    /// Applies the samples received since the last call. Call once per frame.
    void flush();
    bool undo();
    bool redo();
    /// Applies a non-stroke operation (a release of the accumulation lock, say).
    void apply(const Operation& op);

    bool stroking() const noexcept { return m_stroking; }
    /// Counts the changes of the document's history (a stroke ended, an operation applied, an
    /// undo, a redo, another document), so that the history panel re-reads it only then.
    std::uint64_t revision() const noexcept { return m_revision; }
    /// The canvas rectangle changed since the last call (empty when none): the union of
    /// take_changed_rects. Either call clears both.
    Rect take_changed() noexcept;
    /// The canvas rectangles changed since the last call (a stroke's: the tiles its new dabs
    /// wrote).
    std::vector<Rect> take_changed_rects();
    /// The image pixel of the last click with the PickPoint tool, once.
    std::optional<paint::StrokeSample> take_pick() noexcept;
    /// The message of an operation the document refused since the last call (a plane lock
    /// without plane ids, say).
    std::optional<std::string> take_error();

private:
    void note_changed(const Rect& rect);
    void note_changed(const std::vector<Rect>& rects);

    const BrushState& m_brush;
    Document* m_document = nullptr;
    bool m_stroking = false;
    bool m_applied = false; ///< the partial stroke is in the document
    bool m_pending = false; ///< samples arrived since it was applied
    std::vector<paint::StrokeSample> m_samples;
    BrushState m_stroke_brush; ///< the brush when the stroke began: it stays for the stroke
    std::uint64_t m_seed = 0;
    std::uint64_t m_revision = 0;
    /// Samples the document has.
    std::size_t m_reported = 0;
    Rect m_changed;
    std::vector<Rect> m_changed_rects;
    std::optional<std::string> m_error;
    std::optional<paint::StrokeSample> m_pick;
};

} // namespace capriccio::app
