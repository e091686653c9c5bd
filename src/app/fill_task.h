#pragma once
/// A fill on a worker thread that can be cancelled without a trace.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "background_job.h"
#include "capriccio/core/rect.h"
#include "capriccio/document/document.h"

namespace capriccio::app {

/// Runs one fill at a time on a worker thread as the document's pending operation (the core
/// fill cannot be interrupted), then, on the UI thread, commits it or, when it was cancelled,
/// takes it back: the canvas as it was to the byte and the undo and redo lists unchanged, so a
/// cancelled fill is no redo step. Nothing else may touch the document while it runs.
class FillTask {
public:
    /// What a finished fill did.
    struct Outcome {
        std::shared_ptr<Document> document;
        std::string failure;       ///< the document's refusal (it is unchanged), or empty
        bool cancelled = false;    ///< it was taken back
        std::vector<Rect> changed; ///< the canvas tiles written, or restored
    };

    FillTask() = default;
    FillTask(const FillTask&) = delete;
    FillTask& operator=(const FillTask&) = delete;
    /// Waits for a running fill and takes it back.
    ~FillTask();

    /// Starts `op` on `document`; false when a fill runs already.
    bool start(std::shared_ptr<Document> document, Operation op);
    bool running() const noexcept { return m_job.running(); }
    /// Asks for the running fill to be taken back when it stops.
    void cancel() noexcept;
    bool cancelled() const noexcept { return m_cancelled; }
    /// The fill running or last run.
    const Operation& operation() const noexcept { return m_op; }
    /// Once the worker has stopped: commits or takes back the fill, and says what it did.
    std::optional<Outcome> poll();
    /// Waits for the worker to stop (poll then finishes the fill).
    void wait() const { m_job.wait(); }

private:
    struct Result {
        std::string failure;
        std::vector<Rect> written;
    };
    BackgroundJob<Result> m_job;
    std::shared_ptr<Document> m_document;
    Operation m_op;
    bool m_cancelled = false;
};

} // namespace capriccio::app
