#include "document_painter.h"

#include "capriccio/core/error.h"
#include "capriccio/paint/dab_footprint.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <utility>

namespace capriccio::app {
namespace {

/// Samples before the first new one whose dabs may still change when samples are added (the
/// spacing carries over from the last segment).
constexpr std::size_t kSettlingSamples = 3;

/// The pixels the dabs of `op.samples[first..]` may cover. Perspective dabs are measured at
/// their centres (pixels per scene unit there), with room for a disc seen at an angle.
Rect stroke_tail_bounds(const Operation& op, std::size_t first, const Document& document) {
    const int w = document.canvas().width(), h = document.canvas().height();
    Operation tail;
    tail.kind = op.kind;
    tail.brush = op.brush;
    tail.samples.assign(op.samples.begin() + std::ptrdiff_t(std::min(first, op.samples.size())),
                        op.samples.end());
    if (op.kind != OperationKind::Stroke || op.brush.space == paint::BrushSpace::Paper)
        return operation_bounds(tail, w, h);
    Rect bounds;
    for (const paint::StrokeSample& s : tail.samples) {
        const int x = int(std::floor(s.x)), y = int(std::floor(s.y));
        if (!document.depth().contains(x, y))
            continue;
        const float ppu = paint::pixels_per_unit(document.input().camera, document.depth(), x, y);
        const float r = 1.5f * op.brush.radius * ppu *
                            std::max(op.brush.pressure_to_size(s.pressure), 0.0f) *
                            (1 + std::abs(op.brush.jitter)) +
                        3;
        if (!std::isfinite(r) || r > float(w + h))
            return Rect::of_size(w, h);
        bounds = bounds.united({.x0 = int(std::floor(s.x - r)),
                                .y0 = int(std::floor(s.y - r)),
                                .x1 = int(std::ceil(s.x + r)) + 1,
                                .y1 = int(std::ceil(s.y + r)) + 1});
    }
    return bounds.intersected(Rect::of_size(w, h));
}

} // namespace

void DocumentPainter::set_document(Document* document) {
    if (document != m_document) {
        // A stroke in progress stays on the document it was painted on.
        if (m_stroking && m_live && m_applied)
            m_document->commit();
        m_stroking = m_applied = m_pending = false;
        m_samples.clear();
        m_document = document;
        ++m_revision;
    }
}

void DocumentPainter::begin_stroke(const paint::StrokeSample& first) {
    if (!m_document)
        return;
    if (m_brush.tool == Tool::PickPoint) {
        m_pick = first;
        return;
    }
    if (m_brush.tool == Tool::Cutout) // the cut-out tool takes its own clicks
        return;
    if (m_brush.tool == Tool::Fill) {
        apply(fill_operation(m_brush, first.x, first.y, ++m_seed));
        return;
    }
    m_stroking = true;
    m_applied = false;
    m_pending = true;
    m_samples = {first};
    m_reported = 0;
    m_stroke_brush = m_brush;
    m_live = m_brush.tool != Tool::DepthBrush;
    ++m_seed;
}

void DocumentPainter::add_sample(const paint::StrokeSample& sample) {
    if (!m_stroking)
        return;
    m_samples.push_back(sample);
    m_pending = true;
}

void DocumentPainter::end_stroke() {
    if (!m_stroking)
        return;
    flush();
    if (m_applied) {
        if (m_live)
            m_document->commit();
        ++m_revision;
    }
    m_stroking = m_applied = m_pending = false;
    m_samples.clear();
}

void DocumentPainter::cancel_stroke() {
    if (!m_stroking)
        return;
    if (m_applied && m_live) {
        note_changed(m_document->cancel());
    } else if (m_applied) {
        m_document->undo();
        note_changed(operation_bounds(stroke_operation(m_stroke_brush, m_samples, m_seed),
                                      m_document->canvas().width(), m_document->canvas().height()));
    }
    m_stroking = m_applied = m_pending = false;
    m_samples.clear();
}

void DocumentPainter::flush() {
    if (!m_stroking || !m_pending)
        return;
    if (m_live)
        extend();
    else
        reapply();
}

void DocumentPainter::extend() {
    m_pending = false;
    try {
        if (!m_applied) {
            note_changed(m_document->begin(stroke_operation(m_stroke_brush, m_samples, m_seed)));
            m_applied = true;
        } else {
            note_changed(m_document->extend_stroke(std::span(m_samples).subspan(m_reported)));
        }
        m_reported = m_samples.size();
    } catch (const Error& e) {
        // Refused at its first pixel: the document is unchanged, and the stroke ends here.
        m_error = e.what();
        m_stroking = false;
        m_samples.clear();
    }
}

void DocumentPainter::reapply() {
    m_pending = false;
    Operation op = stroke_operation(m_stroke_brush, m_samples, m_seed);
    // Undoing and re-applying gives the same pixels where the dabs are the same: only the
    // newest dabs (and those the last samples may move) need showing again.
    const std::size_t first = m_applied ? m_reported - std::min(m_reported, kSettlingSamples) : 0;
    const Rect bounds = stroke_tail_bounds(op, first, *m_document);
    m_reported = m_samples.size();
    if (m_applied)
        m_document->undo();
    m_applied = false;
    note_changed(bounds);
    try {
        m_document->apply(op);
        m_applied = true;
    } catch (const Error& e) {
        // The document is unchanged; the stroke ends here with the message shown.
        m_error = e.what();
        m_stroking = false;
        m_samples.clear();
    }
}

void DocumentPainter::note_changed(const Rect& rect) {
    if (rect.empty())
        return;
    m_changed = m_changed.united(rect);
    m_changed_rects.push_back(rect);
}

void DocumentPainter::note_changed(const std::vector<Rect>& rects) {
    for (const Rect& r : rects)
        note_changed(r);
}

bool DocumentPainter::undo() {
    if (!m_document || m_stroking || !m_document->can_undo())
        return false;
    const std::vector<Operation> ops = m_document->operations();
    if (!m_document->undo())
        return false;
    ++m_revision;
    if (!ops.empty())
        note_changed(operation_bounds(ops.back(), m_document->canvas().width(),
                                      m_document->canvas().height()));
    return true;
}

bool DocumentPainter::redo() {
    if (!m_document || m_stroking || !m_document->redo())
        return false;
    ++m_revision;
    const std::vector<Operation> ops = m_document->operations();
    if (!ops.empty())
        note_changed(operation_bounds(ops.back(), m_document->canvas().width(),
                                      m_document->canvas().height()));
    return true;
}

void DocumentPainter::apply(const Operation& op) {
    if (!m_document || m_stroking)
        return;
    try {
        m_document->apply(op);
        ++m_revision;
        note_changed(
            operation_bounds(op, m_document->canvas().width(), m_document->canvas().height()));
    } catch (const Error& e) {
        m_error = e.what();
    }
}

Rect DocumentPainter::take_changed() noexcept {
    m_changed_rects.clear();
    return std::exchange(m_changed, Rect{});
}

std::vector<Rect> DocumentPainter::take_changed_rects() {
    m_changed = {};
    return std::exchange(m_changed_rects, {});
}

std::optional<paint::StrokeSample> DocumentPainter::take_pick() noexcept {
    return std::exchange(m_pick, std::nullopt);
}

std::optional<std::string> DocumentPainter::take_error() {
    return std::exchange(m_error, std::nullopt);
}

} // namespace capriccio::app
