// Fills run on a worker thread: a whole-image effect on a large document takes seconds, and the
// window keeps drawing meanwhile, with a progress line and Cancel. While the fill runs nothing
// else reads or writes the document (the painter is detached from it, the panels and the info
// bar leave it alone). The fill is the document's pending operation until it stops: a cancelled
// one then leaves no trace (fill_task.h).
#include "app.h"

#include <GLFW/glfw3.h>

#include <fmt/format.h>

namespace capriccio::app {

void App::start_fill(glm::dvec2 image_point) {
    if (m_fill_job.running() || !m_document)
        return;
    m_painter.set_document(nullptr);
    m_fill_job.start(m_document, fill_operation(m_ui.brush, float(image_point.x),
                                                float(image_point.y), ++m_fill_seed));
    m_fill_started = glfwGetTime();
    set_status(fmt::format("Filling with {}...", m_fill_job.operation().colour.effect), false);
}

void App::cancel_fill() {
    if (m_fill_job.running() && !m_fill_job.cancelled()) {
        m_fill_job.cancel();
        set_status("Cancelling the fill: it is taken back as soon as it stops", false);
    }
}

void App::poll_fill() {
    const std::optional<FillTask::Outcome> outcome = m_fill_job.poll();
    if (!outcome || outcome->document != m_document) // another document was opened meanwhile
        return;
    m_painter.set_document(m_document.get());
    if (!outcome->failure.empty()) {
        set_status(outcome->failure, true);
        return;
    }
    const double seconds = glfwGetTime() - m_fill_started;
    if (outcome->cancelled)
        set_status("Fill cancelled", false);
    else
        set_status(fmt::format("Filled with {} in {:.2f} s", m_fill_job.operation().colour.effect,
                               seconds),
                   false);
    for (const Rect& r : outcome->changed)
        m_canvas_texture.mark_dirty(r);
}

void App::draw_fill_progress() {
    if (!m_fill_job.running())
        return;
    const double t = glfwGetTime() - m_fill_started;
    const bool cancelled = m_fill_job.cancelled();
    if (progress_overlay(
            m_ui, m_layout.canvas,
            {.id = "##fill progress",
             .title = fmt::format("{} {}: {:.1f} s", cancelled ? "Cancelling" : "Filling with",
                                  m_fill_job.operation().colour.effect, t),
             .seconds = t,
             .can_cancel = !cancelled,
             .widget = "Cancel fill"}))
        cancel_fill();
}

} // namespace capriccio::app
