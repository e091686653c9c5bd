#include "capriccio/document/palette.h"

#include "capriccio/core/error.h"
#include "capriccio/effects/effect.h"
#include "capriccio/io/file_io.h"
#include "json_codec.h"

#include <fmt/format.h>

namespace capriccio {
namespace {

using json_codec::path;

/// Palettes are small; a bigger file is not one.
constexpr std::uintmax_t kMaxPaletteBytes = 16u << 20;
constexpr std::size_t kMaxPresets = 10000;

nlohmann::json preset_to_json(const ToolPreset& p) {
    nlohmann::json j{{"name", p.name},
                     {"help", p.help},
                     {"effect", p.effect},
                     {"params", json_codec::params_to_json(p.params)},
                     {"colour", json_codec::rgb_to_json(p.colour)},
                     {"mode", std::string(paint::paint_mode_name(p.paint.mode))},
                     {"brush", json_codec::brush_to_json(p.brush)},
                     {"locks", json_codec::locks_to_json(p.paint.locks)}};
    if (!p.grain.grain.empty())
        j["grain"] = json_codec::grain_to_json(p.grain);
    return j;
}

} // namespace

std::string palette_json(const Palette& palette) {
    nlohmann::json presets = nlohmann::json::array();
    for (const ToolPreset& p : palette.presets)
        presets.push_back(preset_to_json(p));
    const nlohmann::json j{{"capriccio_palette", kPaletteVersion},
                           {"name", palette.name},
                           {"presets", std::move(presets)}};
    return j.dump(2) + "\n";
}

PaletteRead parse_palette(const std::string& text, const std::string& source) {
    PaletteRead out;
    const json_codec::Reader r{source, &out.warnings};
    const nlohmann::json j = json_codec::parse_json(text, source);
    if (!j.is_object() || !j.contains("capriccio_palette"))
        r.fail("", "not a Capriccio palette (no \"capriccio_palette\" version)");
    const double version = r.number(j, "capriccio_palette", "", 1, 1, 1e6);
    if (int(version) > kPaletteVersion)
        r.fail("capriccio_palette",
               fmt::format("version {} is newer than this Capriccio reads ({})", version,
                           kPaletteVersion));
    r.warn_unknown(j, "", {"capriccio_palette", "name", "presets"});
    out.palette.name = r.text(j, "name", "", "");
    const auto presets = j.find("presets");
    if (presets == j.end() || !presets->is_array())
        r.fail("presets", "expected an array of presets");
    if (presets->size() > kMaxPresets)
        r.fail("presets", fmt::format("more than {} presets", kMaxPresets));
    for (std::size_t i = 0; i < presets->size(); ++i) {
        const nlohmann::json& pj = (*presets)[i];
        const std::string where = path("presets", i);
        if (!pj.is_object())
            r.fail(where, "expected an object");
        r.warn_unknown(
            pj, where,
            {"name", "help", "effect", "params", "colour", "mode", "brush", "locks", "grain"});
        ToolPreset p;
        p.name = r.text(pj, "name", where, "");
        if (p.name.empty())
            r.fail(path(where, "name"), "a preset needs a name");
        p.help = r.text(pj, "help", where, "");
        p.effect = r.text(pj, "effect", where, "colour");
        if (!effects::find_effect(p.effect)) {
            r.warn(where, "effect \"" + p.effect +
                              "\" is unknown here (a newer version?); the "
                              "preset \"" +
                              p.name + "\" is skipped");
            continue;
        }
        p.params = json_codec::params_from_json(r, p.effect, r.object(pj, "params", where),
                                                path(where, "params"));
        if (pj.contains("colour"))
            p.colour = json_codec::rgb_from_json(r, pj["colour"], path(where, "colour"));
        if (pj.contains("mode"))
            p.paint.mode = json_codec::mode_from_json(r, pj["mode"], path(where, "mode"));
        p.brush =
            json_codec::brush_from_json(r, r.object(pj, "brush", where), path(where, "brush"));
        p.paint.locks =
            json_codec::locks_from_json(r, r.object(pj, "locks", where), path(where, "locks"));
        if (pj.contains("grain"))
            json_codec::grain_from_json(r, r.object(pj, "grain", where), path(where, "grain"),
                                        p.grain);
        out.palette.presets.push_back(std::move(p));
    }
    return out;
}

PaletteRead read_palette(const std::filesystem::path& file) {
    return parse_palette(read_text_file(file, kMaxPaletteBytes, "palette"), file.string());
}

void save_palette(const Palette& palette, const std::filesystem::path& file) {
    write_text_file_atomically(file, palette_json(palette));
}

Palette merge_palettes(const Palette& base, const Palette& other) {
    Palette out = base;
    for (const ToolPreset& p : other.presets) {
        auto named = [&](const std::string& name) -> const ToolPreset* {
            for (const ToolPreset& q : out.presets)
                if (q.name == name)
                    return &q;
            return nullptr;
        };
        const ToolPreset* same = named(p.name);
        if (same && *same == p)
            continue;
        ToolPreset added = p;
        for (int n = 2; named(added.name); ++n)
            added.name = fmt::format("{} ({})", p.name, n);
        out.presets.push_back(std::move(added));
    }
    return out;
}

Operation preset_fill(const ToolPreset& preset, float x, float y, std::uint64_t seed) {
    Operation op;
    op.kind = OperationKind::Fill;
    op.paint = preset.paint;
    op.colour.kind = ColourKind::Effect;
    op.colour.effect = preset.effect;
    op.colour.params = preset.params;
    op.colour.grain = preset.grain.grain;
    op.colour.grain_strength = preset.grain.grain_strength;
    op.colour.grain_scale = preset.grain.grain_scale;
    op.colour.grain_contrast = preset.grain.grain_contrast;
    op.colour.flat = {preset.colour.r, preset.colour.g, preset.colour.b, 1};
    op.fill_x = x;
    op.fill_y = y;
    op.fill_opacity = preset.brush.opacity;
    op.seed = seed;
    return op;
}

} // namespace capriccio
