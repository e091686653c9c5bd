// The input scripts of `capriccio-app --script`: what each line means, and clear errors.
#include "capriccio/core/error.h"
#include "input_event.h"
#include "script.h"

#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

namespace capriccio::app {
namespace {

TEST(Script, ParsesEveryCommand) {
    const auto steps = parse_script(R"(# a comment
frames 3
wait
move 10 20.5   # trailing comment
press left ctrl
release middle
drag left 1 2 3 4
drag middle 1 2 3 4 16 shift
scroll -2
key ctrl+shift+z
keydown space
keyup space
drop /tmp/some file.exr
view depth
screenshot out.png
)",
                                    "t");
    ASSERT_EQ(steps.size(), 14u);
    EXPECT_EQ(steps[0], (ScriptStep{.op = ScriptOp::Frames, .line = 2, .numbers = {3}}));
    EXPECT_EQ(steps[2].numbers, (std::vector<double>{10, 20.5}));
    EXPECT_EQ(steps[3].button, GLFW_MOUSE_BUTTON_LEFT);
    EXPECT_EQ(steps[3].chord.mods, kModCtrl);
    EXPECT_EQ(steps[4].button, GLFW_MOUSE_BUTTON_MIDDLE);
    EXPECT_EQ(steps[5].numbers, (std::vector<double>{1, 2, 3, 4, 8}));
    EXPECT_EQ(steps[6].numbers.back(), 16);
    EXPECT_EQ(steps[6].chord.mods, kModShift);
    EXPECT_EQ(steps[7].numbers, (std::vector<double>{-2, 0}));
    EXPECT_EQ(steps[8].chord, (KeyChord{GLFW_KEY_Z, kModCtrl | kModShift}));
    EXPECT_EQ(steps[9].chord.key, GLFW_KEY_SPACE);
    EXPECT_EQ(steps[13].text, "out.png");
    EXPECT_EQ(steps[11].text, "/tmp/some file.exr");
    EXPECT_EQ(steps[12].view, ViewMode::Depth);
}

TEST(Script, KeyChords) {
    EXPECT_EQ(parse_key_chord("b"), (KeyChord{GLFW_KEY_B, 0}));
    EXPECT_EQ(parse_key_chord("]"), (KeyChord{GLFW_KEY_RIGHT_BRACKET, 0}));
    EXPECT_EQ(parse_key_chord("ctrl+0"), (KeyChord{GLFW_KEY_0, kModCtrl}));
    EXPECT_EQ(parse_key_chord("ctrl+-"), (KeyChord{GLFW_KEY_MINUS, kModCtrl}));
    EXPECT_EQ(parse_key_chord("escape"), (KeyChord{GLFW_KEY_ESCAPE, 0}));
    EXPECT_THROW(parse_key_chord("ctrl+banana"), ParameterError);
    EXPECT_THROW(parse_key_chord("z+ctrl+z"), ParameterError);
}

TEST(Script, ErrorsNameTheLine) {
    try {
        parse_script("frames 1\nmove 1\n", "s.script");
        FAIL() << "no error";
    } catch (const ParameterError& e) {
        EXPECT_STREQ(e.what(), "s.script:2: 'move' takes 2 arguments, not 1");
    }
    EXPECT_THROW(parse_script("paint 1 2\n", "s"), ParameterError);
    EXPECT_THROW(parse_script("press thumb\n", "s"), ParameterError);
    EXPECT_THROW(parse_script("view x-ray\n", "s"), ParameterError);
    EXPECT_THROW(parse_script("frames many\n", "s"), ParameterError);
}

TEST(Script, ClickNamesAToolboxControlByTheRestOfTheLine) {
    const auto steps = parse_script("click cutout:Street lamp\nclick Commit cut-out\n", "t");
    ASSERT_EQ(steps.size(), 2u);
    EXPECT_EQ(steps[0].op, ScriptOp::Click);
    EXPECT_EQ(steps[0].text, "cutout:Street lamp");
    EXPECT_EQ(steps[1].text, "Commit cut-out");
    EXPECT_THROW(parse_script("click\n", "s"), ParameterError);
}

TEST(Script, TypeTakesTheRestOfTheLineAsText) {
    const auto steps = parse_script("type /tmp/my work/city.capriccio\n", "t");
    ASSERT_EQ(steps.size(), 1u);
    EXPECT_EQ(steps[0].op, ScriptOp::Type);
    EXPECT_EQ(steps[0].text, "/tmp/my work/city.capriccio");
    EXPECT_THROW(parse_script("type\n", "s"), ParameterError);
}

} // namespace
} // namespace capriccio::app
