#include "capriccio/document/recipe.h"

#include "capriccio/core/error.h"
#include "capriccio/io/file_io.h"
#include "json_codec.h"

#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace capriccio {
namespace {

using json_codec::path;

constexpr int kRecipeVersion = 1;
constexpr std::uintmax_t kMaxRecipeBytes = std::uintmax_t(512) << 20;
/// The largest |x| or |y| of a recorded pixel: 300 times the largest image side.
constexpr double kMaxPixelCoordinate = 1e7;

std::optional<glm::dvec3> world_at(const Document& d, float fx, float fy) {
    const int x = int(std::floor(fx)), y = int(std::floor(fy));
    if (x < 0 || y < 0 || x >= d.depth().width() || y >= d.depth().height())
        return std::nullopt;
    const float depth = d.depth().at(x, y);
    if (!std::isfinite(depth))
        return std::nullopt;
    return d.input().camera.world_point({fx, fy}, depth);
}

std::string material_name_at(const Document& d, float fx, float fy) {
    const int x = int(std::floor(fx)), y = int(std::floor(fy));
    if (x < 0 || y < 0 || x >= d.material().width() || y >= d.material().height())
        return {};
    const std::uint32_t id = d.material().at(x, y);
    return id == 0 || id > d.input().materials.size() ? std::string()
                                                      : d.input().materials.entry(id).name;
}

/// Where a recorded world point shows in `d`: its pixel when it is inside the image and not
/// hidden behind a nearer surface.
std::optional<glm::dvec2> visible_pixel(const Document& d, const glm::dvec3& world) {
    const glm::dvec3 p = d.input().camera.project(world);
    const int x = int(std::floor(p.x)), y = int(std::floor(p.y));
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || x < 0 || y < 0 || x >= d.depth().width() ||
        y >= d.depth().height())
        return std::nullopt;
    const double depth = d.depth().at(x, y);
    const double tolerance = 0.01 * std::abs(p.z) + 1e-3; // hidden when clearly behind
    if (!(p.z > 0) && d.input().camera.kind() == ProjectionKind::Perspective)
        return std::nullopt;
    if (std::isfinite(depth) && p.z > depth + tolerance)
        return std::nullopt;
    return glm::dvec2(p.x, p.y);
}

/// The pixel of material `name` nearest to (x, y), or (x, y) when it already has it or no pixel
/// has it.
glm::dvec2 nearest_of_material(const Document& d, glm::dvec2 at, const std::string& name) {
    const std::uint32_t id = d.input().materials.find(name);
    if (name.empty() || id == 0)
        return at;
    const int ax = int(std::floor(at.x)), ay = int(std::floor(at.y));
    const Plane<std::uint32_t>& m = d.material();
    if (ax >= 0 && ay >= 0 && ax < m.width() && ay < m.height() && m.at(ax, ay) == id)
        return at;
    double best = std::numeric_limits<double>::infinity();
    glm::dvec2 out = at;
    for (int y = 0; y < m.height(); ++y)
        for (int x = 0; x < m.width(); ++x)
            if (m.at(x, y) == id) {
                const double dd =
                    (x + 0.5 - at.x) * (x + 0.5 - at.x) + (y + 0.5 - at.y) * (y + 0.5 - at.y);
                if (dd < best) {
                    best = dd;
                    out = {x + 0.5, y + 0.5};
                }
            }
    return out;
}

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

nlohmann::json optional_point(const std::optional<glm::dvec3>& p) {
    return p ? nlohmann::json{p->x, p->y, p->z} : nlohmann::json();
}

