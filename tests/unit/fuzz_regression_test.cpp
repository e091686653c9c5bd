// The fuzz targets' entry functions in the normal build: every input kept in
// tests/fuzz/regressions/<target>/ (each once crashed the library) must now load or be refused
// with a capriccio::Error, and every generated seed must be accepted, so that the fuzzers start
// from inputs that reach deep into the readers.
#include "../fuzz/fuzz_entries.h"

#include "capriccio/core/pixel_budget.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;
using namespace capriccio;

const fuzz::Target* find_target(std::string_view name) {
    for (const fuzz::Target& t : fuzz::targets())
        if (t.name == name)
            return &t;
    return nullptr;
}

/// Restores the process's pixel limit, which the fuzz entries lower.
struct PixelLimitGuard {
    std::int64_t saved = image_pixel_limit();
    ~PixelLimitGuard() { set_image_pixel_limit(saved); }
};

} // namespace

TEST(FuzzRegression, KeptInputsLoadOrAreRefusedCleanly) {
    const PixelLimitGuard guard;
    const fs::path root = fs::path(CAPRICCIO_SOURCE_DIR) / "tests/fuzz/regressions";
    ASSERT_TRUE(fs::is_directory(root)) << root;
    int replayed = 0;
    for (const fs::directory_entry& dir : fs::directory_iterator(root)) {
        if (!dir.is_directory())
            continue;
        const std::string name = dir.path().filename().string();
        const fuzz::Target* target = find_target(name);
        // A folder of another fuzz target must have its entry in fuzz_entries.cpp to be replayed.
        ASSERT_NE(target, nullptr) << "no fuzz entry for " << dir.path();
        for (const fs::directory_entry& file : fs::directory_iterator(dir.path())) {
            std::ifstream in(file.path(), std::ios::binary);
            const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), {}};
            EXPECT_NO_THROW(target->run(bytes)) << file.path();
            ++replayed;
        }
    }
    std::cout << "replayed " << replayed << " kept fuzz inputs\n";
}

TEST(FuzzRegression, EverySeedIsAccepted) {
    const PixelLimitGuard guard;
    std::set<std::string_view> names;
    for (const fuzz::Target& t : fuzz::targets()) {
        EXPECT_TRUE(names.insert(t.name).second) << "two targets named " << t.name;
        const auto seeds = fuzz::seeds(t.name);
        EXPECT_FALSE(seeds.empty()) << t.name << " has no seed";
        for (std::size_t i = 0; i < seeds.size(); ++i)
            EXPECT_TRUE(t.run(seeds[i])) << t.name << " refused its seed " << i;
    }
}

TEST(FuzzRegression, TruncatedSeedsAreRefusedCleanly) {
    // Every prefix length class of each seed: a half-written file of any kind is an Error.
    const PixelLimitGuard guard;
    for (const fuzz::Target& t : fuzz::targets())
        for (const auto& seed : fuzz::seeds(t.name))
            for (const std::size_t keep : {std::size_t(0), std::size_t(1), seed.size() / 3,
                                           seed.size() / 2, seed.size() - 1}) {
                const std::vector<std::uint8_t> cut(seed.begin(),
                                                    seed.begin() + std::ptrdiff_t(keep));
                EXPECT_NO_THROW(t.run(cut)) << t.name << " cut to " << keep;
            }
}
