#include "script.h"

#include "capriccio/core/error.h"
#include "input_event.h"

#include <GLFW/glfw3.h>

#include <charconv>
#include <fstream>
#include <sstream>
#include <utility>

namespace capriccio::app {
namespace {

std::vector<std::string> split(std::string_view s, char separator) {
    std::vector<std::string> parts;
    std::string current;
    for (char c : s) {
        if (c == separator) {
            parts.push_back(std::exchange(current, {}));
        } else {
            current += c;
        }
    }
    parts.push_back(current);
    return parts;
}

int key_code(std::string_view name) {
    if (name.size() == 1) {
        const char c = name[0];
        if (c >= 'a' && c <= 'z')
            return GLFW_KEY_A + (c - 'a');
        if (c >= '0' && c <= '9')
            return GLFW_KEY_0 + (c - '0');
        switch (c) {
        case '[':
            return GLFW_KEY_LEFT_BRACKET;
        case ']':
            return GLFW_KEY_RIGHT_BRACKET;
        case '-':
            return GLFW_KEY_MINUS;
        case '=':
            return GLFW_KEY_EQUAL;
        default:
            break;
        }
    }
    static const std::pair<std::string_view, int> names[] = {
        {"space", GLFW_KEY_SPACE},
        {"escape", GLFW_KEY_ESCAPE},
        {"enter", GLFW_KEY_ENTER},
        {"tab", GLFW_KEY_TAB},
        {"backspace", GLFW_KEY_BACKSPACE},
        {"delete", GLFW_KEY_DELETE},
        {"left", GLFW_KEY_LEFT},
        {"right", GLFW_KEY_RIGHT},
        {"up", GLFW_KEY_UP},
        {"down", GLFW_KEY_DOWN},
        {"minus", GLFW_KEY_MINUS},
        {"equal", GLFW_KEY_EQUAL},
        {"bracketleft", GLFW_KEY_LEFT_BRACKET},
        {"bracketright", GLFW_KEY_RIGHT_BRACKET}};
    for (const auto& [n, code] : names)
        if (n == name)
            return code;
    return -1;
}

int mod_bit(std::string_view name) {
    if (name == "ctrl" || name == "control")
        return kModCtrl;
    if (name == "shift")
        return kModShift;
    if (name == "alt")
        return kModAlt;
    if (name == "super")
        return kModSuper;
    return 0;
}

int mouse_button(const std::string& name) {
    if (name == "left")
        return GLFW_MOUSE_BUTTON_LEFT;
    if (name == "right")
        return GLFW_MOUSE_BUTTON_RIGHT;
    if (name == "middle")
        return GLFW_MOUSE_BUTTON_MIDDLE;
    throw ParameterError("mouse button must be left, right or middle, not '" + name + "'");
}

double number(const std::string& s) {
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size())
        throw ParameterError("'" + s + "' is not a number");
    return v;
}

ViewMode view_named(const std::string& name) {
    for (ViewMode m : kViewModes) {
        std::string label(view_mode_label(m));
        for (char& c : label)
            c = char(std::tolower(static_cast<unsigned char>(c)));
        if (label == name)
            return m;
    }
    throw ParameterError("no view named '" + name + "'");
}

ScriptStep parse_line(const std::vector<std::string>& w) {
    const std::string& op = w[0];
    const std::size_t n = w.size() - 1;
    auto need = [&](std::size_t lo, std::size_t hi) {
        if (n < lo || n > hi)
            throw ParameterError("'" + op + "' takes " + std::to_string(lo) +
                                 (hi != lo ? " to " + std::to_string(hi) : std::string()) +
                                 " arguments, not " + std::to_string(n));
    };
    ScriptStep s;
    if (op == "frames") {
        need(1, 1);
        s = {.op = ScriptOp::Frames, .numbers = {number(w[1])}};
    } else if (op == "wait") {
        need(0, 0);
        s.op = ScriptOp::Wait;
    } else if (op == "move") {
        need(2, 2);
        s = {.op = ScriptOp::Move, .numbers = {number(w[1]), number(w[2])}};
    } else if (op == "press" || op == "release") {
        need(1, 2);
        s = {.op = op == "press" ? ScriptOp::Press : ScriptOp::Release,
             .button = mouse_button(w[1])};
        if (n == 2)
            s.chord = parse_key_chord(w[2]);
    } else if (op == "drag") {
        need(5, 7);
        s = {.op = ScriptOp::Drag,
             .numbers = {number(w[2]), number(w[3]), number(w[4]), number(w[5]),
                         n >= 6 ? number(w[6]) : 8.0},
             .button = mouse_button(w[1])};
        if (n == 7)
            s.chord = parse_key_chord(w[7]);
    } else if (op == "scroll") {
        need(1, 2);
        s = {.op = ScriptOp::Scroll, .numbers = {number(w[1]), n == 2 ? number(w[2]) : 0.0}};
    } else if (op == "key" || op == "keydown" || op == "keyup") {
        need(1, 1);
        s = {.op = op == "key"       ? ScriptOp::Key
                   : op == "keydown" ? ScriptOp::KeyDown
                                     : ScriptOp::KeyUp,
             .chord = parse_key_chord(w[1])};
        if (s.chord.key == 0)
            throw ParameterError("'" + w[1] + "' names no key");
    } else if (op == "drop" || op == "screenshot" || op == "click" || op == "type") {
        need(1, w.size());
        std::string path = w[1]; // the rest of the line: paths and labels may hold spaces
        for (std::size_t i = 2; i < w.size(); ++i)
            path += " " + w[i];
        s = {.op = op == "drop"         ? ScriptOp::Drop
                   : op == "screenshot" ? ScriptOp::Screenshot
                   : op == "click"      ? ScriptOp::Click
                                        : ScriptOp::Type,
             .text = path};
    } else if (op == "view") {
        need(1, 1);
        s = {.op = ScriptOp::View, .view = view_named(w[1])};
    } else {
        throw ParameterError("unknown command '" + op + "'");
    }
    return s;
}

} // namespace

