// The user's tablet settings file: what is written reads back the same, a broken or hostile
// file is one FormatError naming the key (never a crash), pressure curves are validated, the
// file lives where XDG says, and new settings reach a mapper in the middle of a session.
#include "capriccio/core/error.h"
#include "capriccio/tablet/pen_settings_file.h"
#include "test_support.h"

#include <cstdlib>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace capriccio::tablet {
namespace {

PenMappingSettings edited() {
    PenMappingSettings s;
    s.pressure_curve = {{{0, 0.05f}, {0.25f, 0.5f}, {0.7f, 0.8f}, {1, 1}}};
    s.barrel1 = PointerButton::Middle;
    s.barrel2 = PointerButton::Left;
    s.keep_aspect = false;
    return s;
}

void expect_same(const PenMappingSettings& a, const PenMappingSettings& b) {
    EXPECT_EQ(a.pressure_curve, b.pressure_curve);
    EXPECT_EQ(a.barrel1, b.barrel1);
    EXPECT_EQ(a.barrel2, b.barrel2);
    EXPECT_EQ(a.keep_aspect, b.keep_aspect);
}

/// The message of the FormatError `text` gives, or "" when it parses.
std::string error_of(const std::string& text) {
    try {
        parse_pen_settings(text, "tablet.json");
    } catch (const FormatError& e) {
        return e.what();
    }
    return "";
}

void write(const std::filesystem::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
}

TEST(TabletSettings, RoundTripThroughTextAndFile) {
    const PenMappingSettings s = edited();
    const std::string text = pen_settings_json(s);
    expect_same(parse_pen_settings(text, "x"), s);
    // Readable: the floats as short as they read back exactly.
    EXPECT_NE(text.find("[[0, 0.05], [0.25, 0.5], [0.7, 0.8], [1, 1]]"), std::string::npos) << text;
    expect_same(parse_pen_settings(pen_settings_json({}), "x"), PenMappingSettings{});
    // Through a file, in a folder that does not exist yet; no temporary is left behind.
    const auto dir = test::scratch_dir("tablet_settings_round_trip");
    const auto path = dir / "capriccio" / "tablet.json";
    write_pen_settings(path, s);
    const auto back = read_pen_settings(path);
    ASSERT_TRUE(back);
    expect_same(*back, s);
    EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
    // Writing again replaces it.
    write_pen_settings(path, {});
    expect_same(*read_pen_settings(path), PenMappingSettings{});
}

TEST(TabletSettings, AMissingFileIsTheDefaultsAndMissingKeysKeepTheirs) {
    EXPECT_FALSE(read_pen_settings(test::scratch_dir("tablet_settings_missing") / "none.json"));
    const PenMappingSettings s = parse_pen_settings(R"({"capriccio_tablet": 1,
        "barrel1": "left"})",
                                                    "x");
    EXPECT_EQ(s.barrel1, PointerButton::Left);
    EXPECT_EQ(s.barrel2, PenMappingSettings{}.barrel2);
    EXPECT_EQ(s.pressure_curve, paint::Curve::identity());
    EXPECT_TRUE(s.keep_aspect);
}

