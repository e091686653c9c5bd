#pragma once
/// What the window reports, as plain values: the GLFW callbacks turn each report into one
/// InputEvent, and everything after them (tool controller, tests, scripts) sees only these.
#include <array>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

namespace capriccio::app {

enum class InputEventKind { CursorMove, MouseButton, Scroll, Key, Char, Drop, Focus };

/// Mouse buttons, numbered as GLFW numbers them (3..7 are extra buttons).
enum class MouseButton : int { Left = 0, Right = 1, Middle = 2 };

enum class KeyAction { Press, Release, Repeat };

/// Modifier bits, with GLFW's values (GLFW_MOD_SHIFT, ..._CONTROL, ..._ALT, ..._SUPER).
inline constexpr int kModShift = 0x1;
inline constexpr int kModCtrl = 0x2;
inline constexpr int kModAlt = 0x4;
inline constexpr int kModSuper = 0x8;

/// One report from the window. Only the fields of its kind matter, except `cursor` and `time`,
/// which every event carries.
struct InputEvent {
    InputEventKind kind = InputEventKind::CursorMove;
    /// Cursor in window coordinates (screen units, origin at the top-left, y down) at the event.
    glm::dvec2 cursor{0.0};
    MouseButton button = MouseButton::Left; ///< MouseButton
    KeyAction action = KeyAction::Press;    ///< MouseButton (Press or Release), Key
    int key = 0;                            ///< Key: GLFW key code
    int mods = 0;                           ///< MouseButton, Key: kMod* bits
    glm::dvec2 scroll{0.0};                 ///< Scroll: wheel steps, +y away from the user
    unsigned codepoint = 0;                 ///< Char: Unicode code point
    std::vector<std::string> paths{};       ///< Drop: files dropped on the window
    bool focused = true;                    ///< Focus
    double time = 0;                        ///< seconds since GLFW started
    float pressure = 1; ///< CursorMove, MouseButton: a pen's pressure 0..1 (a mouse: 1)
};

/// What the events so far say about the mouse, for Dear ImGui (which is fed the same state, so
/// that synthetic events drive it exactly as real ones do).
struct InputState {
    glm::dvec2 cursor{-1.0e9};     ///< far outside the window until the first move
    std::array<bool, 8> down{};    ///< buttons held
    std::array<bool, 8> pressed{}; ///< pressed since the last frame (a click within one frame)
    int mods = 0;
};

/// The queue between the GLFW callbacks and the frame loop. Single-threaded: GLFW calls back on
/// the main thread, from glfwPollEvents or from whoever calls the callback functions.
class InputQueue {
public:
    /// Appends `event`; it takes the current cursor and updates the state.
    void push(InputEvent event);
    /// The events since the last call, in order.
    std::vector<InputEvent> take();
    const InputState& state() const noexcept { return m_state; }
    /// Forgets the clicks of the frame that ends.
    void end_frame() noexcept { m_state.pressed = {}; }

private:
    std::vector<InputEvent> m_events;
    InputState m_state;
};

} // namespace capriccio::app
