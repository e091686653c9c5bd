#include "screenshot.h"

#include "capriccio/core/error.h"
#include "gl.h"

#include <algorithm>
#include <string>

#include <OpenImageIO/imageio.h>

namespace capriccio::app {

Screenshot read_framebuffer(int width, int height) {
    Screenshot shot{.width = width, .height = height};
    shot.rgba.resize(std::size_t(width) * std::size_t(height) * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, shot.rgba.data());
    // GL's rows go bottom-up.
    const std::size_t stride = std::size_t(width) * 4;
    for (int y = 0; y < height / 2; ++y)
        std::swap_ranges(shot.rgba.begin() + std::ptrdiff_t(std::size_t(y) * stride),
                         shot.rgba.begin() + std::ptrdiff_t(std::size_t(y + 1) * stride),
                         shot.rgba.begin() + std::ptrdiff_t(std::size_t(height - 1 - y) * stride));
    return shot;
}

void write_screenshot(const Screenshot& shot, const std::filesystem::path& path) {
    std::vector<std::uint8_t> rgb(std::size_t(shot.width) * std::size_t(shot.height) * 3);
    for (std::size_t i = 0; i < rgb.size() / 3; ++i)
        std::copy_n(shot.rgba.data() + i * 4, 3, rgb.data() + i * 3);
    if (path.has_parent_path())
        std::filesystem::create_directories(path.parent_path());
    auto out = OIIO::ImageOutput::create(path.string());
    if (!out)
        throw FileError(path.string(), "no image writer for this extension");
    const OIIO::ImageSpec spec(shot.width, shot.height, 3, OIIO::TypeDesc::UINT8);
    if (!out->open(path.string(), spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgb.data()) ||
        !out->close())
        throw FileError(path.string(), "cannot write the screenshot: " + out->geterror());
}

} // namespace capriccio::app
