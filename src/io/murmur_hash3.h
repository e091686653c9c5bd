#pragma once
// MurmurHash3 (x86, 32-bit), the hash Cryptomatte names its objects with.
#include <cstdint>
#include <string_view>

namespace capriccio::io {

/// MurmurHash3_x86_32 of the bytes of `data` (Austin Appleby's public-domain reference).
std::uint32_t murmur_hash3_32(std::string_view data, std::uint32_t seed = 0);

} // namespace capriccio::io
