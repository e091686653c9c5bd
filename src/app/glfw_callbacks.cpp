#include "glfw_callbacks.h"

#include "input_event.h"

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>

namespace capriccio::app {
namespace {

static_assert(kModShift == GLFW_MOD_SHIFT && kModCtrl == GLFW_MOD_CONTROL &&
              kModAlt == GLFW_MOD_ALT && kModSuper == GLFW_MOD_SUPER);

InputQueue* queue_of(GLFWwindow* window) {
    return static_cast<InputQueue*>(glfwGetWindowUserPointer(window));
}

/// Dear ImGui's backend needs its context and its GLFW data; events may come before the UI is up.
bool imgui_ready() {
    return ImGui::GetCurrentContext() != nullptr &&
           ImGui::GetIO().BackendPlatformUserData != nullptr;
}

void push(GLFWwindow* window, InputEvent event) {
    if (InputQueue* q = queue_of(window)) {
        event.time = glfwGetTime();
        q->push(std::move(event));
    }
}

KeyAction key_action(int action) {
    return action == GLFW_PRESS    ? KeyAction::Press
           : action == GLFW_REPEAT ? KeyAction::Repeat
                                   : KeyAction::Release;
}

} // namespace

void install_input_callbacks(GLFWwindow* window, InputQueue& queue) {
    glfwSetWindowUserPointer(window, &queue);
    glfwSetCursorPosCallback(window, on_cursor_pos);
    glfwSetMouseButtonCallback(window, on_mouse_button);
    glfwSetScrollCallback(window, on_scroll);
    glfwSetKeyCallback(window, on_key);
    glfwSetCharCallback(window, on_char);
    glfwSetDropCallback(window, on_drop);
    glfwSetWindowFocusCallback(window, on_focus);
    glfwSetCursorEnterCallback(window, on_cursor_enter);
}

void on_cursor_pos(GLFWwindow* window, double x, double y) {
    // ImGui 1.86's backend polls the position itself; the frame loop overrides it from the queue.
    push(window, {.kind = InputEventKind::CursorMove, .cursor = {x, y}});
}

void on_mouse_button(GLFWwindow* window, int button, int action, int mods) {
    if (imgui_ready())
        ImGui_ImplGlfw_MouseButtonCallback(window, button, action, mods);
    push(window, {.kind = InputEventKind::MouseButton,
                  .button = MouseButton(button),
                  .action = action == GLFW_PRESS ? KeyAction::Press : KeyAction::Release,
                  .mods = mods});
}

void on_scroll(GLFWwindow* window, double dx, double dy) {
    if (imgui_ready())
        ImGui_ImplGlfw_ScrollCallback(window, dx, dy);
    push(window, {.kind = InputEventKind::Scroll, .scroll = {dx, dy}});
}

void on_key(GLFWwindow* window, int key, int scancode, int action, int mods) {
    if (imgui_ready())
        ImGui_ImplGlfw_KeyCallback(window, key, scancode, action, mods);
    push(window,
         {.kind = InputEventKind::Key, .action = key_action(action), .key = key, .mods = mods});
}

void on_char(GLFWwindow* window, unsigned int codepoint) {
    if (imgui_ready())
        ImGui_ImplGlfw_CharCallback(window, codepoint);
    push(window, {.kind = InputEventKind::Char, .codepoint = codepoint});
}

void on_drop(GLFWwindow* window, int count, const char** paths) {
    InputEvent e{.kind = InputEventKind::Drop};
    for (int i = 0; i < count; ++i)
        e.paths.emplace_back(paths[i]);
    push(window, std::move(e));
}

void on_focus(GLFWwindow* window, int focused) {
    if (imgui_ready())
        ImGui_ImplGlfw_WindowFocusCallback(window, focused);
    push(window, {.kind = InputEventKind::Focus, .focused = focused != 0});
}

void on_cursor_enter(GLFWwindow* window, int entered) {
    if (imgui_ready())
        ImGui_ImplGlfw_CursorEnterCallback(window, entered);
}

} // namespace capriccio::app