nlohmann::json step_to_json(const RecipeStep& s) {
    const Operation& op = s.op;
    if (op.kind == OperationKind::PlaceCutout || op.kind == OperationKind::DepthStroke)
        throw ParameterError(fmt::format("a recipe cannot hold a {} step yet (cut-outs and "
                                         "z-buffer strokes are kept in documents only)",
                                         kind_name(op.kind)));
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
    nlohmann::json samples = nlohmann::json::array(), world = nlohmann::json::array();
    for (std::size_t i = 0; i < op.samples.size(); ++i) {
        const paint::StrokeSample& p = op.samples[i];
        samples.push_back({p.x, p.y, p.pressure, p.tilt_x, p.tilt_y, p.time, p.buttons});
        world.push_back(
            optional_point(i < s.sample_world.size() ? s.sample_world[i] : std::nullopt));
    }
    j["samples"] = std::move(samples);
    j["world"] = std::move(world);
    return j;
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

RecipeStep step_from_json(const json_codec::Reader& r, const nlohmann::json& j,
                          const std::string& where) {
    if (!j.is_object())
        r.fail(where, "expected an object");
    RecipeStep s;
    Operation& op = s.op;
    const std::string kind = r.text(j, "op", where, "");
    if (auto it = j.find("seed"); it != j.end()) {
        if (!it->is_number_unsigned())
            r.fail(path(where, "seed"), "expected a whole number");
        op.seed = it->get<std::uint64_t>();
    }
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
        r.fail(path(where, "op"),
               "expected stroke, fill, checkpoint or release, got \"" + kind + "\"");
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
        const auto at = j.find("at");
        if (at == j.end() || !at->is_array() || at->size() != 2 || !(*at)[0].is_number() ||
            !(*at)[1].is_number())
            r.fail(path(where, "at"), "expected the fill's pixel [x, y]");
        op.fill_x = (*at)[0].get<float>();
        op.fill_y = (*at)[1].get<float>();
        if (!(std::abs(op.fill_x) <= kMaxPixelCoordinate) ||
            !(std::abs(op.fill_y) <= kMaxPixelCoordinate))
            r.fail(path(where, "at"), "the fill's pixel must be finite and within ±1e7");
        op.fill_opacity = float(r.number(j, "opacity", where, 1, 0, 1));
        s.fill_world = point_from_json(r, j.value("world", nlohmann::json()), path(where, "world"));
        s.fill_material = r.text(j, "material", where, "");
        return s;
    }
    op.brush = json_codec::brush_from_json(r, r.object(j, "brush", where), path(where, "brush"));
    const auto samples = j.find("samples");
    if (samples == j.end() || !samples->is_array())
        r.fail(path(where, "samples"), "expected the stroke's samples");
    const nlohmann::json world = j.value("world", nlohmann::json::array());
    if (!world.is_array() || (!world.empty() && world.size() != samples->size()))
        r.fail(path(where, "world"), "expected one world point (or null) per sample");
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
        op.samples.push_back(sample);
        s.sample_world.push_back(world.empty()
                                     ? std::nullopt
                                     : point_from_json(r, world[i], path(path(where, "world"), i)));
    }
    return s;
}

} // namespace

void record_step(Recipe& recipe, const Document& d, const Operation& op) {
    recipe.width = d.canvas().width();
    recipe.height = d.canvas().height();
    RecipeStep s{.op = op};
    if (op.kind == OperationKind::Stroke)
        for (const paint::StrokeSample& p : op.samples)
            s.sample_world.push_back(world_at(d, p.x, p.y));
    if (op.kind == OperationKind::Fill) {
        s.fill_world = world_at(d, op.fill_x, op.fill_y);
        s.fill_material = material_name_at(d, op.fill_x, op.fill_y);
    }
    recipe.steps.push_back(std::move(s));
}

Recipe record_recipe(const Document& document) {
    Recipe r{.width = document.canvas().width(), .height = document.canvas().height()};
    for (const Operation& op : document.operations())
        record_step(r, document, op);
    return r;
}

