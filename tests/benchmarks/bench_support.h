// What the benchmarks of `make bench` share: the project's own sample at each image size, the
// sizes themselves, a Mpixel/s counter, and timing an operation against a peer library and against
// memcpy of the same bytes in the same loop, so that both see the same load on the machine.
#pragma once

#include "capriccio/core/epix.h"
#include "capriccio/effects/effect.h"
#include "capriccio/samples/sample_scenes.h"

#include <chrono>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>
#include <unistd.h>

namespace capriccio::bench {

/// The image sizes of the scaling plot: quarter HD up to 4K UHD (each four times the last).
inline void every_size(benchmark::internal::Benchmark* b) {
    for (const auto& [w, h] : {std::pair{480, 270}, {960, 540}, {1920, 1080}, {3840, 2160}})
        b->Args({w, h});
}

/// The two sizes the issues' targets are stated at.
inline void hd_and_uhd(benchmark::internal::Benchmark* b) {
    b->Args({1920, 1080});
    b->Args({3840, 2160});
}

/// The `city` sample at `width × height`, rendered once per size and kept.
inline const EPix& city(int width, int height) {
    static std::map<std::pair<int, int>, EPix> cache;
    auto it = cache.find({width, height});
    if (it == cache.end())
        it = cache
                 .emplace(std::pair{width, height},
                          render_sample_scene("city", {.width = width, .height = height}))
                 .first;
    return it->second;
}

inline const EPix& city(const benchmark::State& state) {
    return city(int(state.range(0)), int(state.range(1)));
}

/// A scratch folder for the files the benchmarks write, one per run, removed at exit (a run
/// writes hundreds of MB of 4K files).
inline const std::filesystem::path& scratch_dir() {
    struct Folder {
        std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("capriccio-bench-" + std::to_string(::getpid()));
        Folder() { std::filesystem::create_directories(path); }
        ~Folder() {
            std::error_code ec;
            std::filesystem::remove_all(path, ec);
        }
    };
    static const Folder folder;
    return folder.path;
}

/// The context an effect is made in to paint over the picture itself, in black.
inline effects::EffectContext picture_context(const EPix& e, const Geometry* geometry,
                                              int threads) {
    return {.input = e,
            .canvas = e.colour,
            .depth = e.depth,
            .material = e.material,
            .geometry = geometry,
            .colour = {0, 0, 0},
            .threads = threads};
}

/// Pixels per second of the whole image, in millions.
inline void count_pixels(benchmark::State& state, double pixels_per_iteration) {
    state.counters["Mpx/s"] = benchmark::Counter(
        pixels_per_iteration * double(state.iterations()) * 1e-6, benchmark::Counter::kIsRate);
}

/// What an operation is timed against: a peer library's equivalent (optional) and a copy of
/// `copy_bytes` bytes, the physical limit of anything that reads and writes the image once.
struct Peer {
    std::string name;          ///< "OpenCV GaussianBlur"; empty: no peer library
    std::function<void()> run; ///< one run of the peer on the same data
    std::size_t copy_bytes = 0;
};

/// Times `ours` (the benchmark's own time, manual) and, in the same iteration, the peer and the
/// copy, after one untimed round. Counters: peer_ms and ratio (ours / peer), copy_ms and x_copy
/// (ours / copy). Register with ->UseManualTime(). `between` runs untimed after each iteration (an
/// undo, say).
inline void time_against(benchmark::State& state, const Peer& peer,
                         const std::function<void()>& ours,
                         const std::function<void()>& between = {}) {
    using clock = std::chrono::steady_clock;
    std::vector<unsigned char> from(peer.copy_bytes, 1), to(peer.copy_bytes);
    double ours_s = 0, peer_s = 0, copy_s = 0;
    // One untimed round first: the steady state, with buffers (undo tiles, outputs) faulted in,
    // as they are from an artist's second operation on.
    ours();
    if (between)
        between();
    if (peer.run)
        peer.run();
    for (auto _ : state) {
        const auto t0 = clock::now();
        ours();
        const auto t1 = clock::now();
        if (peer.run)
            peer.run();
        const auto t2 = clock::now();
        if (peer.copy_bytes) {
            std::memcpy(to.data(), from.data(), peer.copy_bytes);
            benchmark::ClobberMemory();
        }
        const auto t3 = clock::now();
        const double s = std::chrono::duration<double>(t1 - t0).count();
        state.SetIterationTime(s);
        ours_s += s;
        peer_s += std::chrono::duration<double>(t2 - t1).count();
        copy_s += std::chrono::duration<double>(t3 - t2).count();
        if (between)
            between();
    }
    const double n = double(state.iterations());
    if (peer.run) {
        state.counters["peer_ms"] = peer_s / n * 1e3;
        state.counters["ratio"] = ours_s / peer_s;
        state.SetLabel("vs " + peer.name);
    }
    if (peer.copy_bytes) {
        state.counters["copy_ms"] = copy_s / n * 1e3;
        state.counters["x_copy"] = ours_s / copy_s;
    }
}

} // namespace capriccio::bench
