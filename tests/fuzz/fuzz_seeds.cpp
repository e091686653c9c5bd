// capriccio_fuzz_seeds ROOT: writes each fuzz target's seeds (fuzz::seeds) as ROOT/<target>/seed-N,
// the start of the corpora scripts/fuzz.sh grows.
#include "fuzz_entries.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: capriccio_fuzz_seeds ROOT\n");
        return 2;
    }
    const std::filesystem::path root = argv[1];
    for (const capriccio::fuzz::Target& t : capriccio::fuzz::targets()) {
        const std::filesystem::path dir = root / std::string(t.name);
        std::filesystem::create_directories(dir);
        int n = 0;
        for (const auto& seed : capriccio::fuzz::seeds(t.name))
            std::ofstream(dir / ("seed-" + std::to_string(n++)), std::ios::binary)
                .write(reinterpret_cast<const char*>(seed.data()), std::streamsize(seed.size()));
        std::printf("%-22s %d seeds\n", std::string(t.name).c_str(), n);
    }
    return 0;
}