std::vector<Operation> place_recipe(const Recipe& recipe, const Document& target,
                                    RecipeAnchor anchor) {
    const double sx = recipe.width > 0 ? double(target.canvas().width()) / recipe.width : 1.0;
    const double sy = recipe.height > 0 ? double(target.canvas().height()) / recipe.height : 1.0;
    std::vector<Operation> ops;
    for (const RecipeStep& s : recipe.steps) {
        Operation op = s.op;
        if (op.kind == OperationKind::Stroke)
            for (std::size_t i = 0; i < op.samples.size(); ++i) {
                paint::StrokeSample& p = op.samples[i];
                std::optional<glm::dvec2> placed;
                if (anchor == RecipeAnchor::World && i < s.sample_world.size() && s.sample_world[i])
                    placed = visible_pixel(target, *s.sample_world[i]);
                if (!placed)
                    placed = glm::dvec2(p.x * sx, p.y * sy);
                p.x = float(placed->x);
                p.y = float(placed->y);
            }
        if (op.kind == OperationKind::Fill) {
            std::optional<glm::dvec2> placed;
            if (anchor == RecipeAnchor::World && s.fill_world)
                placed = visible_pixel(target, *s.fill_world);
            if (!placed)
                placed = glm::dvec2(op.fill_x * sx, op.fill_y * sy);
            placed = nearest_of_material(target, *placed, s.fill_material);
            op.fill_x = float(placed->x);
            op.fill_y = float(placed->y);
        }
        ops.push_back(std::move(op));
    }
    return ops;
}

void apply_recipe(const Recipe& recipe, Document& target, RecipeAnchor anchor,
                  const std::function<void(std::size_t, std::size_t)>& progress) {
    const std::vector<Operation> ops = place_recipe(recipe, target, anchor);
    for (std::size_t i = 0; i < ops.size(); ++i) {
        target.apply(ops[i]);
        if (progress)
            progress(i + 1, ops.size());
    }
}

std::string recipe_json(const Recipe& recipe) {
    nlohmann::json steps = nlohmann::json::array();
    for (const RecipeStep& s : recipe.steps)
        steps.push_back(step_to_json(s));
    const nlohmann::json j{{"capriccio_recipe", kRecipeVersion},
                           {"size", {recipe.width, recipe.height}},
                           {"steps", std::move(steps)}};
    return j.dump(1) + "\n";
}

Recipe parse_recipe(const std::string& text, const std::string& source,
                    std::vector<std::string>* warnings) {
    const json_codec::Reader r{source, warnings};
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        throw FormatError(source, fmt::format("not valid JSON (byte {})", e.byte));
    } catch (const nlohmann::json::exception& e) { // a number beyond a double (out_of_range 406)
        throw FormatError(source, fmt::format("not valid JSON ({})", e.what()));
    }
    if (!j.is_object() || !j.contains("capriccio_recipe"))
        r.fail("", "not a Capriccio recipe (no \"capriccio_recipe\" version)");
    const double version = r.number(j, "capriccio_recipe", "", 1, 1, 1e6);
    if (int(version) > kRecipeVersion)
        r.fail("capriccio_recipe", fmt::format("version {} is newer than this Capriccio reads "
                                               "({})",
                                               version, kRecipeVersion));
    r.warn_unknown(j, "", {"capriccio_recipe", "size", "steps"});
    Recipe recipe;
    if (auto size = j.find("size"); size != j.end()) {
        if (!size->is_array() || size->size() != 2 || !(*size)[0].is_number_unsigned() ||
            !(*size)[1].is_number_unsigned())
            r.fail("size", "expected [width, height]");
        recipe.width = int(std::min<std::uint64_t>((*size)[0].get<std::uint64_t>(), 1u << 20));
        recipe.height = int(std::min<std::uint64_t>((*size)[1].get<std::uint64_t>(), 1u << 20));
    }
    const auto steps = j.find("steps");
    if (steps == j.end() || !steps->is_array())
        r.fail("steps", "expected an array of steps");
    for (std::size_t i = 0; i < steps->size(); ++i)
        recipe.steps.push_back(step_from_json(r, (*steps)[i], path("steps", i)));
    return recipe;
}

Recipe read_recipe(const std::filesystem::path& file, std::vector<std::string>* warnings) {
    return parse_recipe(read_text_file(file, kMaxRecipeBytes, "recipe"), file.string(), warnings);
}

void save_recipe(const Recipe& recipe, const std::filesystem::path& file) {
    write_text_file_atomically(file, recipe_json(recipe));
}

} // namespace capriccio
