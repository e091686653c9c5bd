#include "json_codec.h"

#include "capriccio/core/error.h"
#include "capriccio/effects/effect.h"

#include <cmath>

#include <fmt/format.h>

namespace capriccio::json_codec {
namespace {

const char* kind_of(const nlohmann::json& j) {
    return j.type_name();
}

/// Parameters are stored as JSON of their natural type: numbers, booleans, strings, [r, g, b]
/// colours and [x, y, z] points.
effects::ParamValue value_from_json(const Reader& r, const effects::ParamSpec& spec,
                                    const nlohmann::json& j, const std::string& where) {
    using effects::ParamType;
    auto triple = [&](const char* what) {
        if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() ||
            !j[2].is_number())
            r.fail(where, fmt::format("expected {} as [a, b, c], got {}", what, j.dump()));
        return glm::dvec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
    };
    switch (spec.type) {
    case ParamType::Number:
    case ParamType::Integer:
        if (!j.is_number())
            r.fail(where, fmt::format("expected a number, got {}", kind_of(j)));
        return j.get<double>();
    case ParamType::Toggle:
        if (!j.is_boolean())
            r.fail(where, fmt::format("expected true or false, got {}", kind_of(j)));
        return j.get<bool>();
    case ParamType::Choice:
    case ParamType::Texture:
        if (!j.is_string())
            r.fail(where, fmt::format("expected a string, got {}", kind_of(j)));
        return j.get<std::string>();
    case ParamType::Colour: {
        const glm::dvec3 c = triple("a colour");
        return Rgb{float(c.x), float(c.y), float(c.z)};
    }
    case ParamType::Point:
        return triple("a point");
    }
    return 0.0;
}

} // namespace

void Reader::fail(const std::string& where, const std::string& message) const {
    throw FormatError(file, where.empty() ? message : where + ": " + message);
}

void Reader::warn(const std::string& where, const std::string& message) const {
    if (warnings)
        warnings->push_back(fmt::format("{}: {}: {}", file, where, message));
}

void Reader::warn_unknown(const nlohmann::json& object, const std::string& where,
                          std::initializer_list<const char*> known) const {
    for (auto it = object.begin(); it != object.end(); ++it) {
        bool found = false;
        for (const char* k : known)
            found = found || it.key() == k;
        if (!found)
            warn(path(where, it.key()), "unknown key (from a newer version?), ignored");
    }
}

double Reader::number(const nlohmann::json& object, const char* key, const std::string& where,
                      double fallback, double min, double max) const {
    auto it = object.find(key);
    if (it == object.end())
        return fallback;
    if (!it->is_number())
        fail(path(where, key), fmt::format("expected a number, got {}", kind_of(*it)));
    const double v = it->get<double>();
    if (!std::isfinite(v) || v < min || v > max)
        fail(path(where, key), fmt::format("{} is outside [{}, {}]", v, min, max));
    return v;
}

bool Reader::flag(const nlohmann::json& object, const char* key, const std::string& where,
                  bool fallback) const {
    auto it = object.find(key);
    if (it == object.end())
        return fallback;
    if (!it->is_boolean())
        fail(path(where, key), fmt::format("expected true or false, got {}", kind_of(*it)));
    return it->get<bool>();
}

std::string Reader::text(const nlohmann::json& object, const char* key, const std::string& where,
                         const std::string& fallback) const {
    auto it = object.find(key);
    if (it == object.end())
        return fallback;
    if (!it->is_string())
        fail(path(where, key), fmt::format("expected a string, got {}", kind_of(*it)));
    return it->get<std::string>();
}

const nlohmann::json& Reader::object(const nlohmann::json& parent, const char* key,
                                     const std::string& where) const {
    static const nlohmann::json empty = nlohmann::json::object();
    auto it = parent.find(key);
    if (it == parent.end())
        return empty;
    if (!it->is_object())
        fail(path(where, key), fmt::format("expected an object, got {}", kind_of(*it)));
    return *it;
}

std::string path(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
}
std::string path(const std::string& where, std::size_t index) {
    return fmt::format("{}[{}]", where, index);
}

nlohmann::json rgb_to_json(const Rgb& c) {
    return {c.r, c.g, c.b};
}

