#include "capriccio/core/limits.h"

#include "capriccio/core/error.h"
#include "capriccio/core/pixel_budget.h"

#include <algorithm>
#include <atomic>

namespace capriccio {
namespace {

std::atomic<std::int64_t> g_pixel_limit{kMaxImagePixels};

std::string size_text(std::int64_t width, std::int64_t height) {
    return std::to_string(width) + "x" + std::to_string(height);
}

} // namespace

std::int64_t image_pixel_limit() noexcept {
    return g_pixel_limit.load(std::memory_order_relaxed);
}

std::int64_t set_image_pixel_limit(std::int64_t pixels) noexcept {
    return g_pixel_limit.exchange(std::clamp<std::int64_t>(pixels, 1, kMaxImagePixels));
}

void check_image_size(std::int64_t width, std::int64_t height, const std::string& what) {
    if (width <= 0 || height <= 0)
        throw LimitError(what + " has no pixels (" + size_text(width, height) + ")");
    const std::int64_t limit = image_pixel_limit();
    // Each side is checked first, so that the product cannot overflow.
    if (width > kMaxImageSide || height > kMaxImageSide || width * height > limit)
        throw LimitError(what + " is " + size_text(width, height) + ", beyond the limit of " +
                         std::to_string(limit / 1000000) + " Mpx and " +
                         std::to_string(kMaxImageSide) + " px a side");
}

void check_decoded_size(std::int64_t width, std::int64_t height, std::int64_t channels,
                        const std::string& what) {
    check_image_size(width, height, what);
    const std::int64_t budget = image_pixel_limit() * kMaxDecodedBytesPerPixel;
    if (channels < 0 || channels > budget / (width * height * 4))
        throw LimitError(what + " has " + std::to_string(channels) + " channels of " +
                         size_text(width, height) + " pixels, beyond the limit of " +
                         std::to_string(budget >> 20) + " MiB of decoded pixels");
}

} // namespace capriccio
