#pragma once
/// A value computed on another thread while the UI keeps drawing.
#include <chrono>
#include <future>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "capriccio/core/error.h"

namespace capriccio::app {

/// One job at a time: start it, poll `ready()` each frame, then `take()` the result (which
/// rethrows the job's exception). Destroying a running job waits for it.
template <class T>
class BackgroundJob {
public:
    template <class F>
    void start(F&& work) {
        m_future = std::async(std::launch::async, std::forward<F>(work));
    }
    bool running() const noexcept { return m_future.valid(); }
    bool ready() const {
        return m_future.valid() &&
               m_future.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
    }
    /// The result; rethrows what the job threw. Afterwards the job is not running.
    T take() { return m_future.get(); }
    void wait() const {
        if (m_future.valid())
            m_future.wait();
    }

private:
    std::future<T> m_future;
};

/// The one line a failure shows, whatever `f` (typically a job's take()) threw.
template <class F>
std::optional<std::string> error_of(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return std::string(e.what());
    } catch (const std::bad_alloc&) {
        return std::string("out of memory");
    } catch (const std::exception& e) {
        return std::string("unexpected error: ") + e.what();
    }
    return std::nullopt;
}

} // namespace capriccio::app
