#pragma once
// The blurs' border rule, shared by their two algorithms.

namespace capriccio::effects {

/// Half-sample symmetric mirror of index i into [0, n): … 1 0 | 0 1 … n−1 | n−1 n−2 …, as
/// often as a wide kernel needs (which keeps each pass doubly stochastic, so the mean exact).
inline int mirror(int i, int n) noexcept {
    const int period = 2 * n;
    int m = i % period;
    if (m < 0)
        m += period;
    return m < n ? m : period - 1 - m;
}

} // namespace capriccio::effects
