#include "capriccio/core/picture_digest.h"

namespace capriccio {

std::uint64_t picture_digest(const Plane<Rgba>& image) noexcept {
    std::uint64_t h = 0xcbf29ce484222325ull; // FNV-1a
    auto mix = [&h](const unsigned char* bytes, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i) {
            h ^= bytes[i];
            h *= 0x100000001b3ull;
        }
    };
    const std::int64_t size[2] = {image.width(), image.height()};
    mix(reinterpret_cast<const unsigned char*>(size), sizeof(size));
    mix(reinterpret_cast<const unsigned char*>(image.pixels().data()),
        image.pixels().size() * sizeof(Rgba));
    return h;
}

} // namespace capriccio
