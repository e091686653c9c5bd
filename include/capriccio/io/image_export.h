#pragma once
/// Writing pictures for people: scene-linear colour through the sRGB transfer to 8-bit files.
#include <filesystem>

#include "capriccio/core/colour.h"
#include "capriccio/core/plane.h"

namespace capriccio {

/// Writes `colour` (scene-linear, premultiplied RGBA) as an 8-bit sRGB image whose format
/// follows the extension (.png, .jpg, .tif...), un-premultiplied, through a temporary file
/// renamed into place. With `keep_alpha` false the picture is composited over white paper.
/// Throws FileError when it cannot be written.
void save_display_image(const Plane<Rgba>& colour, const std::filesystem::path& path,
                        bool keep_alpha = false);

} // namespace capriccio
