#include "fill_task.h"

#include "capriccio/core/error.h"

#include <exception>
#include <utility>

namespace capriccio::app {

FillTask::~FillTask() {
    if (!running())
        return;
    cancel();
    wait();
    (void)poll();
}

bool FillTask::start(std::shared_ptr<Document> document, Operation op) {
    if (running() || !document)
        return false;
    m_document = std::move(document);
    m_op = std::move(op);
    m_cancelled = false;
    m_job.start([document = m_document.get(), op = m_op]() -> Result {
        try {
            // Pending, not applied: a cancel then leaves the history as it was.
            return {.written = document->begin(op)};
        } catch (const Error& e) {
            return {.failure = e.what()}; // the document is unchanged
        }
    });
    return true;
}

void FillTask::cancel() noexcept {
    if (running())
        m_cancelled = true;
}

std::optional<FillTask::Outcome> FillTask::poll() {
    if (!m_job.ready())
        return std::nullopt;
    Outcome outcome{.document = std::exchange(m_document, nullptr)};
    try {
        Result result = m_job.take();
        outcome.failure = std::move(result.failure);
        outcome.changed = std::move(result.written);
    } catch (const std::exception& e) {
        outcome.failure = std::string("unexpected error: ") + e.what();
    }
    if (outcome.document->pending()) {
        if (m_cancelled) {
            outcome.changed = outcome.document->cancel();
            outcome.cancelled = true;
        } else {
            outcome.document->commit();
        }
    }
    return outcome;
}

} // namespace capriccio::app
