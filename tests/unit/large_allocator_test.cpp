// Image-sized planes come from mapped, 2 MiB-aligned blocks (huge pages); small ones from the
// heap. Either way a plane behaves as a vector does: filled, copied, moved, freed. Freed blocks
// are recycled only into planes that are to be overwritten.
#include "capriccio/core/colour.h"
#include "capriccio/core/large_allocator.h"
#include "capriccio/core/plane.h"

#include <algorithm>
#include <cstdint>
#include <utility>

#include <glm/vec3.hpp>
#include <gtest/gtest.h>

using namespace capriccio;

TEST(LargeAllocator, ImageSizedPlanesAreHugePageAligned) {
    Plane<float> big(1920, 1080, 0.5f); // 8 MB
    if (large_allocator_detail::kLargeBlockBytes == ~std::size_t{0})
        GTEST_SKIP() << "under a sanitizer every plane is a heap block";
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(big.data()) % (std::size_t{2} << 20), 0u);
}

TEST(LargeAllocator, PlanesOfAnySizeFillCopyAndMove) {
    for (const int w : {1, 64, 723, 1024, 3840}) {
        Plane<std::uint32_t> a(w, 1000, 7u);
        a.at(w - 1, 999) = 9u;
        Plane<std::uint32_t> b = a;
        EXPECT_TRUE(a == b) << w;
        EXPECT_NE(a.data(), b.data());
        b.at(0, 0) = 1u;
        EXPECT_EQ(a.at(0, 0), 7u);
        const std::uint32_t* where = b.data();
        Plane<std::uint32_t> c = std::move(b);
        EXPECT_EQ(c.data(), where) << "a move keeps the block";
        EXPECT_EQ(c.at(w - 1, 999), 9u);
        a = c;
        EXPECT_TRUE(a == c);
    }
}

namespace {

template <class T>
bool all_zero_bytes(const Plane<T>& p) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(p.data());
    for (std::size_t i = 0; i < p.size() * sizeof(T); ++i)
        if (bytes[i] != 0)
            return false;
    return true;
}

/// Planes of `w × 700` pixels made one after another where a plane of garbage was just freed:
/// a zero-filled one reads zero whether its block is mapped (no fill pass) or from the heap.
template <class T>
void expect_zero_planes_are_zero(T garbage) {
    for (const int w : {3, 64, 900, 3840}) {
        { const Plane<T> dirty(w, 700, garbage); }
        const Plane<T> clean(w, 700);
        EXPECT_TRUE(all_zero_bytes(clean)) << w;
        const Plane<T> filled(w, 700, garbage);
        EXPECT_TRUE(filled.at(w - 1, 699) == garbage) << w;
    }
}

} // namespace

TEST(LargeAllocator, ZeroFilledPlanesReadZeroAtEverySize) {
    expect_zero_planes_are_zero<float>(-3.5f);
    expect_zero_planes_are_zero<std::uint8_t>(0xab);
    expect_zero_planes_are_zero<std::uint32_t>(0xdeadbeefu);
    expect_zero_planes_are_zero<glm::vec3>(glm::vec3(1, -2, 3));
    expect_zero_planes_are_zero<Rgba>(Rgba{0.1f, 0.2f, 0.3f, 1.0f});
}

TEST(LargeAllocator, ZeroFilledPlanesReadZeroInsideARecycleScope) {
    const RecycleScope recycle; // recycled blocks hold old bytes: the fill must not trust them
    expect_zero_planes_are_zero<float>(-3.5f);
    expect_zero_planes_are_zero<std::uint32_t>(0xdeadbeefu);
}

TEST(LargeAllocator, AFreedBlockIsReusedByThePlaneToOverwriteNext) {
    if (large_allocator_detail::kLargeBlockBytes == ~std::size_t{0})
        GTEST_SKIP() << "under a sanitizer every plane is a heap block";
    const void* freed = nullptr;
    {
        const Plane<float> old(1920, 1080, 2.0f);
        freed = old.data();
    }
    Plane<float> next = Plane<float>::for_overwrite(1920, 1080);
    EXPECT_EQ(static_cast<const void*>(next.data()), freed) << "no fresh pages to fault in";
    EXPECT_EQ(next.width(), 1920);
    EXPECT_EQ(next.height(), 1080);
    EXPECT_FALSE(RecycleScope::open()) << "the scope closes with the allocation";
    // Without a scope the next plane of that size takes the block too, zeroed.
    std::fill(next.pixels().begin(), next.pixels().end(), 7.0f);
    next = Plane<float>();
    const Plane<float> zeroed(1920, 1080);
    EXPECT_EQ(static_cast<const void*>(zeroed.data()), freed);
    EXPECT_TRUE(all_zero_bytes(zeroed));
}
