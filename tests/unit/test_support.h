#pragma once
// Helpers shared by the unit tests: where the third-party data lives, scratch folders.
#include "capriccio/core/plane.h"

#include <cstring>
#include <filesystem>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

namespace capriccio::test {

/// The same size and the same bytes (NaN included, which operator== would call unequal).
template <class T>
bool same_bytes(const Plane<T>& a, const Plane<T>& b) {
    return a.width() == b.width() && a.height() == b.height() &&
           std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

/// `../shared/data` relative to the project root, or an empty path when it is absent.
inline std::filesystem::path shared_data() {
    const auto p = std::filesystem::path(CAPRICCIO_SOURCE_DIR) / ".." / "shared" / "data";
    return std::filesystem::is_directory(p) ? std::filesystem::canonical(p)
                                            : std::filesystem::path{};
}

/// A fresh scratch folder for one test, under the system temp folder; per process, so that
/// suites running at once (ctest -j, several checkouts) do not share it.
inline std::filesystem::path scratch_dir(const std::string& name) {
    auto p = std::filesystem::temp_directory_path() /
             ("capriccio-test-" + std::to_string(::getpid()) + "-" + name);
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
    return p;
}

} // namespace capriccio::test

/// Skips the current test with a message when ../shared/data (or `rel` inside it) is absent.
#define CAPRICCIO_REQUIRE_DATA(rel)                                                                \
    const std::filesystem::path data_root = ::capriccio::test::shared_data();                      \
    if (data_root.empty() || !std::filesystem::exists(data_root / (rel)))                          \
        GTEST_SKIP() << "third-party test data ../shared/data/" << (rel) << " is absent; skipping";
