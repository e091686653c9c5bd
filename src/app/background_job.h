#pragma once
/// A value computed on another thread while the UI keeps drawing.
#include <chrono>
#include <future>
#include <utility>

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

} // namespace capriccio::app
