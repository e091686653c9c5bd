#pragma once
/// The functions GLFW calls back with input. Each forwards the report to Dear ImGui's GLFW backend
/// and appends one InputEvent to the InputQueue that the window's user pointer names. Tests and
/// `--script` call these same functions with synthetic values, so they exercise the real path.
struct GLFWwindow;

namespace capriccio::app {

class InputQueue;

/// Makes `queue` the window's user pointer and installs the callbacks below. `queue` must outlive
/// the window's callbacks.
void install_input_callbacks(GLFWwindow* window, InputQueue& queue);

void on_cursor_pos(GLFWwindow* window, double x, double y);
void on_mouse_button(GLFWwindow* window, int button, int action, int mods);
void on_scroll(GLFWwindow* window, double dx, double dy);
void on_key(GLFWwindow* window, int key, int scancode, int action, int mods);
void on_char(GLFWwindow* window, unsigned int codepoint);
void on_drop(GLFWwindow* window, int count, const char** paths);
void on_focus(GLFWwindow* window, int focused);
void on_cursor_enter(GLFWwindow* window, int entered);

} // namespace capriccio::app
