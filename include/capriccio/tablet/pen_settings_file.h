#pragma once
/// The user's tablet settings (pressure curve, side buttons, aspect) as a small JSON file:
///   {"capriccio_tablet": 1, "pressure_curve": [[0, 0], [0.5, 0.3], [1, 1]],
///    "barrel1": "right", "barrel2": "middle", "keep_aspect": true}
/// Missing keys keep their defaults; anything malformed is an error naming the key, so that the
/// app can say what is wrong and go on with the defaults.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "capriccio/tablet/pen_mapping.h"

namespace capriccio::tablet {

inline constexpr int kPenSettingsVersion = 1;
/// Most points a pressure curve may have (the editor refuses more).
inline constexpr std::size_t kMaxCurvePoints = 64;
/// Larger files are refused unread: settings are a few hundred bytes.
inline constexpr std::uintmax_t kMaxPenSettingsBytes = 64 * 1024;

/// Why `curve` cannot be a pressure curve (fewer than 2 or more than kMaxCurvePoints points, a
/// coordinate outside 0..1 or not finite, x not increasing from point to point), or nullopt.
std::optional<std::string> pressure_curve_problem(const paint::Curve& curve);

/// "left", "right", "middle"; nullopt for another name.
std::optional<PointerButton> pointer_button_from_name(std::string_view name) noexcept;
const char* pointer_button_name(PointerButton button) noexcept;

/// The settings as the file holds them (pretty-printed JSON).
std::string pen_settings_json(const PenMappingSettings& settings);
/// Parses a settings file's text; `source` names it in messages. Throws FormatError.
PenMappingSettings parse_pen_settings(std::string_view text, const std::string& source);

/// Reads `path`: nullopt when there is no such file (the defaults then apply). Throws FileError
/// (unreadable, too large) or FormatError (malformed).
std::optional<PenMappingSettings> read_pen_settings(const std::filesystem::path& path);
/// Writes `path` (creating its folder) through a temporary file renamed over it, so that a
/// crash never leaves half a file. Throws ParameterError for an invalid curve, FileError.
void write_pen_settings(const std::filesystem::path& path, const PenMappingSettings& settings);

/// Where an app user's tablet settings live: $XDG_CONFIG_HOME/capriccio/tablet.json, else
/// $HOME/.config/capriccio/tablet.json; empty when neither variable is set.
std::filesystem::path default_pen_settings_path();

} // namespace capriccio::tablet
