// parallel_for runs on kept threads (a pool) when it is free, else on threads of its own: every
// index is run exactly once either way, exceptions reach the caller, and calls from inside a
// band or from several threads at once complete.
#include "capriccio/core/parallel_for.h"

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

using namespace capriccio;

namespace {

/// How many times parallel_for ran each index of [0, n).
std::vector<int> visits(int n, int threads, int min_band) {
    std::vector<std::atomic<int>> count(static_cast<std::size_t>(n));
    parallel_for(
        0, n,
        [&](int b0, int b1) {
            for (int i = b0; i < b1; ++i)
                count[std::size_t(i)].fetch_add(1);
        },
        threads, min_band);
    std::vector<int> out;
    for (auto& c : count)
        out.push_back(c.load());
    return out;
}

} // namespace

TEST(ParallelFor, EveryIndexOnceForAnyThreadCountAndBand) {
    for (int threads : {0, 1, 2, 3, 7, 16})
        for (int min_band : {1, 5, 64})
            for (int n : {1, 2, 17, 1000}) {
                const std::vector<int> v = visits(n, threads, min_band);
                for (int i = 0; i < n; ++i)
                    ASSERT_EQ(v[std::size_t(i)], 1) << threads << " " << min_band << " " << n;
            }
}

TEST(ParallelFor, AnExceptionFromABandReachesTheCallerAndThePoolGoesOn) {
    for (int round = 0; round < 20; ++round) {
        EXPECT_THROW(parallel_for(
                         0, 100,
                         [&](int b0, int) {
                             if (b0 > 0)
                                 throw std::runtime_error("band");
                         },
                         4, 1),
                     std::runtime_error);
        const std::vector<int> v = visits(100, 4, 1);
        for (int c : v)
            ASSERT_EQ(c, 1);
    }
}

TEST(ParallelFor, CallsFromInsideBandsAndFromManyThreadsComplete) {
    std::atomic<long> total{0};
    auto nested = [&] {
        parallel_for(
            0, 8,
            [&](int a0, int a1) {
                for (int a = a0; a < a1; ++a)
                    parallel_for(
                        0, 50, [&](int b0, int b1) { total.fetch_add(b1 - b0); }, 3, 1);
            },
            4, 1);
    };
    std::vector<std::thread> callers;
    for (int t = 0; t < 4; ++t)
        callers.emplace_back([&] {
            for (int i = 0; i < 25; ++i)
                nested();
        });
    for (auto& c : callers)
        c.join();
    EXPECT_EQ(total.load(), 4L * 25 * 8 * 50);
}
