// Blender's multilayer EXR (Cycles or EEVEE, 3.x to 5.x) with the camera sidecar its exporter
// writes. See docs/epix-format.md, "Importing Blender files".
#include "capriccio/core/error.h"
#include "io/exr_import.h"
#include "io/import_support.h"

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

namespace capriccio::io {
namespace {

using nlohmann::json;

/// The view layer prefix ("ViewLayer") of a Blender file, or "" when it is not one.
std::string blender_layer(const ExrReader& exr) {
    for (const char* pass : {".Combined.R", ".Depth.Z"})
        for (const ExrChannel& c : exr.channels()) {
            const std::string suffix = pass;
            if (c.name.size() > suffix.size() &&
                c.name.compare(c.name.size() - suffix.size(), suffix.size(), suffix) == 0) {
                const std::string layer = c.name.substr(0, c.name.size() - suffix.size());
                if (layer.find('.') == std::string::npos)
                    return layer;
            }
        }
    return {};
}

/// The channel `<layer>.<pass>.<component>`, trying each spelling of the pass (4.x/5.x renames).
std::optional<ExrChannel> pass_channel(const ExrReader& exr, const std::string& layer,
                                       std::initializer_list<const char*> passes,
                                       const char* component) {
    for (const char* p : passes)
        if (auto c = exr.find(layer + "." + p + "." + component, true))
            return c;
    return std::nullopt;
}

struct Sidecar {
    std::filesystem::path path;
    json doc;
};

std::optional<Sidecar> find_sidecar(const ExrReader& exr, const LoadOptions& options) {
    std::filesystem::path p;
    if (options.camera_sidecar) {
        p = *options.camera_sidecar;
    } else {
        p = exr.path();
        p.replace_extension(".camera.json");
        if (!std::filesystem::exists(p))
            return std::nullopt;
    }
    std::ifstream f(p);
    if (!f)
        throw FileError(p.string(), "cannot read the camera sidecar");
    try {
        return Sidecar{p, json::parse(f)};
    } catch (const json::exception& e) {
        throw FormatError(p.string(), std::string("camera sidecar is not valid JSON: ") + e.what());
    }
}

glm::dmat4 matrix_rows(const json& rows) {
    if (!rows.is_array() || rows.size() != 4)
        throw std::invalid_argument("a 4x4 matrix needs 4 rows");
    glm::dmat4 m(1.0);
    for (int r = 0; r < 4; ++r) {
        const json& row = rows.at(std::size_t(r));
        if (!row.is_array() || row.size() != 4)
            throw std::invalid_argument("a 4x4 matrix needs 4 numbers a row");
        for (int c = 0; c < 4; ++c)
            m[c][r] = row.at(std::size_t(c)).get<double>();
    }
    return m;
}

/// The EXR-convention camera from Blender's matrix_world and calc_matrix_camera.
Camera sidecar_camera(const Sidecar& s, int width, int height) {
    const std::string where = s.path.string();
    try {
        const json& res = s.doc.at("resolution");
        // Checked before converting: a float beyond int's range would be undefined behaviour.
        if (!res.at(0).is_number_integer() || !res.at(1).is_number_integer())
            throw std::invalid_argument("resolution must be two integers");
        const long long sw = res.at(0).get<long long>(), sh = res.at(1).get<long long>();
        if (sw != width || sh != height)
            throw FormatError(where, "camera sidecar is for a " + std::to_string(sw) + "x" +
                                         std::to_string(sh) + " image but the EXR is " +
                                         std::to_string(width) + "x" + std::to_string(height));
        const glm::dmat4 camera_to_world = matrix_rows(s.doc.at("camera_to_world"));
        const glm::dmat4 projection = matrix_rows(s.doc.at("projection"));
        // Blender's camera looks down −Z; OpenEXR's down +Z. GL clip space to OpenEXR NDC.
        const glm::dmat4 flip_z(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1);
        const glm::dmat4 gl_to_ndc(0.5, 0, 0, 0, 0, -0.5, 0, 0, 0, 0, 1, 0, 0.5, 0.5, 0, 1);
        const glm::dmat4 blender_w2c = glm::inverse(camera_to_world);
        const Camera c = Camera::from_ndc_matrices(
            flip_z * blender_w2c, gl_to_ndc * projection * blender_w2c, width, height, where);
        double near = 0, far = std::numeric_limits<double>::infinity();
        if (s.doc.contains("clip")) {
            near = s.doc.at("clip").at(0).get<double>();
            far = s.doc.at("clip").at(1).get<double>();
        }
        return Camera(c.world_to_camera(), c.kind(), c.intrinsics(), width, height, near, far);
    } catch (const json::exception& e) {
        throw FormatError(where, std::string("camera sidecar is incomplete: ") + e.what());
    } catch (const std::invalid_argument& e) {
        throw FormatError(where, std::string("camera sidecar is malformed: ") + e.what());
    } catch (const ParameterError& e) {
        throw FormatError(where, e.what());
    }
}

/// name → pass index from the sidecar's "materials" / "objects" map.
std::map<std::uint32_t, std::string> sidecar_names(const std::optional<Sidecar>& s,
                                                   const char* key) {
    std::map<std::uint32_t, std::string> names;
    if (!s || !s->doc.contains(key))
        return names;
    try {
        for (const auto& [name, index] : s->doc.at(key).items()) {
            if (!index.is_number_unsigned() || index.get<std::uint64_t>() > UINT32_MAX)
                throw FormatError(s->path.string(), std::string("sidecar '") + key + "': \"" +
                                                        name + "\" is not a pass index");
            names[index.get<std::uint32_t>()] = name;
        }
    } catch (const json::exception& e) {
        throw FormatError(s->path.string(), std::string("sidecar '") + key +
                                                "' must map names to pass indices: " + e.what());
    }
    return names;
}

/// Dense ids from a float pass-index plane (IndexMA / IndexOB), named from the sidecar.
void ids_from_index_pass(const Plane<float>& index,
                         const std::map<std::uint32_t, std::string>& names,
                         Plane<std::uint32_t>& ids, IdTable& table, LoadReport& report,
                         const char* what) {
    std::map<std::uint32_t, std::uint32_t> dense; // pass index → dense id
    for (const auto& [pass_index, name] : names)
        if (pass_index > 0)
            dense[pass_index] = table.add(name);
    ids = Plane<std::uint32_t>(index.width(), index.height(), 0u);
    for (std::size_t i = 0; i < index.size(); ++i) {
        const float v = index.pixels()[i];
        if (!(v >= 0.5f && v < 4.0e9f))
            continue;
        const auto pass_index = std::uint32_t(std::lround(v));
        auto it = dense.find(pass_index);
        if (it == dense.end()) {
            it = dense.emplace(pass_index, table.add("#" + std::to_string(pass_index))).first;
            report.warnings.push_back(std::string(what) + " pass index " +
                                      std::to_string(pass_index) + " has no name in the sidecar");
        }
        ids.pixels()[i] = it->second;
    }
}

} // namespace

bool is_blender_multilayer(const ExrReader& exr) {
    return !blender_layer(exr).empty();
}

LoadResult import_blender_multilayer(ExrReader& exr, const LoadOptions& options) {
    const std::string path = exr.path().string();
    const std::string layer = blender_layer(exr);
    const int w = exr.width(), h = exr.height();
    LoadResult result;
    LoadReport& report = result.report;
    report.format = "blender-multilayer";

    const auto sidecar = find_sidecar(exr, options);
    Camera camera;
    if (sidecar) {
        camera = sidecar_camera(*sidecar, w, h);
        report.has_camera = true;
        report.camera_source = "sidecar " + sidecar->path.filename().string();
    } else {
        camera = camera_from_options(options, w, h, exr.path(), report);
    }
    EPix& e = result.epix;
    e = EPix(camera);
    e.units = {1.0, 'Z'};

    if (auto r = pass_channel(exr, layer, {"Combined", "Image"}, "R")) {
        std::vector<ExrChannel> rgba{*r};
        for (const char* comp : {"G", "B", "A"}) {
            auto c = pass_channel(exr, layer, {"Combined", "Image"}, comp);
            if (!c)
                throw FormatError(path, "Blender Combined pass lacks its " + std::string(comp) +
                                            " channel");
            rgba.push_back(*c);
        }
        auto planes = exr.read_floats(rgba, 0.0f);
        for (std::size_t i = 0; i < e.colour.size(); ++i)
            e.colour.pixels()[i] = {planes[0].pixels()[i], planes[1].pixels()[i],
                                    planes[2].pixels()[i], planes[3].pixels()[i]};
        for (const auto& c : rgba)
            report.channels.push_back(c.name);
    } else {
        report.warnings.push_back("no Combined pass; the colour is black");
    }

    if (auto z = pass_channel(exr, layer, {"Depth"}, "Z")) {
        e.depth = exr.read_float(*z, std::numeric_limits<float>::infinity());
        report.channels.push_back(z->name);
        report.has_depth = true;
        // Cycles marks "no hit" with 1e10, EEVEE 3.4 with 65504 (the half maximum).
        for (float& d : e.depth.pixels())
            d = d == 65504.0f ? std::numeric_limits<float>::infinity() : d;
        const double far = camera.far_clip();
        sanitize_depth(e.depth, std::isfinite(far) ? float(far * 1.001) : 1e9f, report);
    } else if (options.strict) {
        throw FormatError(path, "Blender file has no Depth pass; enable View Layer > Passes > Z");
    } else {
        report.warnings.push_back("no Depth pass");
    }

    if (auto nx = pass_channel(exr, layer, {"Normal"}, "X")) {
        auto ny = pass_channel(exr, layer, {"Normal"}, "Y");
        auto nz = pass_channel(exr, layer, {"Normal"}, "Z");
        if (ny && nz) {
            auto n = exr.read_floats({*nx, *ny, *nz}, 0.0f);
            e.normal = Plane<glm::vec3>(w, h);
            for (std::size_t i = 0; i < e.normal->size(); ++i)
                e.normal->pixels()[i] = {n[0].pixels()[i], n[1].pixels()[i], n[2].pixels()[i]};
            for (const auto& c : {*nx, *ny, *nz})
                report.channels.push_back(c.name);
        }
    }

    const bool crypto_materials = apply_cryptomatte(exr, e, report);
    if (!crypto_materials) {
        if (auto ma = pass_channel(exr, layer, {"IndexMA", "Material Index"}, "X")) {
            ids_from_index_pass(exr.read_float(*ma, 0.0f), sidecar_names(sidecar, "materials"),
                                e.material, e.materials, report, "material");
            report.channels.push_back(ma->name);
        }
    }
    if (!e.object) {
        if (auto ob = pass_channel(exr, layer, {"IndexOB", "Object Index"}, "X")) {
            Plane<std::uint32_t> ids;
            ids_from_index_pass(exr.read_float(*ob, 0.0f), sidecar_names(sidecar, "objects"), ids,
                                e.objects, report, "object");
            e.object = std::move(ids);
            report.channels.push_back(ob->name);
        }
    }
    if (sidecar && crypto_materials) {
        for (const auto& [index, name] : sidecar_names(sidecar, "materials"))
            if (e.materials.find(name) == 0)
                report.warnings.push_back("sidecar material '" + name +
                                          "' is not in the Cryptomatte manifest");
    }
    e.source =
        "blender-multilayer " + exr.path().filename().string() + " (" + report.camera_source + ")";
    e.validate(path);
    return result;
}

} // namespace capriccio::io
