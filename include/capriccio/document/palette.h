#pragma once
/// Brush palettes: named sets of presets, each a complete tool setting (effect and parameters,
/// brush, locks, paint mode, colour). Human-readable JSON files (docs/palette-format.md) that
/// are saved, loaded, shared and merged.
#include <filesystem>
#include <string>
#include <vector>

#include "capriccio/core/colour.h"
#include "capriccio/document/operation.h"
#include "capriccio/effects/parameter.h"
#include "capriccio/paint/brush.h"
#include "capriccio/paint/canvas_surface.h"

namespace capriccio {

/// One complete tool setting.
struct ToolPreset {
    std::string name;
    std::string help; ///< what it is for, one line
    std::string effect = "colour";
    effects::EffectParams params; ///< only what differs from the effect's defaults
    Rgb colour{1, 1, 1};          ///< the current colour, scene-linear
    /// The paper grain the paint catches (ColourSpec's grain fields; kind and colour unused).
    ColourSpec grain;
    paint::Brush brush;
    paint::PaintSettings paint; ///< mode and locks
    bool operator==(const ToolPreset&) const = default;
};

struct Palette {
    std::string name;
    std::vector<ToolPreset> presets;
    bool operator==(const Palette&) const = default;
};

/// A palette read from a file, with what was skipped (keys from a newer version, presets of
/// effects this version does not have).
struct PaletteRead {
    Palette palette;
    std::vector<std::string> warnings;
};

/// The palette file format's version; files of a higher major version are refused.
inline constexpr int kPaletteVersion = 1;

/// Reads a palette. Throws FileError when it cannot be read, FormatError (one line naming the
/// place, e.g. "presets[3].brush.radius: 0 is outside [0.0001, 10000]") when it is broken.
PaletteRead read_palette(const std::filesystem::path& path);
/// Parses palette JSON text; `source` names it in messages.
PaletteRead parse_palette(const std::string& text, const std::string& source);
/// The palette as JSON text.
std::string palette_json(const Palette& palette);
/// Writes the palette through a temporary file renamed into place.
void save_palette(const Palette& palette, const std::filesystem::path& path);

/// `base` with the presets of `other` added; a preset whose name is taken gets " (2)", " (3)"...
/// unless it is identical to the one there, which is then not added twice.
Palette merge_palettes(const Palette& base, const Palette& other);

/// The fill operation that applies `preset` at image pixel (x, y).
Operation preset_fill(const ToolPreset& preset, float x, float y, std::uint64_t seed = 1);

} // namespace capriccio
