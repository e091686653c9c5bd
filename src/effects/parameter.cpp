#include "capriccio/effects/parameter.h"

#include "capriccio/core/error.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include <fmt/format.h>

namespace capriccio::effects {
namespace {

template <class T>
const T& as(const ParamValue& value, std::string_view key, const char* type) {
    if (const T* v = std::get_if<T>(&value))
        return *v;
    throw ParameterError(fmt::format("parameter '{}' is not {}", key, type));
}

/// The variant alternative each type stores.
bool holds_type_of(const ParamValue& value, ParamType type) {
    switch (type) {
    case ParamType::Number:
    case ParamType::Integer:
        return std::holds_alternative<double>(value);
    case ParamType::Toggle:
        return std::holds_alternative<bool>(value);
    case ParamType::Colour:
        return std::holds_alternative<Rgb>(value);
    case ParamType::Point:
        return std::holds_alternative<glm::dvec3>(value);
    case ParamType::Choice:
    case ParamType::Texture:
        return std::holds_alternative<std::string>(value);
    }
    return false;
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
        s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t'))
        s.remove_suffix(1);
    return s;
}

double parse_number(std::string_view key, std::string_view text) {
    text = trim(text);
    double v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
        throw ParameterError(fmt::format("parameter '{}': '{}' is not a number", key, text));
    return v;
}

std::vector<double> parse_numbers(std::string_view key, std::string_view text, std::size_t n) {
    std::vector<double> out;
    while (true) {
        const std::size_t comma = text.find(',');
        out.push_back(parse_number(key, text.substr(0, comma)));
        if (comma == std::string_view::npos)
            break;
        text.remove_prefix(comma + 1);
    }
    if (out.size() != n)
        throw ParameterError(
            fmt::format("parameter '{}': expected {} comma-separated numbers", key, n));
    return out;
}

Rgb parse_colour(std::string_view key, std::string_view text) {
    text = trim(text);
    if (!text.empty() && text.front() == '#') {
        unsigned value = 0;
        const auto [end, ec] =
            std::from_chars(text.data() + 1, text.data() + text.size(), value, 16);
        if (text.size() != 7 || ec != std::errc() || end != text.data() + text.size())
            throw ParameterError(fmt::format("parameter '{}': '{}' is not #rrggbb", key, text));
        auto channel = [&](int shift) {
            return srgb_to_linear(float((value >> shift) & 0xffu) / 255.0f);
        };
        return {channel(16), channel(8), channel(0)};
    }
    const std::vector<double> v = parse_numbers(key, text, 3);
    return {float(v[0]), float(v[1]), float(v[2])};
}

} // namespace

const ParamValue& EffectParams::get(std::string_view key) const {
    auto it = m_values.find(key);
    if (it == m_values.end())
        throw ParameterError(fmt::format("parameter '{}' is missing", key));
    return it->second;
}

double EffectParams::number(std::string_view key) const {
    return as<double>(get(key), key, "a number");
}
int EffectParams::integer(std::string_view key) const {
    return int(std::lround(as<double>(get(key), key, "a number")));
}
bool EffectParams::toggle(std::string_view key) const {
    return as<bool>(get(key), key, "on or off");
}
Rgb EffectParams::colour(std::string_view key) const {
    return as<Rgb>(get(key), key, "a colour");
}
glm::dvec3 EffectParams::point(std::string_view key) const {
    return as<glm::dvec3>(get(key), key, "a point");
}
const std::string& EffectParams::text(std::string_view key) const {
    return as<std::string>(get(key), key, "text");
}

EffectParams resolve_params(std::string_view effect, const std::vector<ParamSpec>& specs,
                            const EffectParams& given) {
    for (const auto& [key, value] : given.values())
        if (std::none_of(specs.begin(), specs.end(),
                         // An init-capture: clang before 16 cannot capture a binding.
                         [&name = key](const ParamSpec& s) { return s.key == name; }))
            throw ParameterError(fmt::format("{}: no parameter '{}'", effect, key));
    EffectParams out;
    for (const ParamSpec& spec : specs) {
        ParamValue value =
            given.has(spec.key) ? given.values().find(spec.key)->second : spec.default_value;
        if (!holds_type_of(value, spec.type))
            throw ParameterError(fmt::format("{}: parameter '{}' must be {}", effect, spec.key,
                                             param_type_name(spec.type)));
        if (spec.type == ParamType::Number || spec.type == ParamType::Integer) {
            const double v = std::get<double>(value);
            if (!std::isfinite(v) || v < spec.min || v > spec.max)
                throw ParameterError(fmt::format("{}: parameter '{}' must be in [{}, {}], got {}",
                                                 effect, spec.key, spec.min, spec.max, v));
            if (spec.type == ParamType::Integer)
                value = std::round(v);
        }
        if (spec.type == ParamType::Choice) {
            const std::string& v = std::get<std::string>(value);
            if (std::find(spec.choices.begin(), spec.choices.end(), v) == spec.choices.end())
                throw ParameterError(fmt::format("{}: parameter '{}' must be one of {}, got '{}'",
                                                 effect, spec.key, fmt::join(spec.choices, ", "),
                                                 v));
        }
        if (spec.type == ParamType::Colour) {
            const Rgb c = std::get<Rgb>(value);
            if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b))
                throw ParameterError(
                    fmt::format("{}: parameter '{}' is not a finite colour", effect, spec.key));
        }
        if (spec.type == ParamType::Point) {
            const glm::dvec3 p = std::get<glm::dvec3>(value);
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                throw ParameterError(
                    fmt::format("{}: parameter '{}' is not a finite point", effect, spec.key));
        }
        out.set(spec.key, std::move(value));
    }
    return out;
}

ParamValue parse_param_value(const ParamSpec& spec, std::string_view text) {
    switch (spec.type) {
    case ParamType::Number:
    case ParamType::Integer:
        return parse_number(spec.key, text);
    case ParamType::Toggle: {
        const std::string_view t = trim(text);
        if (t == "on" || t == "true" || t == "1" || t == "yes")
            return true;
        if (t == "off" || t == "false" || t == "0" || t == "no")
            return false;
        throw ParameterError(fmt::format("parameter '{}': '{}' is not on or off", spec.key, t));
    }
    case ParamType::Colour:
        return parse_colour(spec.key, text);
    case ParamType::Point: {
        const std::vector<double> v = parse_numbers(spec.key, text, 3);
        return glm::dvec3(v[0], v[1], v[2]);
    }
    case ParamType::Choice:
    case ParamType::Texture:
        return std::string(trim(text));
    }
    return 0.0;
}

std::string format_param_value(const ParamValue& value) {
    struct Visitor {
        std::string operator()(double v) const { return fmt::format("{}", v); }
        std::string operator()(bool v) const { return v ? "on" : "off"; }
        std::string operator()(const Rgb& c) const {
            return fmt::format("{},{},{}", c.r, c.g, c.b);
        }
        std::string operator()(const glm::dvec3& p) const {
            return fmt::format("{},{},{}", p.x, p.y, p.z);
        }
        std::string operator()(const std::string& s) const { return s; }
    };
    return std::visit(Visitor{}, value);
}

std::string_view param_type_name(ParamType type) noexcept {
    switch (type) {
    case ParamType::Number:
        return "number";
    case ParamType::Integer:
        return "integer";
    case ParamType::Toggle:
        return "toggle";
    case ParamType::Choice:
        return "choice";
    case ParamType::Colour:
        return "colour";
    case ParamType::Point:
        return "point";
    case ParamType::Texture:
        return "texture";
    }
    return "?";
}

} // namespace capriccio::effects
