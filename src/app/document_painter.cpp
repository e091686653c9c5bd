#include "document_painter.h"

#include "capriccio/core/error.h"

#include <span>
#include <utility>

namespace capriccio::app {

void DocumentPainter::set_document(Document* document) {
    if (document != m_document) {
        // A stroke in progress stays on the document it was painted on.
        if (m_stroking && m_applied)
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
        m_document->commit();
        ++m_revision;
    }
    m_stroking = m_applied = m_pending = false;
    m_samples.clear();
}

void DocumentPainter::cancel_stroke() {
    if (!m_stroking)
        return;
    if (m_applied)
        note_changed(m_document->cancel());
    m_stroking = m_applied = m_pending = false;
    m_samples.clear();
}

void DocumentPainter::flush() {
    if (!m_stroking || !m_pending)
        return;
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