Rgb rgb_from_json(const Reader& r, const nlohmann::json& j, const std::string& where) {
    if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() ||
        !j[2].is_number())
        r.fail(where, fmt::format("expected a colour [r, g, b], got {}", j.dump()));
    const Rgb c{j[0].get<float>(), j[1].get<float>(), j[2].get<float>()};
    if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b) || c.r < 0 || c.g < 0 ||
        c.b < 0)
        r.fail(where, "a colour's channels must be finite and not negative");
    return c;
}

namespace {

nlohmann::json curve_to_json(const paint::Curve& c) {
    nlohmann::json j = nlohmann::json::array();
    for (const paint::CurvePoint& p : c.points)
        j.push_back({p.x, p.y});
    return j;
}

paint::Curve curve_from_json(const Reader& r, const nlohmann::json& j, const std::string& where,
                             const paint::Curve& fallback) {
    if (j.is_null())
        return fallback;
    if (!j.is_array() || j.size() > 64)
        r.fail(where, "expected a curve: up to 64 points [x, y]");
    paint::Curve c;
    for (std::size_t i = 0; i < j.size(); ++i) {
        const nlohmann::json& p = j[i];
        if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
            r.fail(path(where, i), "expected a point [x, y]");
        const paint::CurvePoint point{p[0].get<float>(), p[1].get<float>()};
        if (!std::isfinite(point.x) || !std::isfinite(point.y) ||
            (!c.points.empty() && point.x < c.points.back().x))
            r.fail(path(where, i), "curve points must be finite and sorted by x");
        c.points.push_back(point);
    }
    return c;
}

} // namespace

nlohmann::json brush_to_json(const paint::Brush& b) {
    return {{"space", b.space == paint::BrushSpace::Paper ? "paper" : "perspective"},
            {"radius", b.radius},
            {"hardness", b.hardness},
            {"opacity", b.opacity},
            {"flow", b.flow},
            {"spacing", b.spacing},
            {"jitter", b.jitter},
            {"pressure_to_size", curve_to_json(b.pressure_to_size)},
            {"pressure_to_opacity", curve_to_json(b.pressure_to_opacity)}};
}

paint::Brush brush_from_json(const Reader& r, const nlohmann::json& j, const std::string& where) {
    r.warn_unknown(j, where,
                   {"space", "radius", "hardness", "opacity", "flow", "spacing", "jitter",
                    "pressure_to_size", "pressure_to_opacity"});
    paint::Brush b;
    const std::string space = r.text(j, "space", where, "paper");
    if (space != "paper" && space != "perspective")
        r.fail(path(where, "space"),
               "expected \"paper\" or \"perspective\", got \"" + space + "\"");
    b.space = space == "paper" ? paint::BrushSpace::Paper : paint::BrushSpace::Perspective;
    b.radius = float(r.number(j, "radius", where, b.radius, 1e-4, 1e4));
    b.hardness = float(r.number(j, "hardness", where, b.hardness, 0, 1));
    b.opacity = float(r.number(j, "opacity", where, b.opacity, 0, 1));
    b.flow = float(r.number(j, "flow", where, b.flow, 0, 1));
    b.spacing = float(r.number(j, "spacing", where, b.spacing, 0.01, 10));
    b.jitter = float(r.number(j, "jitter", where, b.jitter, 0, 10));
    b.pressure_to_size = curve_from_json(r, j.value("pressure_to_size", nlohmann::json()),
                                         path(where, "pressure_to_size"), b.pressure_to_size);
    b.pressure_to_opacity =
        curve_from_json(r, j.value("pressure_to_opacity", nlohmann::json()),
                        path(where, "pressure_to_opacity"), b.pressure_to_opacity);
    return b;
}

nlohmann::json locks_to_json(const paint::LockSpec& l) {
    return {{"material", l.material},
            {"plane", l.plane},
            {"orientation", l.orientation},
            {"colour", l.colour},
            {"depth_range", l.depth_range},
            {"background", l.background},
            {"automatic", l.automatic},
            {"accumulation", l.accumulation},
            {"colour_tolerance", l.colour_tolerance},
            {"depth_below", l.depth_below},
            {"depth_above", l.depth_above},
            {"orientation_tolerance_deg", l.orientation_tolerance_deg}};
}

