#pragma once
/// A linked OpenGL program made of a vertex and a fragment shader.
#include <string>
#include <string_view>

#include "gl.h"

namespace capriccio::app {

/// Owns a GL program object; needs a current context for its whole life. Move-only.
class ShaderProgram {
public:
    ShaderProgram() = default;
    /// Compiles and links; throws Error with the driver's log and `name` when either fails.
    ShaderProgram(std::string_view vertex_source, std::string_view fragment_source,
                  const std::string& name);
    ~ShaderProgram();
    ShaderProgram(ShaderProgram&& other) noexcept;
    ShaderProgram& operator=(ShaderProgram&& other) noexcept;
    ShaderProgram(const ShaderProgram&) = delete;
    ShaderProgram& operator=(const ShaderProgram&) = delete;

    GLuint id() const noexcept { return m_program; }
    /// The location of uniform `name`, −1 when the program has none (or the linker dropped it).
    GLint uniform(const char* name) const noexcept;

private:
    GLuint m_program = 0;
};

} // namespace capriccio::app
