#include "document_painter.h"

#include "capriccio/core/error.h"

#include <utility>

namespace capriccio::app {

void DocumentPainter::set_document(Document* document) {
    if (document != m_document) {
        m_stroking = m_applied = m_pending = false;
        m_samples.clear();
        m_document = document;
    }
}

void DocumentPainter::begin_stroke(const paint::StrokeSample& first) {
    if (!m_document)
        return;
    if (m_brush.tool == Tool::PickPoint) {
        m_pick = first;
        return;
    }
    if (m_brush.tool == Tool::Fill) {
        apply(fill_operation(m_brush, first.x, first.y, ++m_seed));
        return;
    }
    m_stroking = true;
    m_applied = false;
    m_pending = true;
    m_samples = {first};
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
    m_stroking = m_applied = m_pending = false;
    m_samples.clear();
}

void DocumentPainter::cancel_stroke() {
    if (!m_stroking)
        return;
    if (m_applied) {
        m_document->undo();
        m_changed = m_changed.united(
            operation_bounds(stroke_operation(m_stroke_brush, m_samples, m_seed),
                             m_document->canvas().width(), m_document->canvas().height()));
    }
    m_stroking = m_applied = m_pending = false;
    m_samples.clear();
}

void DocumentPainter::flush() {
    if (m_stroking && m_pending)
        reapply();
}

void DocumentPainter::reapply() {
    m_pending = false;
    Operation op = stroke_operation(m_stroke_brush, m_samples, m_seed);
    const Rect bounds =
        operation_bounds(op, m_document->canvas().width(), m_document->canvas().height());
    if (m_applied)
        m_document->undo();
    m_applied = false;
    m_changed = m_changed.united(bounds);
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

bool DocumentPainter::undo() {
    if (!m_document || m_stroking || !m_document->can_undo())
        return false;
    const std::vector<Operation> ops = m_document->operations();
    if (!m_document->undo())
        return false;
    if (!ops.empty())
        m_changed = m_changed.united(operation_bounds(ops.back(), m_document->canvas().width(),
                                                      m_document->canvas().height()));
    return true;
}

bool DocumentPainter::redo() {
    if (!m_document || m_stroking || !m_document->redo())
        return false;
    const std::vector<Operation> ops = m_document->operations();
    if (!ops.empty())
        m_changed = m_changed.united(operation_bounds(ops.back(), m_document->canvas().width(),
                                                      m_document->canvas().height()));
    return true;
}

void DocumentPainter::apply(const Operation& op) {
    if (!m_document || m_stroking)
        return;
    try {
        m_document->apply(op);
        m_changed = m_changed.united(
            operation_bounds(op, m_document->canvas().width(), m_document->canvas().height()));
    } catch (const Error& e) {
        m_error = e.what();
    }
}

Rect DocumentPainter::take_changed() noexcept {
    return std::exchange(m_changed, Rect{});
}

std::optional<paint::StrokeSample> DocumentPainter::take_pick() noexcept {
    return std::exchange(m_pick, std::nullopt);
}

std::optional<std::string> DocumentPainter::take_error() {
    return std::exchange(m_error, std::nullopt);
}

} // namespace capriccio::app
