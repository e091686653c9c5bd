#pragma once
/// Reading back what the window shows, and writing it as a PNG.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace capriccio::app {

/// 8-bit RGBA pixels, rows top-down, as the window shows them (sRGB-encoded).
struct Screenshot {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba{};
    const std::uint8_t* at(int x, int y) const noexcept {
        return rgba.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4;
    }
    bool empty() const noexcept { return rgba.empty(); }
};

/// Reads the bound framebuffer's back buffer (before the swap) of `width × height` pixels.
Screenshot read_framebuffer(int width, int height);

/// Writes the RGB of `shot` as a PNG (or any format OpenImageIO knows by the extension).
/// Throws FileError when it cannot be written.
void write_screenshot(const Screenshot& shot, const std::filesystem::path& path);

} // namespace capriccio::app