TEST(TabletSettings, BrokenFilesAreOneErrorNamingTheKey) {
    const auto expect_error = [](const std::string& text, const std::string& part) {
        const std::string message = error_of(text);
        EXPECT_NE(message.find("tablet.json: "), std::string::npos) << text << ": " << message;
        EXPECT_NE(message.find(part), std::string::npos) << text << ": " << message;
    };
    expect_error("", "not valid JSON");
    expect_error(R"({"capriccio_tablet": 1, "keep_aspect": tr)", "not valid JSON");
    expect_error("[1, 2]", "expected a JSON object");
    expect_error(R"({"pressure_curve": [[0, 0], [1, 1]]})", "no \"capriccio_tablet\"");
    expect_error(R"({"capriccio_tablet": 2})", "version 2");
    expect_error(R"({"capriccio_tablet": "1"})", "capriccio_tablet");
    expect_error(R"({"capriccio_tablet": 1, "pressure_curve": 3})", "pressure_curve");
    expect_error(R"({"capriccio_tablet": 1, "pressure_curve": [[0, 0], [1]]})",
                 "pressure_curve[1]");
    expect_error(R"({"capriccio_tablet": 1, "pressure_curve": [[0, 0], ["a", 1]]})",
                 "pressure_curve[1]");
    expect_error(R"({"capriccio_tablet": 1, "pressure_curve": [[0, 0], [1, 1.5]]})",
                 "outside 0..1");
    expect_error(R"({"capriccio_tablet": 1, "pressure_curve": [[0, 0], [-0.1, 1]]})",
                 "outside 0..1");
    expect_error(R"({"capriccio_tablet": 1, "pressure_curve": [[0.5, 0], [0.2, 1]]})",
                 "x must increase");
    expect_error(R"({"capriccio_tablet": 1, "pressure_curve": [[0.5, 0]]})", "at least 2");
    expect_error(R"({"capriccio_tablet": 1, "pressure_curve": [[0, 0], [1, 1e999]]})",
                 "not valid JSON");
    expect_error(R"({"capriccio_tablet": 1, "barrel1": "thumb"})", "barrel1");
    expect_error(R"({"capriccio_tablet": 1, "barrel2": 2})", "barrel2");
    expect_error(R"({"capriccio_tablet": 1, "keep_aspect": 1})", "keep_aspect");
    std::string many = R"({"capriccio_tablet": 1, "pressure_curve": [)";
    for (int i = 0; i <= 64; ++i)
        many += (i ? "," : "") + std::string("[") + std::to_string(i / 64.0) + ",0]";
    expect_error(many + "]}", "at most 64");
}

TEST(TabletSettings, HostileFilesAreErrorsNeverCrashes) {
    const auto dir = test::scratch_dir("tablet_settings_hostile");
    // Deep nesting, a huge file, a folder in the file's place, random bytes.
    write(dir / "deep.json", std::string(20000, '[') + std::string(20000, ']'));
    EXPECT_THROW(read_pen_settings(dir / "deep.json"), FormatError);
    write(dir / "huge.json", std::string(kMaxPenSettingsBytes + 1, ' '));
    try {
        read_pen_settings(dir / "huge.json");
        ADD_FAILURE() << "a huge file was read";
    } catch (const FileError& e) {
        EXPECT_NE(std::string(e.what()).find("at most"), std::string::npos) << e.what();
    }
    std::filesystem::create_directories(dir / "folder.json");
    EXPECT_THROW(read_pen_settings(dir / "folder.json"), FileError);
    std::mt19937 random(9);
    const std::string valid = pen_settings_json({});
    for (int i = 0; i < 2000; ++i) {
        std::string text = valid;
        for (int k = 0; k < 3; ++k)
            text[random() % text.size()] = char(random() % 256);
        try {
            const PenMappingSettings s = parse_pen_settings(text, "fuzz");
            // Whatever parses is a usable curve.
            EXPECT_FALSE(pressure_curve_problem(s.pressure_curve)) << text;
        } catch (const FormatError&) {
        }
    }
}

