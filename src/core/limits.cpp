#include "capriccio/core/limits.h"

#include "capriccio/core/error.h"

namespace capriccio {

void check_image_size(std::int64_t width, std::int64_t height, const std::string& what) {
    if (width <= 0 || height <= 0)
        throw LimitError(what + " has no pixels (" + std::to_string(width) + "x" +
                         std::to_string(height) + ")");
    if (width > kMaxImageSide || height > kMaxImageSide || width * height > kMaxImagePixels)
        throw LimitError(what + " is " + std::to_string(width) + "x" + std::to_string(height) +
                         ", beyond the limit of " + std::to_string(kMaxImagePixels / 1000000) +
                         " Mpx and " + std::to_string(kMaxImageSide) + " px a side");
}

} // namespace capriccio
