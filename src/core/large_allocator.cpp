#include "capriccio/core/large_allocator.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <vector>

#include <sys/mman.h>

namespace capriccio {
namespace {
thread_local int t_recycle_scopes = 0;
} // namespace

RecycleScope::RecycleScope() noexcept {
    ++t_recycle_scopes;
}
RecycleScope::~RecycleScope() {
    --t_recycle_scopes;
}
bool RecycleScope::open() noexcept {
    return t_recycle_scopes > 0;
}

} // namespace capriccio

namespace capriccio::large_allocator_detail {
namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;

std::size_t rounded(std::size_t bytes) noexcept {
    return (bytes + kHugePage - 1) / kHugePage * kHugePage;
}

/// Freed blocks, oldest first.
struct Recycled {
    struct Block {
        void* p;
        std::size_t size;
    };
    std::mutex mutex;
    std::vector<Block> blocks;
    std::size_t bytes = 0;

    void* take(std::size_t size) {
        const std::lock_guard lock(mutex);
        const auto it = std::find_if(blocks.rbegin(), blocks.rend(),
                                     [&](const Block& b) { return b.size == size; });
        if (it == blocks.rend())
            return nullptr;
        void* p = it->p;
        bytes -= size;
        blocks.erase(std::next(it).base());
        return p;
    }
    void keep(void* p, std::size_t size) {
        const std::lock_guard lock(mutex);
        blocks.push_back({p, size}); // within the capacity reserved: allocates nothing
        bytes += size;
        std::size_t drop = 0;
        for (; bytes > kRecycledBytes; ++drop) {
            munmap(blocks[drop].p, blocks[drop].size);
            bytes -= blocks[drop].size;
        }
        blocks.erase(blocks.begin(), blocks.begin() + std::ptrdiff_t(drop));
    }
};

Recycled& recycled() {
    static Recycled* r = [] {
        auto* fresh = new Recycled; // never destroyed: blocks may be freed at exit
        // Blocks are 2 MiB or more: this many entries hold every kept block and one more.
        fresh->blocks.reserve(kRecycledBytes / kHugePage + 1);
        return fresh;
    }();
    return *r;
}

} // namespace

void* map_large(std::size_t bytes) {
    const std::size_t size = rounded(bytes);
    // A freed block of the size is taken whenever there is one: the pool must not keep memory
    // that fresh mappings then lack (with a quarter of a gigabyte held, fresh 4K planes found
    // no huge pages and an effect that makes one per call ran five times slower). Outside a
    // RecycleScope it is zeroed here, as a fresh mapping is.
    if (void* p = recycled().take(size)) {
        if (!RecycleScope::open())
            std::memset(p, 0, bytes);
        return p;
    }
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
    try {
        recycled().keep(p, rounded(bytes));
    } catch (...) { // the list or its lock failed: give the block back instead
        munmap(p, rounded(bytes));
    }
}

} // namespace capriccio::large_allocator_detail
