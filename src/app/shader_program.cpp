#include "shader_program.h"

#include "capriccio/core/error.h"

#include <utility>
#include <vector>

namespace capriccio::app {
namespace {

std::string shader_log(GLuint shader) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(std::size_t(std::max(length, 1)), '\0');
    glGetShaderInfoLog(shader, length, nullptr, log.data());
    return log.data();
}

std::string program_log(GLuint program) {
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(std::size_t(std::max(length, 1)), '\0');
    glGetProgramInfoLog(program, length, nullptr, log.data());
    return log.data();
}

GLuint compile(GLenum kind, std::string_view source, const std::string& name) {
    const GLuint shader = glCreateShader(kind);
    const char* text = source.data();
    const GLint length = GLint(source.size());
    glShaderSource(shader, 1, &text, &length);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        const std::string log = shader_log(shader);
        glDeleteShader(shader);
        throw Error("shader " + name + (kind == GL_VERTEX_SHADER ? " (vertex)" : " (fragment)") +
                    " does not compile: " + log);
    }
    return shader;
}

} // namespace

ShaderProgram::ShaderProgram(std::string_view vertex_source, std::string_view fragment_source,
                             const std::string& name) {
    const GLuint vs = compile(GL_VERTEX_SHADER, vertex_source, name);
    GLuint fs = 0;
    try {
        fs = compile(GL_FRAGMENT_SHADER, fragment_source, name);
    } catch (...) {
        glDeleteShader(vs);
        throw;
    }
    m_program = glCreateProgram();
    glAttachShader(m_program, vs);
    glAttachShader(m_program, fs);
    glLinkProgram(m_program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(m_program, GL_LINK_STATUS, &ok);
    if (!ok) {
        const std::string log = program_log(m_program);
        glDeleteProgram(m_program);
        m_program = 0;
        throw Error("shader " + name + " does not link: " + log);
    }
}

ShaderProgram::~ShaderProgram() {
    if (m_program)
        glDeleteProgram(m_program);
}

ShaderProgram::ShaderProgram(ShaderProgram&& other) noexcept
    : m_program(std::exchange(other.m_program, 0)) {}

ShaderProgram& ShaderProgram::operator=(ShaderProgram&& other) noexcept {
    if (this != &other) {
        if (m_program)
            glDeleteProgram(m_program);
        m_program = std::exchange(other.m_program, 0);
    }
    return *this;
}

GLint ShaderProgram::uniform(const char* name) const noexcept {
    return glGetUniformLocation(m_program, name);
}

} // namespace capriccio::app
