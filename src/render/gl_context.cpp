#include "gl_context.h"

#include "capriccio/core/error.h"
#include "capriccio/render/render_model.h"

#include <GLFW/glfw3.h>

namespace capriccio::render {
namespace {

std::string last_glfw_error() {
    const char* description = nullptr;
    glfwGetError(&description);
    return description ? description : "unknown GLFW error";
}

GLuint compile(GLenum stage, std::string_view file) {
    const std::string_view text = render_shader_source(file);
    const GLuint shader = glCreateShader(stage);
    const char* source = text.data();
    const auto length = GLint(text.size());
    glShaderSource(shader, 1, &source, &length);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048] = {};
        glGetShaderInfoLog(shader, sizeof log, nullptr, log);
        glDeleteShader(shader);
        throw Error("render: shader " + std::string(file) + " does not compile: " + log);
    }
    return shader;
}

} // namespace

GlContext::GlContext() {
    if (!glfwInit())
        throw Error("render: no display for OpenGL (run under xvfb-run): " + last_glfw_error());
    glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    m_window = glfwCreateWindow(16, 16, "capriccio render", nullptr, nullptr);
    if (!m_window) {
        const std::string message = last_glfw_error();
        glfwTerminate();
        throw Error("render: cannot make an OpenGL 3.3 context: " + message);
    }
    glfwMakeContextCurrent(m_window);
}

GlContext::~GlContext() {
    glfwDestroyWindow(m_window);
    glfwTerminate();
}

std::string GlContext::renderer() const {
    const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return name ? name : "unknown";
}

GlProgram::GlProgram(std::string_view vertex_file, std::string_view fragment_file) {
    const GLuint vs = compile(GL_VERTEX_SHADER, vertex_file);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment_file);
    m_program = glCreateProgram();
    glAttachShader(m_program, vs);
    glAttachShader(m_program, fs);
    glLinkProgram(m_program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(m_program, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[2048] = {};
        glGetProgramInfoLog(m_program, sizeof log, nullptr, log);
        glDeleteProgram(m_program);
        throw Error("render: program " + std::string(vertex_file) + " does not link: " + log);
    }
}

GlProgram::~GlProgram() {
    glDeleteProgram(m_program);
}

bool render_available(std::string* why) {
    try {
        const GlContext context;
        return true;
    } catch (const Error& e) {
        if (why)
            *why = e.what();
        return false;
    }
}

} // namespace capriccio::render
