#pragma once
/// The GLSL sources of shaders/, embedded in the binary at build time (cmake/app.cmake).
#include <span>
#include <string_view>

namespace capriccio::app {

/// One file of shaders/: its file name ("canvas.frag") and text.
struct ShaderSource {
    std::string_view name;
    std::string_view text;
};

/// Every embedded shader file.
std::span<const ShaderSource> embedded_shaders() noexcept;

/// The text of the embedded shader file `name`; throws Error when there is none.
std::string_view shader_source(std::string_view name);

} // namespace capriccio::app
