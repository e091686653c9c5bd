#pragma once
/// Test scripts: synthetic input fed through the same GLFW callbacks a real mouse and keyboard
/// use, for `capriccio-app --script FILE` and the GUI tests.
///
/// One command per line; `#` starts a comment. Coordinates are window coordinates (screen
/// units, origin top-left). Every input command is followed by one frame.
///   frames N                  run N frames
///   wait                      run frames until nothing is loading or deriving
///   move X Y                  the cursor
///   press BUTTON [MODS]       BUTTON: left, right, middle; MODS: e.g. ctrl+shift
///   release BUTTON [MODS]
///   drag BUTTON X0 Y0 X1 Y1 [STEPS] [MODS]   move, press, STEPS moves (default 8), release
///   scroll DY [DX]            wheel steps at the cursor (+ zooms in)
///   key CHORD                 press and release, e.g. ctrl+z, ctrl+shift+z, b, ], space
///   keydown CHORD / keyup CHORD
///   drop PATH                 a file dropped on the window (opens it); PATH is the rest of
///                             the line
///   type TEXT                 characters typed (into the text field that has the focus);
///                             TEXT is the rest of the line
///   view NAME                 the inspection view: colour, depth, materials, normals, ...
///   screenshot PATH           the framebuffer as a PNG
///   click LABEL               a left click on the toolbox control drawn under LABEL (see
///                             UiState::widgets: "Cut-out (C)", "cutout:Tree", "history:0"...)
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "view_mode.h"

namespace capriccio::app {

class App;

enum class ScriptOp {
    Frames,
    Wait,
    Move,
    Press,
    Release,
    Drag,
    Scroll,
    Key,
    KeyDown,
    KeyUp,
    Drop,
    View,
    Screenshot,
    Click,
    Type
};

/// A key and its modifiers (kMod* bits), as "ctrl+shift+z" names them.
struct KeyChord {
    int key = 0; ///< GLFW key code; 0 for a chord of modifiers only
    int mods = 0;
    bool operator==(const KeyChord&) const = default;
};

struct ScriptStep {
    ScriptOp op = ScriptOp::Frames;
    int line = 0;
    std::vector<double> numbers{}; ///< Frames: N; Move: X Y; Drag: X0 Y0 X1 Y1 STEPS; Scroll: DY DX
    int button = 0;                ///< Press, Release, Drag: GLFW mouse button
    KeyChord chord{};              ///< Key, KeyDown, KeyUp; modifiers for the mouse commands
    std::string text{};            ///< Drop, Screenshot: the path; Click: the label; Type
    ViewMode view = ViewMode::Colour;
    bool operator==(const ScriptStep&) const = default;
};

/// Parses "ctrl+shift+z", "b", "]", "space", "escape"... Throws ParameterError.
KeyChord parse_key_chord(std::string_view text);

/// Parses a script; `name` prefixes messages ("smoke.script:3: ..."). Throws ParameterError.
std::vector<ScriptStep> parse_script(std::string_view text, const std::string& name);
/// Reads and parses a script file. Throws FileError or ParameterError.
std::vector<ScriptStep> load_script(const std::filesystem::path& path);

/// Feeds `steps` to `app` through its window's GLFW callbacks, running frames between them.
void run_script(App& app, const std::vector<ScriptStep>& steps);

} // namespace capriccio::app
