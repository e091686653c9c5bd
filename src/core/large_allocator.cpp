#include "capriccio/core/large_allocator.h"

#include <cstdint>

#include <sys/mman.h>

namespace capriccio::large_allocator_detail {
namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;

std::size_t rounded(std::size_t bytes) noexcept {
    return (bytes + kHugePage - 1) / kHugePage * kHugePage;
}
} // namespace

void* map_large(std::size_t bytes) {
    const std::size_t size = rounded(bytes);
    // Over-map by one huge page, then trim both ends to a 2 MiB-aligned block of `size`.
    void* raw = mmap(nullptr, size + kHugePage, PROT_READ | PROT_WRITE,
                     MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (raw == MAP_FAILED)
        throw std::bad_alloc();
    const auto base = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t aligned = (base + kHugePage - 1) / kHugePage * kHugePage;
    if (aligned > base)
        munmap(raw, aligned - base);
    const std::uintptr_t end = base + size + kHugePage;
    if (end > aligned + size)
        munmap(reinterpret_cast<void*>(aligned + size), end - (aligned + size));
    void* p = reinterpret_cast<void*>(aligned);
#ifdef MADV_HUGEPAGE
    madvise(p, size, MADV_HUGEPAGE); // advice only: without THP the block still works
#endif
    return p;
}

void unmap_large(void* p, std::size_t bytes) noexcept {
    munmap(p, rounded(bytes));
}

} // namespace capriccio::large_allocator_detail
