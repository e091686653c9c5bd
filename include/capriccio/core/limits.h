#pragma once
/// Documented resource limits, checked before any buffer is allocated (docs/epix-format.md).
#include <cstdint>
#include <string>

namespace capriccio {

/// The largest image side accepted, in pixels.
inline constexpr std::int64_t kMaxImageSide = 32768;
/// The largest image accepted, in pixels (8192 × 8192 = 64 Mpx ≈ 3 GiB of EPix buffers).
inline constexpr std::int64_t kMaxImagePixels = std::int64_t{8192} * 8192;

/// Throws LimitError naming `what` when width × height is empty or beyond the limits above.
void check_image_size(std::int64_t width, std::int64_t height, const std::string& what);

} // namespace capriccio
