#pragma once
/// An allocator for image-sized buffers: blocks of 2 MiB and more come straight from the kernel,
/// aligned and marked for transparent huge pages. Faulting in a fresh 4K image buffer page by
/// page costs more than computing it (≈ 50 000 faults for the derived geometry of 3840×2160);
/// huge pages need 512 times fewer faults. Smaller blocks use the ordinary heap.
///
/// Even with huge pages the kernel zeroes every fresh page on first touch (a fifth of deriving
/// a geometry). So freed large blocks are kept, up to kRecycledBytes, and reused for the next
/// allocation of their size: zeroed again, unless the buffer will be written in full before it
/// is read (Plane::for_overwrite), which takes the block as it is.
#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>

namespace capriccio {

namespace large_allocator_detail {
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define CAPRICCIO_SANITIZED_HEAP 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) ||                               \
    defined(CAPRICCIO_SANITIZED_HEAP)
/// Under the sanitizers every block is a heap block, which they watch (mapped ones they do not).
inline constexpr std::size_t kLargeBlockBytes = ~std::size_t{0};
#else
/// Blocks of at least this many bytes are mapped directly.
inline constexpr std::size_t kLargeBlockBytes = std::size_t{2} << 20;
#endif
/// Freed large blocks kept for reuse, at most (the oldest are unmapped first).
inline constexpr std::size_t kRecycledBytes = std::size_t{256} << 20;
/// `bytes` (≥ kLargeBlockBytes) of 2 MiB-aligned memory: zeroed, or while a RecycleScope is
/// open on this thread perhaps a freed block of the same size with the bytes it held. Throws
/// std::bad_alloc.
void* map_large(std::size_t bytes);
/// Keeps the block for reuse (see kRecycledBytes).
void unmap_large(void* p, std::size_t bytes) noexcept;
} // namespace large_allocator_detail

/// While one is alive, this thread's large allocations may take recycled blocks, whose bytes
/// are whatever their last owner left: only for buffers that are written before they are read.
class RecycleScope {
public:
    RecycleScope() noexcept;
    ~RecycleScope();
    RecycleScope(const RecycleScope&) = delete;
    RecycleScope& operator=(const RecycleScope&) = delete;
    /// Whether one is open on this thread.
    static bool open() noexcept;
};

/// A stateless std::allocator replacement (all instances are equal). Thread safety: as malloc.
template <class T>
struct LargeAllocator {
    using value_type = T;
    LargeAllocator() noexcept = default;
    template <class U>
    LargeAllocator(const LargeAllocator<U>&) noexcept {}

    T* allocate(std::size_t n) {
        const std::size_t bytes = n * sizeof(T);
        if (bytes >= large_allocator_detail::kLargeBlockBytes)
            return static_cast<T*>(large_allocator_detail::map_large(bytes));
        return static_cast<T*>(::operator new (bytes, std::align_val_t{alignof(T)}));
    }
    void deallocate(T* p, std::size_t n) noexcept {
        const std::size_t bytes = n * sizeof(T);
        if (bytes >= large_allocator_detail::kLargeBlockBytes)
            large_allocator_detail::unmap_large(p, bytes);
        else
            ::operator delete (p, std::align_val_t{alignof(T)});
    }
    /// Default-initialises: a pixel type without a constructor of its own keeps the bytes it
    /// finds, so that a container can take a mapped block as the kernel zeroed it (see Plane).
    template <class U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
    template <class U>
    bool operator==(const LargeAllocator<U>&) const noexcept {
        return true;
    }
};

} // namespace capriccio
