// libFuzzer target: see capriccio::fuzz::document in fuzz_entries.h.
#include "fuzz_entries.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    capriccio::fuzz::initialize_fuzzer();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    capriccio::fuzz::document({data, size});
    return 0;
}
