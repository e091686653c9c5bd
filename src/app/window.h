#pragma once
/// The application's one GLFW window with its OpenGL 3.3 core context.
#include <string>

#include <glm/vec2.hpp>

struct GLFWwindow;

namespace capriccio::app {

/// Initialises GLFW, opens the window and makes its context current; terminates GLFW when
/// destroyed. One at a time per process.
class Window {
public:
    /// Throws Error with GLFW's message when there is no display or no OpenGL 3.3.
    Window(int width, int height, const std::string& title, bool vsync);
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;

    GLFWwindow* handle() const noexcept { return m_window; }
    /// Size in screen units (what cursor positions are measured in).
    glm::dvec2 size() const noexcept;
    /// Size in framebuffer pixels.
    glm::ivec2 framebuffer_size() const noexcept;
    bool should_close() const noexcept;
    void request_close() noexcept;
    /// Takes back a close the window manager (or request_close) asked for.
    void cancel_close() noexcept;
    void set_title(const std::string& title);
    void swap_buffers() noexcept;

private:
    GLFWwindow* m_window = nullptr;
};

} // namespace capriccio::app
