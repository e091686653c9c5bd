#include "capriccio/document/recipe.h"

#include "capriccio/core/error.h"
#include "capriccio/io/file_io.h"
#include "capriccio/model/cutout_art.h"
#include "json_codec.h"
#include "operation_json.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

#include <fmt/format.h>

namespace capriccio {
namespace {

using json_codec::path;

constexpr int kRecipeVersion = 1;
constexpr std::uintmax_t kMaxRecipeBytes = std::uintmax_t(512) << 20;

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

constexpr const char* kArtSource = "capriccio cutouts: "; // cutout_art.cpp's provenance

/// A shipped cut-out's name: letters, digits, '-' and '_' only (it becomes a file name).
bool plain_name(const std::string& name) {
    if (name.empty())
        return false;
    for (char ch : name)
        if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_')
            return false;
    return true;
}

std::filesystem::path absolute_normal(const std::filesystem::path& p) {
    std::error_code ec;
    std::filesystem::path a = std::filesystem::weakly_canonical(std::filesystem::absolute(p), ec);
    return ec ? std::filesystem::absolute(p).lexically_normal() : a;
}

/// Recipes refer to cut-out pictures by file (or by name for the shipped and drawn ones).
operation_json::CutoutCodec file_cutouts(const std::filesystem::path& folder) {
    operation_json::CutoutCodec codec;
    codec.write = [folder](const model::Cutout& c) -> nlohmann::json {
        if (c.source.rfind(kArtSource, 0) == 0)
            return {{"art", c.source.substr(std::strlen(kArtSource))},
                    {"height_px", c.image.height()}};
        const std::filesystem::path file(c.source);
        std::error_code ec;
        if (c.source.empty() || !std::filesystem::is_regular_file(file, ec))
            throw ParameterError(fmt::format(
                "a recipe refers to cut-outs by their file, and cut-out '{}' was not read from "
                "one (source \"{}\")",
                c.name, c.source));
        const std::filesystem::path abs = absolute_normal(file);
        const std::filesystem::path shipped = absolute_normal(shipped_cutouts_folder());
        if (abs.parent_path() == shipped && abs.extension() == ".png" &&
            plain_name(abs.stem().string()))
            return {{"sample", abs.stem().string()}};
        if (folder.empty())
            return {{"file", file.generic_string()}};
        return {{"file", abs.lexically_relative(absolute_normal(folder)).generic_string()}};
    };
    codec.read = [folder](const json_codec::Reader& r, const nlohmann::json& j,
                          const std::string& where) {
        const double height = r.number(j, "height_m", where, 1, 1e-9, 1e9);
        try {
            if (j.contains("art")) {
                const double px = r.number(j, "height_px", where, 512, 16, 4096);
                return model::make_cutout_art(r.text(j, "art", where, ""), int(px));
            }
            std::filesystem::path file;
            if (j.contains("sample")) {
                const std::string name = r.text(j, "sample", where, "");
                if (!plain_name(name))
                    r.fail(json_codec::path(where, "sample"),
                           "a shipped cut-out is named by letters, digits, - and _ only");
                file = shipped_cutouts_folder() / (name + ".png");
            } else if (j.contains("file")) {
                file = std::filesystem::path(r.text(j, "file", where, ""));
                if (file.empty())
                    r.fail(json_codec::path(where, "file"), "the cut-out's file is empty");
                if (file.is_relative() && !folder.empty())
                    file = (folder / file).lexically_normal();
            } else {
                r.fail(where, "expected the cut-out's \"file\", \"sample\" or \"art\"");
            }
            return model::load_cutout(file, "", height);
        } catch (const FormatError&) {
            throw;
        } catch (const Error& e) { // a missing or unreadable picture: say where it is asked for
            r.fail(where, e.what());
        }
    };
    return codec;
}
} // namespace

void record_step(Recipe& recipe, const Document& d, const Operation& op) {
    recipe.width = d.canvas().width();
    recipe.height = d.canvas().height();
    RecipeStep s{.op = op};
    if (op.kind == OperationKind::Stroke || op.kind == OperationKind::DepthStroke)
        for (const paint::StrokeSample& p : op.samples)
            s.sample_world.push_back(world_at(d, p.x, p.y));
    if (op.kind == OperationKind::DepthStroke)
        for (const glm::dvec2& p : op.depth_stroke.plane_points)
            s.plane_world.push_back(world_at(d, float(p.x), float(p.y)));
    if (op.kind == OperationKind::PlaceCutout)
        s.fill_world = world_at(d, op.placement.x, op.placement.y);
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
        // A pixel by its world point where the anchor asks for it and it is seen, else scaled.
        auto place = [&](glm::dvec2 pixel, const std::optional<glm::dvec3>& world) {
            std::optional<glm::dvec2> placed;
            if (anchor == RecipeAnchor::World && world)
                placed = visible_pixel(target, *world);
            return placed ? *placed : glm::dvec2(pixel.x * sx, pixel.y * sy);
        };
        auto world_of = [](const std::vector<std::optional<glm::dvec3>>& points, std::size_t i) {
            return i < points.size() ? points[i] : std::nullopt;
        };
        if (op.kind == OperationKind::Stroke || op.kind == OperationKind::DepthStroke)
            for (std::size_t i = 0; i < op.samples.size(); ++i) {
                paint::StrokeSample& p = op.samples[i];
                const glm::dvec2 placed = place({p.x, p.y}, world_of(s.sample_world, i));
                p.x = float(placed.x);
                p.y = float(placed.y);
            }
        if (op.kind == OperationKind::DepthStroke)
            for (std::size_t i = 0; i < op.depth_stroke.plane_points.size(); ++i)
                op.depth_stroke.plane_points[i] =
                    place(op.depth_stroke.plane_points[i], world_of(s.plane_world, i));
        if (op.kind == OperationKind::PlaceCutout) {
            const glm::dvec2 placed = place({op.placement.x, op.placement.y}, s.fill_world);
            op.placement.x = float(placed.x);
            op.placement.y = float(placed.y);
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
    // Each step is placed on the document as the steps before it left it: a fill locked to a
    // cut-out's material finds the cut-out an earlier step placed.
    Recipe one{.width = recipe.width, .height = recipe.height, .steps = {RecipeStep{}}};
    for (std::size_t i = 0; i < recipe.steps.size(); ++i) {
        one.steps[0] = recipe.steps[i];
        target.apply(place_recipe(one, target, anchor).front());
        if (progress)
            progress(i + 1, recipe.steps.size());
    }
}

std::filesystem::path shipped_cutouts_folder() {
    if (const char* dir = std::getenv("CAPRICCIO_DATA_DIR"); dir && *dir)
        return std::filesystem::path(dir) / "samples" / "cutouts";
    return std::filesystem::path(CAPRICCIO_DATA_DIR) / "samples" / "cutouts";
}

std::string recipe_json(const Recipe& recipe, const std::filesystem::path& folder) {
    const operation_json::CutoutCodec cutouts = file_cutouts(folder);
    nlohmann::json steps = nlohmann::json::array();
    for (const RecipeStep& s : recipe.steps)
        steps.push_back(operation_json::step_to_json(s, cutouts));
    const nlohmann::json j{{"capriccio_recipe", kRecipeVersion},
                           {"size", {recipe.width, recipe.height}},
                           {"steps", std::move(steps)}};
    return j.dump(1) + "\n";
}

Recipe parse_recipe(const std::string& text, const std::string& source,
                    std::vector<std::string>* warnings, const std::filesystem::path& folder) {
    const json_codec::Reader r{source, warnings};
    const nlohmann::json j = json_codec::parse_json(text, source);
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
    const operation_json::CutoutCodec cutouts = file_cutouts(folder);
    for (std::size_t i = 0; i < steps->size(); ++i)
        recipe.steps.push_back(
            operation_json::step_from_json(r, (*steps)[i], path("steps", i), cutouts));
    return recipe;
}

Recipe read_recipe(const std::filesystem::path& file, std::vector<std::string>* warnings) {
    return parse_recipe(read_text_file(file, kMaxRecipeBytes, "recipe"), file.string(), warnings,
                        file.parent_path().empty() ? std::filesystem::path(".")
                                                   : file.parent_path());
}

void save_recipe(const Recipe& recipe, const std::filesystem::path& file) {
    write_text_file_atomically(file, recipe_json(recipe, file.parent_path().empty()
                                                             ? std::filesystem::path(".")
                                                             : file.parent_path()));
}

} // namespace capriccio
