#include "operation_json.h"

#include "capriccio/core/error.h"
#include "capriccio/core/picture_digest.h"

#include <cmath>
#include <cstring>

#include <fmt/format.h>

namespace capriccio::operation_json {
namespace {

using json_codec::path;

const char* kind_name(OperationKind k) {
    switch (k) {
    case OperationKind::Stroke:
        return "stroke";
    case OperationKind::Fill:
        return "fill";
    case OperationKind::Checkpoint:
        return "checkpoint";
    case OperationKind::ReleaseAccumulation:
        return "release";
    case OperationKind::PlaceCutout:
        return "place_cutout";
    case OperationKind::DepthStroke:
        return "depth_stroke";
    }
    return "?";
}

const char* colour_kind_name(ColourKind k) {
    switch (k) {
    case ColourKind::Flat:
        return "flat";
    case ColourKind::PickUp:
        return "pick_up";
    case ColourKind::Checkpoint:
        return "checkpoint";
    case ColourKind::Effect:
        return "effect";
    }
    return "?";
}

/// The names of an enum's values in the files, in the enum's order.
/// The largest |x| or |y| of a recorded pixel: 300 times the largest image side.
constexpr double kMaxPixelCoordinate = 1e7;
constexpr const char* kStances[] = {"upright", "flat", "wall"};
constexpr const char* kCutoutColours[] = {"own", "tinted", "transparent"};
constexpr const char* kDepthModes[] = {"extend_plane", "new_plane", "background"};
constexpr const char* kExposed[] = {"keep", "background"};

template <typename Enum, std::size_t N>
Enum enum_from_json(const json_codec::Reader& r, const nlohmann::json& j, const char* key,
                    const std::string& where, const char* const (&names)[N], Enum fallback) {
    const std::string v = r.text(j, key, where, names[int(fallback)]);
    for (std::size_t i = 0; i < N; ++i)
        if (v == names[i])
            return Enum(i);
    std::string known;
    for (std::size_t i = 0; i < N; ++i)
        known += (i ? ", " : "") + std::string(names[i]);
    r.fail(path(where, key), fmt::format("unknown value \"{}\" (expected {})", v, known));
}

nlohmann::json optional_point(const std::optional<glm::dvec3>& p) {
    return p ? nlohmann::json{p->x, p->y, p->z} : nlohmann::json();
}

std::optional<glm::dvec3> point_from_json(const json_codec::Reader& r, const nlohmann::json& j,
                                          const std::string& where) {
    if (j.is_null())
        return std::nullopt;
    if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() ||
        !j[2].is_number())
        r.fail(where, "expected a world point [x, y, z] or null");
    const glm::dvec3 p(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        r.fail(where, "a world point must be finite");
    return p;
}

/// A finite pixel [x, y] at `key` of `j` (which must hold it).
glm::dvec2 pixel_from_json(const json_codec::Reader& r, const nlohmann::json& j, const char* key,
                           const std::string& where, const char* what) {
    const auto at = j.find(key);
    if (at == j.end() || !at->is_array() || at->size() != 2 || !(*at)[0].is_number() ||
        !(*at)[1].is_number())
        r.fail(path(where, key), fmt::format("expected {} [x, y]", what));
    const glm::dvec2 p((*at)[0].get<double>(), (*at)[1].get<double>());
    if (!(std::abs(p.x) <= kMaxPixelCoordinate) || !(std::abs(p.y) <= kMaxPixelCoordinate))
        r.fail(path(where, key), fmt::format("{} must be finite and within ±1e7", what));
    return p;
}

nlohmann::json samples_to_json(const std::vector<paint::StrokeSample>& samples) {
    nlohmann::json out = nlohmann::json::array();
    for (const paint::StrokeSample& p : samples)
        out.push_back({p.x, p.y, p.pressure, p.tilt_x, p.tilt_y, p.time, p.buttons});
    return out;
}

nlohmann::json points_to_json(const std::vector<std::optional<glm::dvec3>>& points,
                              std::size_t count) {
    nlohmann::json out = nlohmann::json::array();
    for (std::size_t i = 0; i < count; ++i)
        out.push_back(optional_point(i < points.size() ? points[i] : std::nullopt));
    return out;
}

/// One optional world point per element of `count` at `key` (or none at all).
std::vector<std::optional<glm::dvec3>> points_from_json(const json_codec::Reader& r,
                                                        const nlohmann::json& j, const char* key,
                                                        const std::string& where,
                                                        std::size_t count) {
    const nlohmann::json points = j.value(key, nlohmann::json::array());
    if (!points.is_array() || (!points.empty() && points.size() != count))
        r.fail(path(where, key), "expected one world point (or null) for each pixel");
    std::vector<std::optional<glm::dvec3>> out;
    for (std::size_t i = 0; i < points.size(); ++i)
        out.push_back(point_from_json(r, points[i], path(path(where, key), i)));
    if (points.empty())
        out.assign(count, std::nullopt);
    return out;
}

std::vector<paint::StrokeSample>
samples_from_json(const json_codec::Reader& r, const nlohmann::json& j, const std::string& where) {
    const auto samples = j.find("samples");
    if (samples == j.end() || !samples->is_array())
        r.fail(path(where, "samples"), "expected the stroke's samples");
    std::vector<paint::StrokeSample> out;
    for (std::size_t i = 0; i < samples->size(); ++i) {
        const nlohmann::json& p = (*samples)[i];
        const std::string sw = path(path(where, "samples"), i);
        if (!p.is_array() || p.size() < 2 || p.size() > 7)
            r.fail(sw, "expected [x, y, pressure, tilt_x, tilt_y, time, buttons]");
        double v[6] = {0, 0, 1, 0, 0, 0};
        for (std::size_t k = 0; k < std::min<std::size_t>(p.size(), 6); ++k) {
            if (!p[k].is_number() || !std::isfinite(p[k].get<double>()))
                r.fail(sw, "sample values must be finite numbers");
            v[k] = p[k].get<double>();
        }
        if (v[2] < 0 || v[2] > 1)
            r.fail(sw, "pressure must be in [0, 1]");
        // Far beyond any image, and small enough that every pixel computed from it fits an int.
        if (std::abs(v[0]) > kMaxPixelCoordinate || std::abs(v[1]) > kMaxPixelCoordinate)
            r.fail(sw, "x and y must be within ±1e7 pixels");
        paint::StrokeSample sample{.x = float(v[0]),
                                   .y = float(v[1]),
                                   .pressure = float(v[2]),
                                   .tilt_x = float(v[3]),
                                   .tilt_y = float(v[4]),
                                   .time = v[5]};
        if (p.size() == 7) {
            if (!p[6].is_number_unsigned())
                r.fail(sw, "buttons must be a whole number");
            sample.buttons = p[6].get<std::uint32_t>();
        }
        out.push_back(sample);
    }
    return out;
}

nlohmann::json cutout_to_json(const RecipeStep& s, const CutoutCodec& cutouts) {
    const Operation& op = s.op;
    const model::CutoutPlacement& p = op.placement;
    nlohmann::json cutout = cutouts.write(op.cutout);
    cutout["name"] = op.cutout.name;
    cutout["height_m"] = op.cutout.height_m;
    cutout["origin"] = {op.cutout.origin.x, op.cutout.origin.y};
    cutout["digest"] = fmt::format("{:016x}", picture_digest(op.cutout.image));
    nlohmann::json j{
        {"op", kind_name(op.kind)},
        {"seed", op.seed},
        {"cutout", std::move(cutout)},
        {"at", {p.x, p.y}},
        {"world", optional_point(s.fill_world)},
        {"stance", kStances[int(p.stance)]},
        {"colour", kCutoutColours[int(p.colour)]},
        {"tint", json_codec::rgb_to_json({op.colour.flat.r, op.colour.flat.g, op.colour.flat.b})},
        {"scale", p.scale},
        {"rotation_deg", p.rotation_deg},
        {"slide_m", p.slide_m},
        {"lift_m", p.lift_m},
        {"shadow_light", optional_point(p.shadow_light)},
        {"shadow_strength", p.shadow_strength}};
    return j;
}

RecipeStep cutout_from_json(const json_codec::Reader& r, const nlohmann::json& j,
                            const std::string& where, const CutoutCodec& cutouts) {
    r.warn_unknown(j, where,
                   {"op", "seed", "cutout", "at", "world", "stance", "colour", "tint", "scale",
                    "rotation_deg", "slide_m", "lift_m", "shadow_light", "shadow_strength"});
    RecipeStep s;
    Operation& op = s.op;
    op.kind = OperationKind::PlaceCutout;
    const std::string cw = path(where, "cutout");
    const nlohmann::json& c = r.object(j, "cutout", where);
    if (c.empty())
        r.fail(cw, "a place_cutout step needs its cut-out");
    op.cutout = cutouts.read(r, c, cw);
    op.cutout.name = r.text(c, "name", cw, op.cutout.name);
    op.cutout.height_m = r.number(c, "height_m", cw, op.cutout.height_m, 1e-9, 1e9);
    if (c.contains("origin")) {
        const glm::dvec2 o = pixel_from_json(r, c, "origin", cw, "the origin");
        op.cutout.origin = o;
    }
    if (auto d = c.find("digest"); d != c.end()) {
        const std::string want = d->is_string() ? d->get<std::string>() : "";
        const std::string have = fmt::format("{:016x}", picture_digest(op.cutout.image));
        if (want != have)
            r.fail(path(cw, "digest"),
                   fmt::format("the cut-out picture \"{}\" is not the one recorded (it has "
                               "changed since)",
                               op.cutout.source));
    }
    model::CutoutPlacement& p = op.placement;
    const glm::dvec2 at = pixel_from_json(r, j, "at", where, "the pixel clicked");
    p.x = float(at.x);
    p.y = float(at.y);
    s.fill_world = point_from_json(r, j.value("world", nlohmann::json()), path(where, "world"));
    p.stance = enum_from_json(r, j, "stance", where, kStances, model::CutoutStance::Upright);
    p.colour = enum_from_json(r, j, "colour", where, kCutoutColours, model::CutoutColour::Own);
    if (j.contains("tint")) {
        const Rgb t = json_codec::rgb_from_json(r, j["tint"], path(where, "tint"));
        op.colour.flat = {t.r, t.g, t.b, 1};
    }
    p.scale = r.number(j, "scale", where, 1, 1e-9, 1e9);
    p.rotation_deg = r.number(j, "rotation_deg", where, 0, -1e6, 1e6);
    p.slide_m = r.number(j, "slide_m", where, 0, -1e9, 1e9);
    p.lift_m = r.number(j, "lift_m", where, 0, -1e9, 1e9);
    p.shadow_light =
        point_from_json(r, j.value("shadow_light", nlohmann::json()), path(where, "shadow_light"));
    p.shadow_strength = float(r.number(j, "shadow_strength", where, 0.6, 0, 1));
    return s;
}

nlohmann::json depth_stroke_to_json(const RecipeStep& s) {
    const Operation& op = s.op;
    const model::DepthStrokeSpec& d = op.depth_stroke;
    nlohmann::json points = nlohmann::json::array();
    for (const glm::dvec2& p : d.plane_points)
        points.push_back({p.x, p.y});
    return {{"op", kind_name(op.kind)},
            {"seed", op.seed},
            {"mode", kDepthModes[int(d.mode)]},
            {"radius", d.radius},
            {"plane_points", std::move(points)},
            {"plane_world", points_to_json(s.plane_world, d.plane_points.size())},
            {"material", d.material},
            {"exposed", kExposed[int(d.exposed)]},
            {"samples", samples_to_json(op.samples)},
            {"world", points_to_json(s.sample_world, op.samples.size())}};
}

RecipeStep depth_stroke_from_json(const json_codec::Reader& r, const nlohmann::json& j,
                                  const std::string& where) {
    r.warn_unknown(j, where,
                   {"op", "seed", "mode", "radius", "plane_points", "plane_world", "material",
                    "exposed", "samples", "world"});
    RecipeStep s;
    Operation& op = s.op;
    op.kind = OperationKind::DepthStroke;
    model::DepthStrokeSpec& d = op.depth_stroke;
    d.mode = enum_from_json(r, j, "mode", where, kDepthModes, model::DepthBrushMode::ExtendPlane);
    d.radius = float(r.number(j, "radius", where, 8, 1e-6, 1e6));
    d.material = r.text(j, "material", where, "");
    d.exposed = enum_from_json(r, j, "exposed", where, kExposed, model::ExposedColour::Keep);
    const nlohmann::json points = j.value("plane_points", nlohmann::json::array());
    if (!points.is_array() || points.size() > 3)
        r.fail(path(where, "plane_points"), "expected up to three pixels [x, y]");
    for (std::size_t i = 0; i < points.size(); ++i) {
        const nlohmann::json one{{"p", points[i]}};
        d.plane_points.push_back(
            pixel_from_json(r, one, "p", path(path(where, "plane_points"), i), "a pixel"));
    }
    s.plane_world = points_from_json(r, j, "plane_world", where, d.plane_points.size());
    op.samples = samples_from_json(r, j, where);
    s.sample_world = points_from_json(r, j, "world", where, op.samples.size());
    return s;
}

} // namespace

nlohmann::json step_to_json(const RecipeStep& s, const CutoutCodec& cutouts) {
    const Operation& op = s.op;
    if (op.kind == OperationKind::PlaceCutout)
        return cutout_to_json(s, cutouts);
    if (op.kind == OperationKind::DepthStroke)
        return depth_stroke_to_json(s);
    nlohmann::json j{{"op", kind_name(op.kind)}, {"seed", op.seed}};
    if (op.kind == OperationKind::Checkpoint) {
        j["name"] = op.name;
        return j;
    }
    if (op.kind == OperationKind::ReleaseAccumulation)
        return j;
    j["mode"] = std::string(paint::paint_mode_name(op.paint.mode));
    j["locks"] = json_codec::locks_to_json(op.paint.locks);
    nlohmann::json colour{{"kind", colour_kind_name(op.colour.kind)},
                          {"flat", {op.colour.flat.r, op.colour.flat.g, op.colour.flat.b}},
                          {"strength", op.colour.flat.a}};
    if (op.colour.kind == ColourKind::Checkpoint)
        colour["checkpoint"] = op.colour.checkpoint;
    if (op.colour.kind == ColourKind::Effect) {
        colour["effect"] = op.colour.effect;
        colour["params"] = json_codec::params_to_json(op.colour.params);
    }
    if (!op.colour.grain.empty())
        colour["grain"] = json_codec::grain_to_json(op.colour);
    j["colour"] = std::move(colour);
    if (op.kind == OperationKind::Fill) {
        j["at"] = {op.fill_x, op.fill_y};
        j["opacity"] = op.fill_opacity;
        j["world"] = optional_point(s.fill_world);
        j["material"] = s.fill_material;
        return j;
    }
    j["brush"] = json_codec::brush_to_json(op.brush);
    j["samples"] = samples_to_json(op.samples);
    j["world"] = points_to_json(s.sample_world, op.samples.size());
    return j;
}

RecipeStep step_from_json(const json_codec::Reader& r, const nlohmann::json& j,
                          const std::string& where, const CutoutCodec& cutouts) {
    if (!j.is_object())
        r.fail(where, "expected an object");
    const std::string kind = r.text(j, "op", where, "");
    std::uint64_t seed = 0;
    if (auto it = j.find("seed"); it != j.end()) {
        if (!it->is_number_unsigned())
            r.fail(path(where, "seed"), "expected a whole number");
        seed = it->get<std::uint64_t>();
    }
    RecipeStep s;
    if (kind == "place_cutout") {
        s = cutout_from_json(r, j, where, cutouts);
        s.op.seed = seed;
        return s;
    }
    if (kind == "depth_stroke") {
        s = depth_stroke_from_json(r, j, where);
        s.op.seed = seed;
        return s;
    }
    Operation& op = s.op;
    op.seed = seed;
    if (kind == "checkpoint") {
        r.warn_unknown(j, where, {"op", "seed", "name"});
        op.kind = OperationKind::Checkpoint;
        op.name = r.text(j, "name", where, "");
        if (op.name.empty())
            r.fail(path(where, "name"), "a checkpoint needs a name");
        return s;
    }
    if (kind == "release") {
        r.warn_unknown(j, where, {"op", "seed"});
        op.kind = OperationKind::ReleaseAccumulation;
        return s;
    }
    if (kind != "stroke" && kind != "fill")
        r.fail(path(where, "op"), "expected stroke, fill, checkpoint, release, place_cutout or "
                                  "depth_stroke, got \"" +
                                      kind + "\"");
    op.kind = kind == "stroke" ? OperationKind::Stroke : OperationKind::Fill;
    r.warn_unknown(j, where,
                   {"op", "seed", "mode", "locks", "colour", "brush", "samples", "world", "at",
                    "opacity", "material"});
    if (j.contains("mode"))
        op.paint.mode = json_codec::mode_from_json(r, j["mode"], path(where, "mode"));
    op.paint.locks =
        json_codec::locks_from_json(r, r.object(j, "locks", where), path(where, "locks"));
    const nlohmann::json& c = r.object(j, "colour", where);
    const std::string cw = path(where, "colour");
    r.warn_unknown(c, cw, {"kind", "flat", "strength", "checkpoint", "effect", "params", "grain"});
    const std::string ck = r.text(c, "kind", cw, "flat");
    if (ck == "flat")
        op.colour.kind = ColourKind::Flat;
    else if (ck == "pick_up")
        op.colour.kind = ColourKind::PickUp;
    else if (ck == "checkpoint")
        op.colour.kind = ColourKind::Checkpoint;
    else if (ck == "effect")
        op.colour.kind = ColourKind::Effect;
    else
        r.fail(path(cw, "kind"), "unknown colour kind \"" + ck + "\"");
    if (c.contains("flat")) {
        const Rgb f = json_codec::rgb_from_json(r, c["flat"], path(cw, "flat"));
        op.colour.flat = {f.r, f.g, f.b, 1};
    }
    op.colour.flat.a = float(r.number(c, "strength", cw, 1, 0, 1));
    op.colour.checkpoint = r.text(c, "checkpoint", cw, "");
    if (op.colour.kind == ColourKind::Effect) {
        op.colour.effect = r.text(c, "effect", cw, "");
        op.colour.params = json_codec::params_from_json(
            r, op.colour.effect, r.object(c, "params", cw), path(cw, "params"));
    }
    if (c.contains("grain"))
        json_codec::grain_from_json(r, r.object(c, "grain", cw), path(cw, "grain"), op.colour);
    if (op.kind == OperationKind::Fill) {
        const glm::dvec2 at = pixel_from_json(r, j, "at", where, "the fill's pixel");
        op.fill_x = float(at.x);
        op.fill_y = float(at.y);
        op.fill_opacity = float(r.number(j, "opacity", where, 1, 0, 1));
        s.fill_world = point_from_json(r, j.value("world", nlohmann::json()), path(where, "world"));
        s.fill_material = r.text(j, "material", where, "");
        return s;
    }
    op.brush = json_codec::brush_from_json(r, r.object(j, "brush", where), path(where, "brush"));
    op.samples = samples_from_json(r, j, where);
    s.sample_world = points_from_json(r, j, "world", where, op.samples.size());
    return s;
}

} // namespace capriccio::operation_json
