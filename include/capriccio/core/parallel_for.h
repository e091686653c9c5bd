#pragma once
/// The core's one way to spread work over threads: contiguous bands of an index range.
#include <functional>

namespace capriccio {

/// Calls `body(begin_band, end_band)` for disjoint contiguous bands covering [begin, end), on up
/// to `threads` threads (0 or less: every hardware thread). Each band has at least `min_band`
/// indices. Returns when every band is done; an exception from a band is rethrown here. The
/// bands depend on the thread count, so `body` must produce per-index results that do not
/// depend on where a band starts: then the output is bit-identical for any thread count.
/// Thread safety: `body` runs concurrently with itself and must write only its own indices.
void parallel_for(int begin, int end, const std::function<void(int, int)>& body, int threads = 0,
                  int min_band = 16);

/// The number of threads `parallel_for` uses for a `threads` argument.
int resolve_thread_count(int threads) noexcept;

} // namespace capriccio
