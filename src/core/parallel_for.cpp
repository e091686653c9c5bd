#include "capriccio/core/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace capriccio {

int resolve_thread_count(int threads) noexcept {
    if (threads > 0)
        return threads;
    return std::max(1, int(std::thread::hardware_concurrency()));
}

namespace {

/// The first exception of a call's bands, given to its caller.
class FirstFailure {
public:
    void capture() noexcept {
        const std::lock_guard lock(m_mutex);
        if (!m_failure)
            m_failure = std::current_exception();
    }
    void rethrow() const {
        if (m_failure)
            std::rethrow_exception(m_failure);
    }

private:
    std::mutex m_mutex;
    std::exception_ptr m_failure;
};

/// The bands of one parallel_for call, taken in turn by whichever thread is free.
struct Job {
    const std::function<void(int)>* band = nullptr;
    int bands = 0;
    std::atomic<int> next{0};     ///< the next band to take
    std::atomic<int> finished{0}; ///< bands done
    std::atomic<int> active{0};   ///< workers that took the job and have not let go of it
    FirstFailure failure;
};

/// Spins until `done()` or `limit` has passed; whether done.
template <class Done>
bool spin_until(Done done, std::chrono::microseconds limit) {
    const auto until = std::chrono::steady_clock::now() + limit;
    for (int i = 0;; ++i) {
        if (done())
            return true;
        if ((i & 63) == 63 && std::chrono::steady_clock::now() > until)
            return false;
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
    }
}

/// Threads kept for parallel_for. Here, starting a thread costs 25–35 µs, and waking one that
/// sleeps about 100 µs more: the whole budget of a small call (a geometry update makes several
/// of a few hundred µs each). So a worker spins a while for the next call before it sleeps,
/// and the caller spins while the worker finishes its band. One call at a time uses the pool,
/// from any thread; a call made meanwhile, or from inside a band, starts threads of its own.
/// The pool is never destroyed: its idle threads wait through exit.
class WorkerPool {
public:
    static WorkerPool& instance() {
        static WorkerPool* pool = new WorkerPool(resolve_thread_count(0) - 1);
        return *pool;
    }

    /// Runs bands 0 … bands − 1 of `band` on the pool's threads and the caller's, and
    /// returns true when they are done; false, running nothing, when the pool is in use.
    bool try_run(int bands, const std::function<void(int)>& band) {
        // (A band on the calling thread may call again: it must not try the lock it holds.)
        if (t_worker || t_calling || m_workers == 0)
            return false;
        std::unique_lock busy(m_busy, std::try_to_lock);
        if (!busy.owns_lock())
            return false;
        t_calling = true;
        struct Done {
            ~Done() { t_calling = false; }
        } done_calling;
        Job job;
        job.band = &band;
        job.bands = bands;
        {
            const std::lock_guard lock(m_mutex);
            m_job = &job;
            m_generation.fetch_add(1, std::memory_order_release);
        }
        m_wake.notify_all();
        take_bands(job);
        auto done = [&] {
            return job.finished.load(std::memory_order_acquire) == job.bands &&
                   job.active.load(std::memory_order_acquire) == 0;
        };
        for (;;) {
            if (!spin_until(done, kCallerSpin)) {
                std::unique_lock lock(m_mutex);
                m_done.wait(lock, done);
            }
            // A worker takes the job under the mutex: none can once it is withdrawn there.
            const std::lock_guard lock(m_mutex);
            if (done()) {
                m_job = nullptr;
                break;
            }
        }
        job.failure.rethrow();
        return true;
    }

private:
    static constexpr std::chrono::microseconds kWorkerSpin{300}, kCallerSpin{5000};

    explicit WorkerPool(int workers) {
        // A thread that cannot be started leaves the pool with those that were.
        try {
            for (; m_workers < workers; ++m_workers)
                std::thread([this] { work(); }).detach();
        } catch (...) {
        }
    }

    void work() {
        t_worker = true;
        std::uint64_t seen = 0;
        for (;;) {
            spin_until([&] { return m_generation.load(std::memory_order_acquire) != seen; },
                       kWorkerSpin);
            std::unique_lock lock(m_mutex);
            m_wake.wait(lock, [&] {
                return m_job != nullptr && m_generation.load(std::memory_order_relaxed) != seen;
            });
            seen = m_generation.load(std::memory_order_relaxed);
            Job& job = *m_job;
            job.active.fetch_add(1, std::memory_order_relaxed); // the caller waits for it
            lock.unlock();
            take_bands(job);
            {
                const std::lock_guard relock(m_mutex);
                job.active.fetch_sub(1, std::memory_order_release);
            }
            m_done.notify_all();
        }
    }

    /// Runs bands of `job` until none is left.
    void take_bands(Job& job) {
        for (int b; (b = job.next.fetch_add(1, std::memory_order_relaxed)) < job.bands;) {
            try {
                (*job.band)(b);
            } catch (...) {
                job.failure.capture();
            }
            // The caller sees this; a worker that finishes the last band notifies it when it
            // lets go of the job.
            job.finished.fetch_add(1, std::memory_order_acq_rel);
        }
    }

    static thread_local bool t_worker;  ///< this thread is one of the pool's
    static thread_local bool t_calling; ///< this thread is running a call on the pool
    int m_workers = 0;
    std::mutex m_busy; ///< held by the one call using the pool
    std::mutex m_mutex;
    std::condition_variable m_wake, m_done;
    Job* m_job = nullptr;
    std::atomic<std::uint64_t> m_generation{0};
};

thread_local bool WorkerPool::t_worker = false;
thread_local bool WorkerPool::t_calling = false;

/// Runs the bands on threads started for this call.
void run_on_new_threads(int bands, const std::function<void(int)>& band) {
    FirstFailure failure;
    auto run = [&](int b) {
        try {
            band(b);
        } catch (...) {
            failure.capture();
        }
    };
    std::vector<std::thread> workers;
    workers.reserve(std::size_t(bands - 1));
    for (int b = 1; b < bands; ++b)
        workers.emplace_back(run, b);
    run(0); // the calling thread takes the first band
    for (auto& w : workers)
        w.join();
    failure.rethrow();
}

} // namespace

void parallel_for(int begin, int end, const std::function<void(int, int)>& body, int threads,
                  int min_band) {
    const int n = end - begin;
    if (n <= 0)
        return;
    const int bands = std::clamp(n / std::max(1, min_band), 1, resolve_thread_count(threads));
    if (bands == 1) {
        body(begin, end);
        return;
    }
    const std::function<void(int)> band = [&](int b) {
        body(begin + int(std::int64_t(n) * b / bands),
             begin + int(std::int64_t(n) * (b + 1) / bands));
    };
    if (!WorkerPool::instance().try_run(bands, band))
        run_on_new_threads(bands, band);
}

} // namespace capriccio
