#include "io/murmur_hash3.h"

#include <bit>
#include <cstddef>

namespace capriccio::io {

std::uint32_t murmur_hash3_32(std::string_view data, std::uint32_t seed) {
    constexpr std::uint32_t c1 = 0xcc9e2d51, c2 = 0x1b873593;
    const auto byte = [&](std::size_t i) {
        return std::uint32_t(static_cast<unsigned char>(data[i]));
    };
    const std::size_t n = data.size();
    const std::size_t blocks = n / 4;
    std::uint32_t h = seed;
    for (std::size_t b = 0; b < blocks; ++b) {
        // Blocks are read little-endian whatever the host, so hashes match other platforms.
        const std::size_t i = b * 4;
        std::uint32_t k = byte(i) | byte(i + 1) << 8 | byte(i + 2) << 16 | byte(i + 3) << 24;
        k *= c1;
        k = std::rotl(k, 15);
        k *= c2;
        h ^= k;
        h = std::rotl(h, 13);
        h = h * 5 + 0xe6546b64;
    }
    const std::size_t tail = blocks * 4;
    std::uint32_t k = 0;
    switch (n & 3) {
    case 3:
        k ^= byte(tail + 2) << 16;
        [[fallthrough]];
    case 2:
        k ^= byte(tail + 1) << 8;
        [[fallthrough]];
    case 1:
        k ^= byte(tail);
        k *= c1;
        k = std::rotl(k, 15);
        k *= c2;
        h ^= k;
    }
    h ^= std::uint32_t(n);
    h ^= h >> 16;
    h *= 0x85ebca6b;
    h ^= h >> 13;
    h *= 0xc2b2ae35;
    h ^= h >> 16;
    return h;
}

} // namespace capriccio::io
