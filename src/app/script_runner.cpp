#include "app.h"
#include "capriccio/core/error.h"
#include "glfw_callbacks.h"
#include "script.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <string>
#include <vector>

namespace capriccio::app {
namespace {

/// The code points of UTF-8 `text` (what a keyboard's character callback reports one by one).
std::vector<unsigned> utf8_codepoints(const std::string& text) {
    std::vector<unsigned> out;
    for (std::size_t i = 0; i < text.size();) {
        const auto byte = [&](std::size_t k) {
            return unsigned(static_cast<unsigned char>(text[k]));
        };
        const unsigned b = byte(i);
        if (b >= 0x80 && b < 0xC0)
            throw ParameterError("type: the text is not UTF-8");
        const std::size_t n = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : 4;
        if (i + n > text.size())
            throw ParameterError("type: the text is not UTF-8");
        unsigned c = n == 1 ? b : b & (0x7Fu >> n);
        for (std::size_t k = 1; k < n; ++k) {
            if ((byte(i + k) >> 6) != 0x2)
                throw ParameterError("type: the text is not UTF-8");
            c = (c << 6) | (byte(i + k) & 0x3F);
        }
        out.push_back(c);
        i += n;
    }
    return out;
}

/// The modifier keys of `mods`, in the order a hand presses them.
std::vector<int> modifier_keys(int mods) {
    std::vector<int> keys;
    if (mods & kModCtrl)
        keys.push_back(GLFW_KEY_LEFT_CONTROL);
    if (mods & kModShift)
        keys.push_back(GLFW_KEY_LEFT_SHIFT);
    if (mods & kModAlt)
        keys.push_back(GLFW_KEY_LEFT_ALT);
    if (mods & kModSuper)
        keys.push_back(GLFW_KEY_LEFT_SUPER);
    return keys;
}

/// Presses the chord's modifiers, then its key, as a keyboard reports them.
void chord_down(GLFWwindow* w, const KeyChord& chord) {
    int held = 0;
    for (int key : modifier_keys(chord.mods)) {
        on_key(w, key, 0, GLFW_PRESS, held);
        held |= key == GLFW_KEY_LEFT_CONTROL ? kModCtrl
                : key == GLFW_KEY_LEFT_SHIFT ? kModShift
                : key == GLFW_KEY_LEFT_ALT   ? kModAlt
                                             : kModSuper;
    }
    if (chord.key)
        on_key(w, chord.key, 0, GLFW_PRESS, chord.mods);
}

void chord_up(GLFWwindow* w, const KeyChord& chord) {
    if (chord.key)
        on_key(w, chord.key, 0, GLFW_RELEASE, chord.mods);
    std::vector<int> keys = modifier_keys(chord.mods);
    std::reverse(keys.begin(), keys.end());
    for (int key : keys)
        on_key(w, key, 0, GLFW_RELEASE, chord.mods);
}

void run_step(App& app, const ScriptStep& s) {
    GLFWwindow* w = app.window_handle();
    const std::vector<double>& v = s.numbers;
    switch (s.op) {
    case ScriptOp::Frames:
        for (int i = 0; i < int(v[0]); ++i)
            app.frame();
        return;
    case ScriptOp::Wait:
        app.run_until_idle();
        return;
    case ScriptOp::Move:
        on_cursor_pos(w, v[0], v[1]);
        break;
    case ScriptOp::Press:
    case ScriptOp::Release:
        on_mouse_button(w, s.button, s.op == ScriptOp::Press ? GLFW_PRESS : GLFW_RELEASE,
                        s.chord.mods);
        break;
    case ScriptOp::Drag: {
        chord_down(w, s.chord);
        on_cursor_pos(w, v[0], v[1]);
        app.frame();
        on_mouse_button(w, s.button, GLFW_PRESS, s.chord.mods);
        app.frame();
        const int steps = std::max(1, int(v[4]));
        for (int i = 1; i <= steps; ++i) {
            const double t = double(i) / steps;
            on_cursor_pos(w, v[0] + (v[2] - v[0]) * t, v[1] + (v[3] - v[1]) * t);
            app.frame();
        }
        on_mouse_button(w, s.button, GLFW_RELEASE, s.chord.mods);
        chord_up(w, s.chord);
        break;
    }
    case ScriptOp::Scroll:
        on_scroll(w, v[1], v[0]);
        break;
    case ScriptOp::Key:
        chord_down(w, s.chord);
        app.frame();
        chord_up(w, s.chord);
        break;
    case ScriptOp::KeyDown:
        chord_down(w, s.chord);
        break;
    case ScriptOp::KeyUp:
        chord_up(w, s.chord);
        break;
    case ScriptOp::Drop: {
        const char* paths[] = {s.text.c_str()};
        on_drop(w, 1, paths);
        break;
    }
    case ScriptOp::Type:
        for (const unsigned codepoint : utf8_codepoints(s.text))
            on_char(w, codepoint);
        break;
    case ScriptOp::View:
        app.ui().view_mode = s.view;
        break;
    case ScriptOp::Screenshot:
        write_screenshot(app.capture_frame(), s.text);
        return;
    case ScriptOp::Click: {
        const auto& widgets = app.ui().widgets;
        const auto it = widgets.find(s.text);
        if (it == widgets.end())
            throw ParameterError("no toolbox control '" + s.text + "' is shown");
        const glm::dvec2 c = it->second.centre();
        on_cursor_pos(w, c.x, c.y);
        app.frame();
        on_mouse_button(w, GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, 0);
        app.frame();
        on_mouse_button(w, GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, 0);
        break;
    }
    }
    app.frame();
}

} // namespace

void run_script(App& app, const std::vector<ScriptStep>& steps) {
    for (const ScriptStep& s : steps) {
        try {
            run_step(app, s);
        } catch (const Error& e) {
            throw Error("script line " + std::to_string(s.line) + ": " + e.what());
        }
    }
}

} // namespace capriccio::app
