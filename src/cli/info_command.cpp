// `capriccio info FILE [--pixel X,Y] [--json]`: what a file holds, as text or one JSON object
// (keys documented in docs/cli.md).
#include "capriccio/core/error.h"
#include "capriccio/geometry/geometry.h"
#include "commands.h"

#include <cmath>
#include <fmt/format.h>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

namespace capriccio::cli {
namespace {

using nlohmann::json;

json vec_json(glm::dvec3 v) {
    return json::array({v.x, v.y, v.z});
}

json id_counts(const Plane<std::uint32_t>& ids, const IdTable& table) {
    std::map<std::uint32_t, std::size_t> counts;
    for (std::uint32_t id : ids.pixels())
        ++counts[id];
    json a = json::array();
    for (std::uint32_t id = 1; id <= table.size(); ++id) {
        json j = {{"id", id}, {"name", table.entry(id).name}, {"pixels", counts[id]}};
        if (const auto& c = table.entry(id).display_colour)
            j["colour"] = {c->r, c->g, c->b};
        a.push_back(j);
    }
    return a;
}

json camera_json(const Camera& c, const LoadReport& r) {
    if (!r.has_camera)
        return nullptr;
    const bool persp = c.kind() == ProjectionKind::Perspective;
    const auto& k = c.intrinsics();
    json j = {{"source", r.camera_source},
              {"projection", persp ? "perspective" : "orthographic"},
              {"fx", k.fx},
              {"fy", k.fy},
              {"cx", k.cx},
              {"cy", k.cy},
              {"eye", vec_json(c.eye())},
              {"view_direction", vec_json(c.ray_direction({k.cx, k.cy}))}};
    if (persp) {
        j["fov_y_deg"] = c.fov_y_deg();
        j["fov_x_deg"] = 2.0 * std::atan(0.5 * c.width() / k.fx) * 180.0 / M_PI;
    } else {
        j["view_width"] = c.width() / k.fx;
    }
    json m = json::array();
    for (int i = 0; i < 16; ++i)
        m.push_back(c.world_to_camera()[i / 4][i % 4]);
    j["world_to_camera"] = m;
    return j;
}

json depth_json(const EPix& e, const LoadReport& r) {
    if (!r.has_depth)
        return nullptr;
    double lo = INFINITY, hi = -INFINITY;
    std::size_t surface = 0;
    for (float d : e.depth.pixels())
        if (std::isfinite(d)) {
            lo = std::min(lo, double(d));
            hi = std::max(hi, double(d));
            ++surface;
        }
    json j = {{"surface_pixels", surface}, {"background_pixels", e.depth.size() - surface}};
    j["min"] = surface ? json(lo) : json(nullptr);
    j["max"] = surface ? json(hi) : json(nullptr);
    return j;
}

json pixel_json(const EPix& e, int x, int y) {
    if (!e.depth.contains(x, y))
        throw ParameterError(
            fmt::format("--pixel {},{} is outside the {}x{} image", x, y, e.width(), e.height()));
    const Rgba c = e.colour.at(x, y);
    json j = {{"x", x}, {"y", y}, {"colour", {c.r, c.g, c.b, c.a}}};
    const std::uint32_t m = e.material.at(x, y);
    j["material"] = {{"id", m}, {"name", e.materials.name_or_placeholder(m)}};
    if (e.object) {
        const std::uint32_t o = e.object->at(x, y);
        j["object"] = {{"id", o}, {"name", e.objects.name_or_placeholder(o)}};
    }
    if (!e.has_surface(x, y)) {
        j["depth"] = nullptr;
        j["camera_position"] = nullptr;
        j["world_position"] = nullptr;
        j["normal"] = nullptr;
        return j;
    }
    const double d = e.depth.at(x, y);
    j["depth"] = d;
    j["camera_position"] = vec_json(e.camera.camera_point({x + 0.5, y + 0.5}, d));
    j["world_position"] = vec_json(e.camera.pixel_centre_world(x, y, d));
    const Geometry g = derive_geometry(e);
    const glm::dvec3 n(g.normal.at(x, y));
    j["normal"] = n == glm::dvec3(0.0) ? json(nullptr) : vec_json(n);
    j["normal_source"] = g.normal_check.imported ? "file" : "depth";
    const std::uint32_t plane = g.plane_id.at(x, y);
    j["plane_id"] = plane;
    j["plane"] = plane == 0 ? json(nullptr)
                            : json{{"normal", vec_json(g.planes[plane].normal)},
                                   {"distance", g.planes[plane].distance},
                                   {"pixels", g.planes[plane].pixels}};
    j["orientation_id"] = g.orientation_at(x, y);
    j["curvature"] = g.curvature.at(x, y);
    j["edges"] = {{"silhouette", g.silhouette.at(x, y) / 255.0},
                  {"crease", g.crease.at(x, y) / 255.0},
                  {"material", g.material_edge.at(x, y) / 255.0}};
    return j;
}

json info_json(const std::string& file, const LoadResult& r, const std::vector<int>& pixel) {
    const EPix& e = r.epix;
    json j = {{"file", file},
              {"format", r.report.format},
              {"width", e.width()},
              {"height", e.height()},
              {"channels", r.report.channels},
              {"camera", camera_json(e.camera, r.report)},
              {"depth", depth_json(e, r.report)},
              {"units",
               {{"metres_per_unit", e.units.metres_per_unit},
                {"up_axis", std::string(1, e.units.up_axis)}}},
              {"materials", id_counts(e.material, e.materials)},
              {"objects", e.object ? id_counts(*e.object, e.objects) : json::array()},
              {"normals", e.normal.has_value()},
              {"material_coverage_ranks", e.material_coverage ? e.material_coverage->ranks() : 0},
              {"object_coverage_ranks", e.object_coverage ? e.object_coverage->ranks() : 0},
              {"source", e.source},
              {"warnings", r.report.warnings}};
    if (!pixel.empty())
        j["pixel"] = pixel_json(e, pixel[0], pixel[1]);
    return j;
}

std::string fmt_vec(const json& v) {
    if (v.is_null())
        return "-";
    return fmt::format("({:.4f}, {:.4f}, {:.4f})", v[0].get<double>(), v[1].get<double>(),
                       v[2].get<double>());
}

void print_text(const json& j) {
    fmt::print("{}: {} {}x{}\n", j["file"].get<std::string>(), j["format"].get<std::string>(),
               j["width"].get<int>(), j["height"].get<int>());
    std::string channels;
    for (const auto& c : j["channels"])
        channels += (channels.empty() ? "" : ", ") + c.get<std::string>();
    fmt::print("  channels: {}\n", channels);
    const json& cam = j["camera"];
    if (cam.is_null()) {
        fmt::print("  camera: none in the file\n");
    } else if (cam["projection"] == "perspective") {
        fmt::print("  camera: perspective, {:.3f} x {:.3f} deg field of view, eye {} ({})\n",
                   cam["fov_x_deg"].get<double>(), cam["fov_y_deg"].get<double>(),
                   fmt_vec(cam["eye"]), cam["source"].get<std::string>());
    } else {
        fmt::print("  camera: orthographic, {:.3f} units across, centre {} ({})\n",
                   cam["view_width"].get<double>(), fmt_vec(cam["eye"]),
                   cam["source"].get<std::string>());
    }
    const json& d = j["depth"];
    if (d.is_null())
        fmt::print("  depth: none in the file\n");
    else if (d["min"].is_null())
        fmt::print("  depth: no surface pixels\n");
    else
        fmt::print("  depth: {:.4f} to {:.4f}, {} surface and {} background pixels\n",
                   d["min"].get<double>(), d["max"].get<double>(),
                   d["surface_pixels"].get<std::size_t>(),
                   d["background_pixels"].get<std::size_t>());
    for (const char* key : {"materials", "objects"}) {
        if (j[key].empty())
            continue;
        // Text lists the ids that appear, at most 40; --json lists every id of the table.
        std::size_t shown = 0, unseen = 0, more = 0;
        fmt::print("  {} ({} named):\n", key, j[key].size());
        for (const auto& m : j[key]) {
            if (m["pixels"].get<std::size_t>() == 0)
                ++unseen;
            else if (++shown > 40)
                ++more;
            else
                fmt::print("    {:4}  {:<32} {} px\n", m["id"].get<int>(),
                           m["name"].get<std::string>(), m["pixels"].get<std::size_t>());
        }
        if (more > 0)
            fmt::print("    ... {} more\n", more);
        if (unseen > 0)
            fmt::print("    ({} named in the file but in no pixel)\n", unseen);
    }
    if (j["normals"].get<bool>())
        fmt::print("  normals: from the file (world space)\n");
    for (const auto& w : j["warnings"])
        fmt::print("  warning: {}\n", w.get<std::string>());
    if (j.contains("pixel")) {
        const json& p = j["pixel"];
        fmt::print("  pixel {},{}:\n", p["x"].get<int>(), p["y"].get<int>());
        if (p["depth"].is_null())
            fmt::print("    depth: none (background)\n");
        else
            fmt::print("    depth: {:.6f}\n    camera: {}\n    world: {}\n    normal: {} ({})\n"
                       "    plane: {}\n    orientation: {}\n    curvature: {:.4f} per unit\n",
                       p["depth"].get<double>(), fmt_vec(p["camera_position"]),
                       fmt_vec(p["world_position"]), fmt_vec(p["normal"]),
                       p["normal_source"].get<std::string>(),
                       p["plane_id"].get<std::uint32_t>() == 0
                           ? std::string("none (curved)")
                           : fmt::format("{} ({} px)", p["plane_id"].get<std::uint32_t>(),
                                         p["plane"]["pixels"].get<std::size_t>()),
                       p["orientation_id"].get<int>(), p["curvature"].get<double>());
        fmt::print("    material: {} ({})\n", p["material"]["name"].get<std::string>(),
                   p["material"]["id"].get<int>());
        if (p.contains("object"))
            fmt::print("    object: {} ({})\n", p["object"]["name"].get<std::string>(),
                       p["object"]["id"].get<int>());
    }
}

} // namespace

void add_info_command(CLI::App& app) {
    struct Args {
        std::string file;
        std::vector<int> pixel;
        bool json = false;
        LoadFlags load;
    };
    auto args = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand("info", "Describe a file: size, channels, camera, depth, "
                                             "materials; or one pixel with --pixel");
    c->add_option("file", args->file, "EPix, EXR, or colour image (with --depth)")->required();
    c->add_option("--pixel", args->pixel, "X,Y of a pixel to describe")
        ->delimiter(',')
        ->expected(2);
    c->add_flag("--json", args->json, "Print one JSON object");
    args->load.add_to(*c);
    c->callback([args] {
        LoadOptions options = args->load.finish();
        options.strict = false; // describe what is there, even without depth or camera
        const LoadResult r = load(args->file, options);
        const json j = info_json(args->file, r, args->pixel);
        if (args->json)
            fmt::print("{}\n", j.dump(2));
        else
            print_text(j);
    });
}

} // namespace capriccio::cli