KeyChord parse_key_chord(std::string_view text) {
    KeyChord chord;
    const std::vector<std::string> parts = split(text, '+');
    auto fail = [&] { return ParameterError("'" + std::string(text) + "' is not a key chord"); };
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
        const int bit = mod_bit(parts[i]);
        if (!bit)
            throw fail();
        chord.mods |= bit;
    }
    // The last part is the key, or a modifier when the chord only modifies a mouse command.
    if (const int code = key_code(parts.back()); code >= 0)
        chord.key = code;
    else if (const int bit = mod_bit(parts.back()))
        chord.mods |= bit;
    else
        throw fail();
    return chord;
}

std::vector<ScriptStep> parse_script(std::string_view text, const std::string& name) {
    std::vector<ScriptStep> steps;
    std::istringstream in{std::string(text)};
    std::string line;
    for (int number_of_line = 1; std::getline(in, line); ++number_of_line) {
        if (const auto hash = line.find('#'); hash != std::string::npos)
            line.erase(hash);
        std::istringstream words(line);
        std::vector<std::string> w;
        for (std::string word; words >> word;)
            w.push_back(word);
        if (w.empty())
            continue;
        try {
            ScriptStep s = parse_line(w);
            s.line = number_of_line;
            steps.push_back(std::move(s));
        } catch (const ParameterError& e) {
            throw ParameterError(name + ":" + std::to_string(number_of_line) + ": " + e.what());
        }
    }
    return steps;
}

std::vector<ScriptStep> load_script(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in)
        throw FileError(path.string(), "cannot read the script");
    std::ostringstream text;
    text << in.rdbuf();
    return parse_script(text.str(), path.filename().string());
}

} // namespace capriccio::app
