#pragma once
/// Effect parameters: declared once per effect (key, label, range, UI range, unit, default,
/// help); the declaration drives the UI, palettes, recipes, the command line and the docs.
#include <map>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <glm/vec3.hpp>

#include "capriccio/core/colour.h"

namespace capriccio::effects {

enum class ParamType {
    Number,  ///< a real in [min, max]
    Integer, ///< a whole number in [min, max]
    Toggle,  ///< on or off
    Choice,  ///< one of `choices`, by name
    Colour,  ///< a scene-linear RGB colour
    Point,   ///< a world point, usually picked in the picture (scene units)
    Texture, ///< a texture: a built-in name or an image file's path
};

/// A parameter's value. Number and Integer hold double; Toggle bool; Choice and Texture string.
using ParamValue = std::variant<double, bool, Rgb, glm::dvec3, std::string>;

/// The declaration of one parameter.
struct ParamSpec {
    std::string key;   ///< identifier in recipes and on the command line: "density"
    std::string label; ///< UI label: "Density"
    ParamType type = ParamType::Number;
    double min = 0, max = 1;       ///< accepted range (Number, Integer)
    double ui_min = 0, ui_max = 1; ///< slider range, inside [min, max]
    std::string unit;              ///< "m", "px", "deg", "" ...
    ParamValue default_value = 0.0;
    std::string help;
    std::vector<std::string> choices; ///< Choice only
    bool logarithmic = false;         ///< the slider moves on a log scale
};

/// Parameter values by key. Effects receive them resolved: every key present, every value
/// checked.
class EffectParams {
public:
    EffectParams() = default;
    EffectParams(std::initializer_list<std::pair<const std::string, ParamValue>> values)
        : m_values(values) {}

    void set(const std::string& key, ParamValue value) { m_values[key] = std::move(value); }
    bool has(std::string_view key) const { return m_values.find(key) != m_values.end(); }
    const std::map<std::string, ParamValue, std::less<>>& values() const noexcept {
        return m_values;
    }

    /// Typed access; throws ParameterError when the key is missing or has another type.
    double number(std::string_view key) const;
    int integer(std::string_view key) const;
    bool toggle(std::string_view key) const;
    Rgb colour(std::string_view key) const;
    glm::dvec3 point(std::string_view key) const;
    const std::string& text(std::string_view key) const;

    bool operator==(const EffectParams&) const = default;

private:
    const ParamValue& get(std::string_view key) const;
    std::map<std::string, ParamValue, std::less<>> m_values;
};

/// `given` completed with the defaults of `specs` and checked against them: an unknown key, a
/// value of the wrong type, a number out of range or an unknown choice throws ParameterError
/// naming `effect` and the key.
EffectParams resolve_params(std::string_view effect, const std::vector<ParamSpec>& specs,
                            const EffectParams& given);

/// Parses a value written as text for `spec`: "0.5", "on"/"off", a choice's name,
/// "r,g,b" (linear) or "#rrggbb" (sRGB), "x,y,z", a texture name. Throws ParameterError.
ParamValue parse_param_value(const ParamSpec& spec, std::string_view text);
/// The value written as parse_param_value reads it.
std::string format_param_value(const ParamValue& value);

std::string_view param_type_name(ParamType type) noexcept;

} // namespace capriccio::effects
