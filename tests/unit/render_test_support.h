#pragma once
// Helpers of the renderer's tests: skipping without a display, and small OBJ files written on
// the spot, so that every analytic case states its geometry where it is tested.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "capriccio/render/render_model.h"

namespace capriccio::test {

/// True when an OpenGL context can be made (a display, e.g. under xvfb-run); the reason else.
inline bool gl_available(std::string& why) {
    static std::string reason;
    static const bool available = capriccio::render::render_available(&reason);
    why = reason;
    return available;
}

/// Writes `text` to `path` (an OBJ or MTL of a test).
inline void write_text(const std::filesystem::path& path, const std::string& text) {
    std::ofstream(path) << text;
}

} // namespace capriccio::test

/// Skips the current test with a message when no OpenGL context can be made. ctest runs the
/// renderer's tests under xvfb-run as `render.xvfb` (tests/CMakeLists.txt).
#define CAPRICCIO_REQUIRE_GL()                                                                     \
    if (std::string why_no_gl; !::capriccio::test::gl_available(why_no_gl))                        \
    GTEST_SKIP() << "no OpenGL display (" << why_no_gl << "); run under xvfb-run"
