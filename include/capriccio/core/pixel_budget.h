#pragma once
/// The pixel limit of limits.h as it is checked at run time, and the budget of decoded pixels
/// (channels × pixels) that readers check from a file's header before allocating anything.
#include <cstdint>
#include <string>

#include "capriccio/core/limits.h"

namespace capriccio {

/// Decoded bytes one image (one OpenEXR part) may take per pixel of the pixel limit: sixteen
/// 4-byte channels. A file with hundreds of channels (or a decompression bomb of them) is refused
/// from its header instead of decoding gigabytes.
inline constexpr std::int64_t kMaxDecodedBytesPerPixel = 64;

/// Throws LimitError naming `what` when width × height pixels of `channels` channels decoded as
/// 4-byte floats exceed image_pixel_limit() × kMaxDecodedBytesPerPixel (or check_image_size
/// refuses the size).
void check_decoded_size(std::int64_t width, std::int64_t height, std::int64_t channels,
                        const std::string& what);

/// The pixel limit check_image_size applies: kMaxImagePixels unless the process lowered it.
std::int64_t image_pixel_limit() noexcept;
/// Sets the pixel limit of the whole process, at most kMaxImagePixels (a fuzzing harness runs
/// under a memory cap smaller than the largest image), and returns the previous one.
std::int64_t set_image_pixel_limit(std::int64_t pixels) noexcept;

} // namespace capriccio
