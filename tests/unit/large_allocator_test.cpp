// Image-sized planes come from mapped, 2 MiB-aligned blocks (huge pages); small ones from the
// heap. Either way a plane behaves as a vector does: filled, copied, moved, freed.
#include "capriccio/core/large_allocator.h"
#include "capriccio/core/plane.h"

#include <cstdint>
#include <utility>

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