TEST(TabletSettings, PressureCurvesAreValidated) {
    EXPECT_FALSE(pressure_curve_problem(paint::Curve::identity()));
    EXPECT_FALSE(pressure_curve_problem(edited().pressure_curve));
    EXPECT_TRUE(pressure_curve_problem({}));
    EXPECT_TRUE(pressure_curve_problem(paint::Curve::constant(0.5f)));
    EXPECT_TRUE(pressure_curve_problem({{{0, 0}, {0, 1}}}));               // x repeats
    EXPECT_TRUE(pressure_curve_problem({{{0, 0}, {0.6f, 0}, {0.5f, 1}}})); // x goes back
    EXPECT_TRUE(pressure_curve_problem({{{0, 0}, {1, 1.01f}}}));
    EXPECT_TRUE(pressure_curve_problem({{{0, 0}, {1, std::nanf("")}}}));
    // An invalid curve is never written.
    const auto path = test::scratch_dir("tablet_settings_invalid") / "tablet.json";
    PenMappingSettings s;
    s.pressure_curve = {{{0.5f, 0.5f}}};
    EXPECT_THROW(write_pen_settings(path, s), ParameterError);
    EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(TabletSettings, AFileThatCannotBeWrittenIsAFileErrorAndLeavesTheOldOne) {
    const auto dir = test::scratch_dir("tablet_settings_unwritable");
    // Its folder's place is taken by a file.
    write(dir / "capriccio", "not a folder");
    EXPECT_THROW(write_pen_settings(dir / "capriccio" / "tablet.json", {}), FileError);
    // A folder in the file's place: the rename fails, the temporary goes, the folder stays.
    const auto path = dir / "tablet.json";
    std::filesystem::create_directories(path / "inside");
    EXPECT_THROW(write_pen_settings(path, edited()), FileError);
    EXPECT_TRUE(std::filesystem::is_directory(path / "inside"));
    EXPECT_FALSE(std::filesystem::exists(dir / "tablet.json.tmp"));
}

TEST(TabletSettings, TheFileLivesWhereXdgSays) {
    const char* old_xdg = std::getenv("XDG_CONFIG_HOME");
    const char* old_home = std::getenv("HOME");
    const std::string saved_xdg = old_xdg ? old_xdg : "", saved_home = old_home ? old_home : "";
    setenv("XDG_CONFIG_HOME", "/tmp/xdg-config", 1);
    setenv("HOME", "/home/someone", 1);
    EXPECT_EQ(default_pen_settings_path(), "/tmp/xdg-config/capriccio/tablet.json");
    setenv("XDG_CONFIG_HOME", "relative", 1); // invalid by the spec: ignored
    EXPECT_EQ(default_pen_settings_path(), "/home/someone/.config/capriccio/tablet.json");
    unsetenv("XDG_CONFIG_HOME");
    EXPECT_EQ(default_pen_settings_path(), "/home/someone/.config/capriccio/tablet.json");
    unsetenv("HOME");
    EXPECT_TRUE(default_pen_settings_path().empty());
    if (old_xdg)
        setenv("XDG_CONFIG_HOME", saved_xdg.c_str(), 1);
    if (old_home)
        setenv("HOME", saved_home.c_str(), 1);
}

TEST(TabletSettings, NewSettingsReachAMapperFromTheNextSample) {
    PenMapper m({}, 1.0);
    const glm::dvec2 w{100, 100};
    const PenSample touch{
        .x = 0.5, .y = 0.5, .pressure = 0.5f, .tip = true, .in_range = true, .buttons = kBarrel1};
    auto events = m.map(touch, w);
    ASSERT_EQ(events.size(), 2u);
    EXPECT_FLOAT_EQ(events[1].pressure, 0.5f);
    EXPECT_EQ(events[1].button, PointerButton::Right);
    PenMappingSettings s = edited(); // 0.5 lies between (0.25, 0.5) and (0.7, 0.8)
    m.set_settings(s);
    events = m.map(touch, w);
    ASSERT_EQ(events.size(), 1u);
    EXPECT_NEAR(events[0].pressure, 0.5f + 0.25f / 0.45f * 0.3f, 1e-6);
    // The press in progress keeps its button; the next one takes the new binding.
    PenSample up = touch;
    up.tip = false;
    events = m.map(up, w);
    ASSERT_EQ(events.back().kind, PointerEventKind::Release);
    EXPECT_EQ(events.back().button, PointerButton::Right);
    events = m.map(touch, w);
    EXPECT_EQ(events.back().button, PointerButton::Middle);
}

} // namespace
} // namespace capriccio::tablet
