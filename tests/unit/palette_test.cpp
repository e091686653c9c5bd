// Brush palettes: saved and read back unchanged, merged without losing presets, newer keys
// warned about, and every broken file refused with one line that says where.
#include "capriccio/core/error.h"
#include "capriccio/document/palette.h"
#include "effect_test_support.h"
#include "test_support.h"

#include <fstream>

using namespace capriccio;

namespace {

Palette sample_palette() {
    ToolPreset a;
    a.name = "Red wash";
    a.help = "a translucent red";
    a.effect = "colour";
    a.params.set("pick_up", 0.25);
    a.params.set("from", std::string("canvas"));
    a.colour = {0.8f, 0.1f, 0.05f};
    a.brush = {.space = paint::BrushSpace::Perspective,
               .radius = 0.5f,
               .hardness = 0.3f,
               .opacity = 0.4f,
               .pressure_to_size = paint::Curve::identity()};
    a.paint = {.mode = paint::PaintMode::Multiply,
               .locks = {.material = true, .accumulation = true, .colour_tolerance = 0.1f}};
    ToolPreset b;
    b.name = "Pick-up";
    b.params.set("pick_up", 1.0);
    return {.name = "Test", .presets = {a, b}};
}

std::string message_of(const std::string& text) {
    try {
        parse_palette(text, "p.json");
    } catch (const FormatError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(Palette, SavedAndReadBackUnchanged) {
    const auto dir = test::scratch_dir("palette");
    const Palette p = sample_palette();
    save_palette(p, dir / "p.json");
    const PaletteRead back = read_palette(dir / "p.json");
    EXPECT_EQ(back.palette, p);
    EXPECT_TRUE(back.warnings.empty());
    // Human-readable: one key a line, the names as written.
    std::ifstream in(dir / "p.json");
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_NE(text.find("\"name\": \"Red wash\""), std::string::npos);
    EXPECT_NE(text.find("\"mode\": \"multiply\""), std::string::npos);
}

TEST(Palette, KeysFromANewerVersionAreWarnedAboutAndSkipped) {
    std::string text = palette_json(sample_palette());
    text.replace(text.find("\"name\": \"Test\""), 14, "\"name\": \"Test\", \"shelf\": 3");
    text.replace(text.find("\"hardness\""), 10, "\"tip_shape\": \"oval\", \"hardness\"");
    text.replace(text.find("\"pick_up\": 0.25"), 15, "\"pick_up\": 0.25, \"swirl\": 2");
    const PaletteRead r = parse_palette(text, "p.json");
    EXPECT_EQ(r.palette, sample_palette());
    ASSERT_EQ(r.warnings.size(), 3u);
    const std::string all = r.warnings[0] + r.warnings[1] + r.warnings[2];
    EXPECT_NE(all.find("p.json: shelf: unknown key"), std::string::npos) << all;
    EXPECT_NE(all.find("presets[0].brush.tip_shape"), std::string::npos) << all;
    EXPECT_NE(all.find("presets[0].params.swirl"), std::string::npos) << all;
    // A preset of an effect this version lacks is skipped, the others kept.
    text.replace(text.find("\"effect\": \"colour\""), 18, "\"effect\": \"hologram\"");
    const PaletteRead skipped = parse_palette(text, "p.json");
    EXPECT_EQ(skipped.palette.presets.size(), 1u);
    EXPECT_NE(skipped.warnings.back().find("hologram"), std::string::npos);
}

TEST(Palette, BrokenFilesGiveOneLineThatSaysWhere) {
    const std::string good = palette_json(sample_palette());
    auto with = [&](const std::string& from, const std::string& to) {
        std::string t = good;
        const std::size_t at = t.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return t.replace(at, from.size(), to);
    };
    Palette negative = sample_palette();
    negative.presets[0].colour.r = -1;
    const std::string negative_colour = palette_json(negative);
    const std::pair<std::string, std::string> cases[] = {
        {good.substr(0, good.size() / 2), "not valid JSON"},
        {"[1, 2]", "not a Capriccio palette"},
        {"{\"capriccio_palette\": 99, \"presets\": []}", "newer than this Capriccio"},
        {"{\"capriccio_palette\": 1}", "presets: expected an array"},
        {with("\"radius\": 0.5", "\"radius\": 0"), "presets[0].brush.radius: 0 is outside"},
        {with("\"radius\": 0.5", "\"radius\": \"big\""),
         "presets[0].brush.radius: expected a number"},
        {with("\"mode\": \"multiply\"", "\"mode\": \"glaze\""), "unknown paint mode \"glaze\""},
        {with("\"pick_up\": 0.25", "\"pick_up\": 7"), "'pick_up' must be in [0, 1]"},
        {with("\"from\": \"canvas\"", "\"from\": 3"), "params.from: expected a string"},
        {with("\"name\": \"Red wash\"", "\"name\": \"\""),
         "presets[0].name: a preset needs a name"},
        {with("\"material\": true", "\"material\": 1"), "locks.material: expected true or false"},
        {negative_colour, "presets[0].colour: a colour's channels must be finite"},
    };
    for (const auto& [text, expected] : cases) {
        const std::string m = message_of(text);
        EXPECT_NE(m.find(expected), std::string::npos) << "got: " << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
        EXPECT_EQ(m.rfind("p.json", 0), 0u) << m;
    }
}

TEST(Palette, MissingOrHugeFilesAndFailedSavesLeaveFilesAlone) {
    const auto dir = test::scratch_dir("palette-files");
    EXPECT_THROW(read_palette(dir / "absent.json"), FileError);
    {
        std::ofstream big(dir / "big.json");
        big << std::string(17u << 20, ' ');
    }
    EXPECT_THROW(read_palette(dir / "big.json"), FormatError);
    // A save that cannot complete leaves the old file exactly as it was and no temporary.
    save_palette(sample_palette(), dir / "p.json");
    std::filesystem::create_directory(dir / "p.json.blocked");
    EXPECT_THROW(save_palette(sample_palette(), dir / "nowhere" / "p.json"), FileError);
    EXPECT_THROW(save_palette(sample_palette(), dir / "p.json.blocked"), FileError);
    EXPECT_EQ(read_palette(dir / "p.json").palette, sample_palette());
    for (const auto& entry : std::filesystem::directory_iterator(dir))
        EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
}

TEST(Palette, MergingKeepsEveryPresetOnce) {
    const Palette a = sample_palette();
    Palette b = sample_palette();
    b.presets[0].colour = {0, 0, 1}; // same name, different setting
    ToolPreset extra;
    extra.name = "Extra";
    b.presets.push_back(extra);
    const Palette m = merge_palettes(a, b);
    ASSERT_EQ(m.presets.size(), 4u);
    EXPECT_EQ(m.presets[2].name, "Red wash (2)");
    EXPECT_EQ(m.presets[2].colour, (Rgb{0, 0, 1}));
    EXPECT_EQ(m.presets[3].name, "Extra");
    EXPECT_EQ(merge_palettes(m, m), m);
}

TEST(Palette, APresetFillsWithItsWholeSetting) {
    auto doc = test::sample_document("boxes", 96, 64);
    ToolPreset p = sample_palette().presets[0];
    p.paint.mode = paint::PaintMode::Gouache;
    p.paint.locks = {.material = true};
    p.brush.opacity = 1;
    p.params = {};
    doc->apply(preset_fill(p, 48.5f, 62.5f));
    const std::uint32_t m = doc->material().at(48, 62);
    EXPECT_EQ(doc->canvas().at(48, 62), (Rgba{0.8f, 0.1f, 0.05f, 1}));
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 96; ++x)
            if (doc->material().at(x, y) != m) {
                ASSERT_EQ(doc->canvas().at(x, y), doc->input().colour.at(x, y));
            }
}
