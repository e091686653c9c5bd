#include "capriccio/core/parallel_for.h"

#include <algorithm>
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
    std::exception_ptr failure;
    std::mutex failure_mutex;
    auto run = [&](int b) {
        const int b0 = begin + int(std::int64_t(n) * b / bands);
        const int b1 = begin + int(std::int64_t(n) * (b + 1) / bands);
        try {
            body(b0, b1);
        } catch (...) {
            const std::lock_guard lock(failure_mutex);
            if (!failure)
                failure = std::current_exception();
        }
    };
    std::vector<std::thread> workers;
    workers.reserve(std::size_t(bands - 1));
    for (int b = 1; b < bands; ++b)
        workers.emplace_back(run, b);
    run(0); // the calling thread takes the first band
    for (auto& w : workers)
        w.join();
    if (failure)
        std::rethrow_exception(failure);
}

} // namespace capriccio
