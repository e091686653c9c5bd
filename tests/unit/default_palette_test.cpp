// The shipped palette (brushes/default.palette.json): it reads cleanly, its presets are named
// and explained, it covers the seed papers' techniques, and every preset paints something on a
// sample city where its locks allow and is undone exactly.
#include "capriccio/document/palette.h"
#include "capriccio/geometry/geometry.h"
#include "effect_test_support.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

using namespace capriccio;

namespace {

const std::filesystem::path kDefaultPalette =
    std::filesystem::path(CAPRICCIO_SOURCE_DIR) / "brushes" / "default.palette.json";

/// A pixel on the sky: the first one with no surface.
std::pair<int, int> sky_pixel(const Document& doc) {
    const Plane<float>& depth = doc.depth();
    for (int y = 0; y < depth.height(); ++y)
        for (int x = 0; x < depth.width(); ++x)
            if (std::isinf(depth.at(x, y)))
                return {x, y};
    ADD_FAILURE() << "the sample has no sky";
    return {0, 0};
}

/// A pixel on a wall: on the plane with the most pixels among the upright ones (normal across
/// the up axis), so that material, plane and orientation locks select a large region.
std::pair<int, int> wall_pixel(const Document& doc) {
    const Geometry& g = *doc.geometry();
    const int up = doc.input().units.up_axis == 'Y' ? 1 : 2;
    std::map<std::uint32_t, int> count;
    std::map<std::uint32_t, std::pair<int, int>> at;
    for (int y = 0; y < g.plane_id.height(); ++y)
        for (int x = 0; x < g.plane_id.width(); ++x) {
            const std::uint32_t id = g.plane_id.at(x, y);
            if (id != 0 && std::abs(g.normal.at(x, y)[up]) < 0.2f) {
                ++count[id];
                at.emplace(id, std::pair{x, y});
            }
        }
    std::uint32_t best = 0;
    for (const auto& [id, n] : count)
        if (best == 0 || n > count[best])
            best = id;
    if (best == 0) {
        ADD_FAILURE() << "the sample has no wall";
        return {0, 0};
    }
    return at[best];
}

/// Where to apply `preset` so that its locks select something: the sky for a background lock,
/// a wall for a lock on material, plane or orientation, else the middle of the picture.
std::pair<int, int> pixel_for(const ToolPreset& preset, const Document& doc) {
    const paint::LockSpec& l = preset.paint.locks;
    if (l.background)
        return sky_pixel(doc);
    if (l.material || l.plane || l.orientation || l.colour || l.depth_range)
        return wall_pixel(doc);
    return {doc.canvas().width() / 2, doc.canvas().height() / 2};
}

} // namespace

TEST(DefaultPalette, ReadsWithoutWarnings) {
    const PaletteRead read = read_palette(kDefaultPalette);
    EXPECT_TRUE(read.warnings.empty()) << read.warnings.front();
    EXPECT_EQ(read.palette.name, "Default");
}

TEST(DefaultPalette, HasAtLeast24NamedAndExplainedPresets) {
    const Palette palette = read_palette(kDefaultPalette).palette;
    EXPECT_GE(palette.presets.size(), 24u);
    std::set<std::string> names;
    for (const ToolPreset& p : palette.presets) {
        EXPECT_FALSE(p.name.empty());
        EXPECT_FALSE(p.help.empty()) << p.name << " has no help";
        EXPECT_TRUE(names.insert(p.name).second) << "two presets are named " << p.name;
    }
}

TEST(DefaultPalette, CoversTheSeedPapersTechniques) {
    const Palette palette = read_palette(kDefaultPalette).palette;
    std::set<std::string> used;
    bool grain = false;
    std::set<paint::PaintMode> modes;
    for (const ToolPreset& p : palette.presets) {
        used.insert(p.effect);
        grain = grain || (!p.grain.grain.empty() && p.grain.grain_strength > 0);
        modes.insert(p.paint.mode);
    }
    for (const char* effect :
         {"fog", "texture", "threshold", "marks", "hatching", "light", "glow", "edges", "blur",
          "height_grade", "mist", "stacked_planes", "marble", "wood"})
        EXPECT_TRUE(used.count(effect)) << "no preset uses " << effect;
    EXPECT_TRUE(grain) << "no preset catches a paper grain";
    EXPECT_TRUE(modes.count(paint::PaintMode::Erase)) << "no preset lifts paint";
}

TEST(DefaultPalette, EveryPresetPaintsWhereItsLocksAllowAndUndoesExactly) {
    const Palette palette = read_palette(kDefaultPalette).palette;
    auto doc = test::sample_document("city", 160, 100);
    for (const ToolPreset& preset : palette.presets) {
        SCOPED_TRACE(preset.name);
        // Erasing and restoring only show on paint: lay a wash first.
        const bool lifts = preset.paint.mode == paint::PaintMode::Erase ||
                           preset.paint.mode == paint::PaintMode::Restore;
        if (lifts)
            doc->apply(test::effect_fill("colour", {}, {0.6f, 0.2f, 0.1f}));
        const Plane<Rgba> before = doc->canvas();
        const auto [x, y] = pixel_for(preset, *doc);
        ASSERT_NO_THROW(doc->apply(preset_fill(preset, float(x) + 0.5f, float(y) + 0.5f)));
        bool changed = false;
        for (int py = 0; py < before.height() && !changed; ++py)
            for (int px = 0; px < before.width() && !changed; ++px)
                changed = !(doc->canvas().at(px, py) == before.at(px, py));
        EXPECT_TRUE(changed) << "applied at " << x << "," << y << " it changed nothing";
        ASSERT_TRUE(doc->undo());
        bool restored = true;
        for (int py = 0; py < before.height() && restored; ++py)
            for (int px = 0; px < before.width() && restored; ++px)
                restored = doc->canvas().at(px, py) == before.at(px, py);
        EXPECT_TRUE(restored) << "undo did not restore the canvas exactly";
        if (lifts) {
            ASSERT_TRUE(doc->undo());
        }
    }
}
