#pragma once
// JSON for the values that palettes and recipes store: effect parameters, brushes, locks, paint
// modes, colours. Internal to the library (nlohmann stays out of the public headers).
//
// Reading is strict about what it knows and lenient about what it does not: a value of the wrong
// type or out of range throws FormatError naming where it is ("presets[3].brush.radius"); a key
// it does not know (from a newer version) is skipped and reported in `warnings`.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "capriccio/core/colour.h"
#include "capriccio/document/operation.h"
#include "capriccio/effects/parameter.h"
#include "capriccio/paint/brush.h"
#include "capriccio/paint/lock.h"
#include "capriccio/paint/paint_mode.h"

namespace capriccio::json_codec {

/// Where in a file a value is, for messages, and the warnings gathered so far.
/// Parses the JSON of `source` (its part `part`, e.g. "document.json", or the whole file when
/// empty). A syntax error, or a number beyond a double, is a one-line FormatError, never an
/// escaping nlohmann exception.
nlohmann::json parse_json(const std::string& text, const std::string& source,
                          const std::string& part = "");

struct Reader {
    std::string file;
    std::vector<std::string>* warnings = nullptr;

    [[noreturn]] void fail(const std::string& where, const std::string& message) const;
    void warn(const std::string& where, const std::string& message) const;
    /// Warns of every key of `object` not in `known`.
    void warn_unknown(const nlohmann::json& object, const std::string& where,
                      std::initializer_list<const char*> known) const;

    double number(const nlohmann::json& object, const char* key, const std::string& where,
                  double fallback, double min, double max) const;
    bool flag(const nlohmann::json& object, const char* key, const std::string& where,
              bool fallback) const;
    std::string text(const nlohmann::json& object, const char* key, const std::string& where,
                     const std::string& fallback) const;
    const nlohmann::json& object(const nlohmann::json& parent, const char* key,
                                 const std::string& where) const;
};

/// `where.key`, or `key` when `where` is empty.
std::string path(const std::string& where, const std::string& key);
std::string path(const std::string& where, std::size_t index);

nlohmann::json rgb_to_json(const Rgb& c);
Rgb rgb_from_json(const Reader& r, const nlohmann::json& j, const std::string& where);

nlohmann::json brush_to_json(const paint::Brush& b);
paint::Brush brush_from_json(const Reader& r, const nlohmann::json& j, const std::string& where);

nlohmann::json locks_to_json(const paint::LockSpec& l);
paint::LockSpec locks_from_json(const Reader& r, const nlohmann::json& j, const std::string& where);

paint::PaintMode mode_from_json(const Reader& r, const nlohmann::json& j, const std::string& where);

/// The parameters of effect `effect` (which must be in the registry): values by key, typed by
/// the effect's declarations. Unknown keys are warned about and dropped; values are checked as
/// the effect checks them.
/// The grain of a colour (texture, strength, scale, contrast) as an object, and back into `out`.
nlohmann::json grain_to_json(const ColourSpec& colour);
void grain_from_json(const Reader& r, const nlohmann::json& j, const std::string& where,
                     ColourSpec& out);

nlohmann::json params_to_json(const effects::EffectParams& params);
effects::EffectParams params_from_json(const Reader& r, const std::string& effect,
                                       const nlohmann::json& j, const std::string& where);

} // namespace capriccio::json_codec
