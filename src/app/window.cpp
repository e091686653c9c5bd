#include "window.h"

#include "capriccio/core/error.h"

#include <GLFW/glfw3.h>

namespace capriccio::app {
namespace {

std::string last_glfw_error() {
    const char* description = nullptr;
    glfwGetError(&description);
    return description ? description : "unknown GLFW error";
}

} // namespace

Window::Window(int width, int height, const std::string& title, bool vsync) {
    if (!glfwInit())
        throw Error("cannot start the window system: " + last_glfw_error());
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    // The shader applies the sRGB transfer itself: the framebuffer must store what it writes.
    glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_FALSE);
    m_window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!m_window) {
        const std::string message = last_glfw_error();
        glfwTerminate();
        throw Error("cannot open an OpenGL 3.3 window: " + message);
    }
    glfwMakeContextCurrent(m_window);
    glfwSwapInterval(vsync ? 1 : 0);
}

Window::~Window() {
    glfwDestroyWindow(m_window);
    glfwTerminate();
}

glm::dvec2 Window::size() const noexcept {
    int w = 0, h = 0;
    glfwGetWindowSize(m_window, &w, &h);
    return {w, h};
}

glm::ivec2 Window::framebuffer_size() const noexcept {
    int w = 0, h = 0;
    glfwGetFramebufferSize(m_window, &w, &h);
    return {w, h};
}

bool Window::should_close() const noexcept {
    return glfwWindowShouldClose(m_window) != 0;
}

void Window::request_close() noexcept {
    glfwSetWindowShouldClose(m_window, GLFW_TRUE);
}

void Window::cancel_close() noexcept {
    glfwSetWindowShouldClose(m_window, GLFW_FALSE);
}

void Window::set_title(const std::string& title) {
    glfwSetWindowTitle(m_window, title.c_str());
}

void Window::swap_buffers() noexcept {
    glfwSwapBuffers(m_window);
}

} // namespace capriccio::app