paint::LockSpec locks_from_json(const Reader& r, const nlohmann::json& j,
                                const std::string& where) {
    r.warn_unknown(j, where,
                   {"material", "plane", "orientation", "colour", "depth_range", "background",
                    "automatic", "accumulation", "colour_tolerance", "depth_below", "depth_above",
                    "orientation_tolerance_deg"});
    paint::LockSpec l;
    l.material = r.flag(j, "material", where, false);
    l.plane = r.flag(j, "plane", where, false);
    l.orientation = r.flag(j, "orientation", where, false);
    l.colour = r.flag(j, "colour", where, false);
    l.depth_range = r.flag(j, "depth_range", where, false);
    l.background = r.flag(j, "background", where, false);
    l.automatic = r.flag(j, "automatic", where, false);
    l.accumulation = r.flag(j, "accumulation", where, false);
    l.colour_tolerance = float(r.number(j, "colour_tolerance", where, l.colour_tolerance, 0, 10));
    l.depth_below = float(r.number(j, "depth_below", where, l.depth_below, 0, 1e9));
    l.depth_above = float(r.number(j, "depth_above", where, l.depth_above, 0, 1e9));
    l.orientation_tolerance_deg =
        float(r.number(j, "orientation_tolerance_deg", where, l.orientation_tolerance_deg, 0, 180));
    return l;
}

paint::PaintMode mode_from_json(const Reader& r, const nlohmann::json& j,
                                const std::string& where) {
    if (!j.is_string())
        r.fail(where, "expected a paint mode name");
    const auto mode = paint::parse_paint_mode(j.get<std::string>());
    if (!mode)
        r.fail(where, "unknown paint mode \"" + j.get<std::string>() + "\"");
    return *mode;
}

nlohmann::json grain_to_json(const ColourSpec& c) {
    return {{"texture", c.grain},
            {"strength", c.grain_strength},
            {"scale", c.grain_scale},
            {"contrast", c.grain_contrast}};
}

void grain_from_json(const Reader& r, const nlohmann::json& j, const std::string& where,
                     ColourSpec& out) {
    r.warn_unknown(j, where, {"texture", "strength", "scale", "contrast"});
    out.grain = r.text(j, "texture", where, "");
    out.grain_strength = float(r.number(j, "strength", where, 0, 0, 1));
    out.grain_scale = float(r.number(j, "scale", where, 1, 1e-3, 1e4));
    out.grain_contrast = float(r.number(j, "contrast", where, 4, 1e-3, 1e3));
}

nlohmann::json params_to_json(const effects::EffectParams& params) {
    nlohmann::json j = nlohmann::json::object();
    struct Visitor {
        nlohmann::json operator()(double v) const { return v; }
        nlohmann::json operator()(bool v) const { return v; }
        nlohmann::json operator()(const Rgb& c) const { return rgb_to_json(c); }
        nlohmann::json operator()(const glm::dvec3& p) const { return {p.x, p.y, p.z}; }
        nlohmann::json operator()(const std::string& s) const { return s; }
    };
    for (const auto& [key, value] : params.values())
        j[key] = std::visit(Visitor{}, value);
    return j;
}

effects::EffectParams params_from_json(const Reader& r, const std::string& effect,
                                       const nlohmann::json& j, const std::string& where) {
    const effects::EffectInfo* info = effects::find_effect(effect);
    if (!info)
        r.fail(where, "no effect named \"" + effect + "\"");
    if (!j.is_object())
        r.fail(where, "expected the parameters as an object");
    effects::EffectParams params;
    for (auto it = j.begin(); it != j.end(); ++it) {
        const effects::ParamSpec* spec = nullptr;
        for (const effects::ParamSpec& s : info->params)
            spec = s.key == it.key() ? &s : spec;
        if (!spec) {
            r.warn(path(where, it.key()),
                   "the effect " + effect + " has no such parameter (a newer version?), ignored");
            continue;
        }
        params.set(spec->key, value_from_json(r, *spec, *it, path(where, it.key())));
    }
    try {
        (void)effects::resolve_params(effect, info->params, params);
    } catch (const ParameterError& e) {
        r.fail(where, e.what());
    }
    return params;
}

nlohmann::json parse_json(const std::string& text, const std::string& source,
                          const std::string& part) {
    const std::string what = part.empty() ? "not valid JSON" : part + " is not valid JSON";
    try {
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        throw FormatError(source, fmt::format("{} (byte {})", what, e.byte));
    } catch (const nlohmann::json::exception& e) { // a number beyond a double (out_of_range 406)
        throw FormatError(source, fmt::format("{} ({})", what, e.what()));
    }
}

} // namespace capriccio::json_codec
