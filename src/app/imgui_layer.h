#pragma once
/// Dear ImGui on the window, fed by the app's own input state.
struct GLFWwindow;

namespace capriccio::app {

struct InputState;

/// Creates the ImGui context and its GLFW and OpenGL 3 backends (without their callbacks: the
/// app's callbacks forward to them). Needs the window's context current. One per process.
class ImGuiLayer {
public:
    explicit ImGuiLayer(GLFWwindow* window);
    ~ImGuiLayer();
    ImGuiLayer(const ImGuiLayer&) = delete;
    ImGuiLayer& operator=(const ImGuiLayer&) = delete;

    /// Starts a UI frame. The mouse position and buttons come from `input`, not from polling the
    /// window system, so that synthetic events reach the widgets as real ones do.
    void begin_frame(const InputState& input);
    /// Renders the frame's UI over what is in the framebuffer.
    void end_frame();
};

} // namespace capriccio::app
