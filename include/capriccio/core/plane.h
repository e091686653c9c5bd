#pragma once
/// A single-channel image buffer of one pixel type that carries its own size.
#include <cassert>
#include <cstddef>
#include <cstring>
#include <span>
#include <type_traits>
#include <vector>

#include "capriccio/core/large_allocator.h"
#include "capriccio/core/limits.h"

namespace capriccio {

/// One channel of `width × height` pixels, rows top-down, stored contiguously row by row.
template <class T>
class Plane {
public:
    Plane() = default;
    /// Allocates a plane filled with `fill`; throws LimitError beyond the image limits.
    Plane(int width, int height, T fill = T{}) : m_width(width), m_height(height) {
        check_image_size(width, height, "image");
        const std::size_t n = std::size_t(width) * std::size_t(height);
        // A block this large is freshly mapped, zeroed by the kernel: a zero fill needs no pass
        // (which would also fault in every page before the pixels are written). Not so where a
        // recycled block may come instead.
        if (n * sizeof(T) >= large_allocator_detail::kLargeBlockBytes && zero_bits(fill) &&
            !RecycleScope::open())
            m_pixels.resize(n); // default-initialised by LargeAllocator: the bytes stay
        else
            m_pixels.assign(n, fill);
    }

    /// A plane whose pixels hold whatever bytes its memory had, perhaps a freed buffer's (see
    /// RecycleScope): for buffers written in full before they are read. Throws LimitError
    /// beyond the image limits.
    static Plane for_overwrite(int width, int height) {
        check_image_size(width, height, "image");
        Plane p;
        p.m_width = width;
        p.m_height = height;
        const RecycleScope recycle;
        p.m_pixels.resize(std::size_t(width) * std::size_t(height)); // default-initialised
        return p;
    }

    int width() const noexcept { return m_width; }
    int height() const noexcept { return m_height; }
    bool empty() const noexcept { return m_pixels.empty(); }
    std::size_t size() const noexcept { return m_pixels.size(); }

    T& at(int x, int y) noexcept {
        assert(contains(x, y));
        return m_pixels[std::size_t(y) * std::size_t(m_width) + std::size_t(x)];
    }
    const T& at(int x, int y) const noexcept {
        assert(contains(x, y));
        return m_pixels[std::size_t(y) * std::size_t(m_width) + std::size_t(x)];
    }
    bool contains(int x, int y) const noexcept {
        return x >= 0 && y >= 0 && x < m_width && y < m_height;
    }
    std::span<T> row(int y) noexcept {
        return {m_pixels.data() + std::size_t(y) * std::size_t(m_width), std::size_t(m_width)};
    }
    std::span<const T> row(int y) const noexcept {
        return {m_pixels.data() + std::size_t(y) * std::size_t(m_width), std::size_t(m_width)};
    }
    std::span<T> pixels() noexcept { return m_pixels; }
    std::span<const T> pixels() const noexcept { return m_pixels; }
    T* data() noexcept { return m_pixels.data(); }
    const T* data() const noexcept { return m_pixels.data(); }

    bool operator==(const Plane&) const = default;

private:
    static bool zero_bits(const T& v) noexcept {
        if constexpr (std::is_trivially_copyable_v<T>) {
            unsigned char bytes[sizeof(T)];
            std::memcpy(bytes, &v, sizeof(T));
            for (unsigned char b : bytes)
                if (b != 0)
                    return false;
            return true;
        } else {
            return false;
        }
    }

    int m_width = 0;
    int m_height = 0;
    std::vector<T, LargeAllocator<T>> m_pixels; // image-sized: huge pages
};

} // namespace capriccio
