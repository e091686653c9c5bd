#include "capriccio/io/epix_file.h"

#include "capriccio/io/file_io.h"

#include "capriccio/core/error.h"
#include "io/exr_reader.h"
#include "io/import_support.h"

#include <OpenImageIO/imageio.h>
#include <array>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <random>
#include <system_error>
#include <type_traits>

namespace capriccio {
namespace {

using nlohmann::json;

/// One channel to write: its name, type and where each pixel's 4 bytes come from.
struct OutChannel {
    std::string name;
    OIIO::TypeDesc type;
    const void* base;   // first pixel
    std::size_t stride; // bytes between pixels
};

json matrix_json(const glm::dmat4& m) {
    json a = json::array();
    for (int i = 0; i < 16; ++i)
        a.push_back(m[i / 4][i % 4]); // row-vector layout, as the EXR attribute
    return a;
}

glm::dmat4 matrix_from_json(const json& a) {
    if (!a.is_array() || a.size() != 16)
        throw std::invalid_argument("a matrix needs 16 numbers");
    glm::dmat4 m(1.0);
    for (int i = 0; i < 16; ++i)
        m[i / 4][i % 4] = a.at(std::size_t(i)).get<double>();
    return m;
}

json camera_json(const Camera& c) {
    const auto& k = c.intrinsics();
    json j = {
        {"projection", c.kind() == ProjectionKind::Perspective ? "perspective" : "orthographic"},
        {"worldToCamera", matrix_json(c.world_to_camera())},
        {"fx", k.fx},
        {"fy", k.fy},
        {"cx", k.cx},
        {"cy", k.cy},
        {"near", c.near_clip()}};
    if (std::isfinite(c.far_clip()))
        j["far"] = c.far_clip();
    return j;
}

Camera camera_from_json(const json& j, int width, int height) {
    const std::string kind = j.at("projection").get<std::string>();
    if (kind != "perspective" && kind != "orthographic")
        throw std::invalid_argument("unknown projection '" + kind + "'");
    return Camera(matrix_from_json(j.at("worldToCamera")),
                  kind == "perspective" ? ProjectionKind::Perspective
                                        : ProjectionKind::Orthographic,
                  {.fx = j.at("fx").get<double>(),
                   .fy = j.at("fy").get<double>(),
                   .cx = j.at("cx").get<double>(),
                   .cy = j.at("cy").get<double>()},
                  width, height, j.value("near", 0.0),
                  j.value("far", std::numeric_limits<double>::infinity()));
}

json table_json(const IdTable& t) {
    json a = json::array();
    for (std::uint32_t id = 1; id <= t.size(); ++id) {
        const IdEntry& e = t.entry(id);
        json j = {{"id", id}, {"name", e.name}};
        if (e.display_colour)
            j["colour"] = {e.display_colour->r, e.display_colour->g, e.display_colour->b};
        a.push_back(j);
    }
    return a;
}

IdTable table_from_json(const json& a) {
    IdTable t;
    for (const json& j : a) {
        // Checked as JSON first: converting a float or a negative number would be undefined.
        const json& id = j.at("id");
        if (!id.is_number_unsigned() || id.get<std::uint64_t>() != std::uint64_t(t.size()) + 1)
            throw std::invalid_argument("ids must be dense and in order from 1");
        std::optional<Rgb> colour;
        if (j.contains("colour")) {
            const auto& c = j.at("colour");
            colour = Rgb{c.at(0).get<float>(), c.at(1).get<float>(), c.at(2).get<float>()};
        }
        t.add(j.at("name").get<std::string>(), colour);
    }
    return t;
}

void add_coverage_channels(std::vector<OutChannel>& out, const IdCoverage& c,
                           const std::string& prefix) {
    for (int r = 0; r < c.ranks(); ++r) {
        const std::string base = prefix + std::to_string(r);
        out.push_back({base + ".id", OIIO::TypeDesc::UINT32, c.ids[std::size_t(r)].data(), 4});
        out.push_back(
            {base + ".coverage", OIIO::TypeDesc::FLOAT, c.coverage[std::size_t(r)].data(), 4});
    }
}

} // namespace

void save_epix(const EPix& epix, const std::filesystem::path& path) {
    epix.validate(path.string());
    const int w = epix.width(), h = epix.height();
    std::vector<float> depth(epix.depth.pixels().begin(), epix.depth.pixels().end());
    for (float& d : depth)
        d = std::isfinite(d) ? d : kEpixBackgroundDepth;

    std::vector<OutChannel> channels{
        {"R", OIIO::TypeDesc::FLOAT, &epix.colour.data()->r, sizeof(Rgba)},
        {"G", OIIO::TypeDesc::FLOAT, &epix.colour.data()->g, sizeof(Rgba)},
        {"B", OIIO::TypeDesc::FLOAT, &epix.colour.data()->b, sizeof(Rgba)},
        {"A", OIIO::TypeDesc::FLOAT, &epix.colour.data()->a, sizeof(Rgba)},
        {"Z", OIIO::TypeDesc::FLOAT, depth.data(), 4},
        {"materialid", OIIO::TypeDesc::UINT32, epix.material.data(), 4}};
    if (epix.object)
        channels.push_back({"objectid", OIIO::TypeDesc::UINT32, epix.object->data(), 4});
    if (epix.normal) {
        const glm::vec3* n = epix.normal->data();
        channels.push_back({"N.X", OIIO::TypeDesc::FLOAT, &n->x, sizeof(glm::vec3)});
        channels.push_back({"N.Y", OIIO::TypeDesc::FLOAT, &n->y, sizeof(glm::vec3)});
        channels.push_back({"N.Z", OIIO::TypeDesc::FLOAT, &n->z, sizeof(glm::vec3)});
    }
    if (epix.material_coverage)
        add_coverage_channels(channels, *epix.material_coverage, "materialrank");
    if (epix.object_coverage)
        add_coverage_channels(channels, *epix.object_coverage, "objectrank");

    OIIO::ImageSpec spec(w, h, int(channels.size()), OIIO::TypeDesc::FLOAT);
    spec.channelnames.clear();
    for (const OutChannel& c : channels) {
        spec.channelnames.push_back(c.name);
        spec.channelformats.push_back(c.type);
    }
    spec.alpha_channel = 3;
    spec.z_channel = 4;
    spec.attribute("compression", "zip");
    spec.attribute("oiio:ColorSpace", "Linear");
    const glm::dmat4 w2c = epix.camera.world_to_camera(), w2n = epix.camera.world_to_ndc();
    float w2c_f[16], w2n_f[16];
    for (int i = 0; i < 16; ++i) {
        w2c_f[i] = float(w2c[i / 4][i % 4]);
        w2n_f[i] = float(w2n[i / 4][i % 4]);
    }
    spec.attribute("worldToCamera", OIIO::TypeMatrix44, w2c_f);
    spec.attribute("worldToNDC", OIIO::TypeMatrix44, w2n_f);
    spec.attribute("epix/version", kEpixFormatVersion);
    spec.attribute("epix/writer", "capriccio " CAPRICCIO_VERSION);
    spec.attribute("epix/camera", camera_json(epix.camera).dump());
    spec.attribute("epix/projection", epix.camera.kind() == ProjectionKind::Perspective
                                          ? "perspective"
                                          : "orthographic");
    spec.attribute("epix/materials", table_json(epix.materials).dump());
    if (epix.object)
        spec.attribute("epix/objects", table_json(epix.objects).dump());
    spec.attribute("epix/zKind", "planar");
    spec.attribute("epix/zBackground", kEpixBackgroundDepth);
    const double metres_per_unit = epix.units.metres_per_unit;
    spec.attribute("epix/metersPerUnit", OIIO::TypeDesc::DOUBLE, &metres_per_unit);
    spec.attribute("epix/upAxis", std::string(1, epix.units.up_axis));
    spec.attribute("epix/normalSpace", "world");
    spec.attribute("epix/source", epix.source);

    // Interleave into the native per-channel layout (every channel is 4 bytes).
    const std::size_t n = channels.size(), pixels = std::size_t(w) * std::size_t(h);
    std::vector<std::uint32_t> data(pixels * n);
    for (std::size_t c = 0; c < n; ++c) {
        const auto* src = static_cast<const unsigned char*>(channels[c].base);
        for (std::size_t i = 0; i < pixels; ++i)
            std::memcpy(&data[i * n + c], src + i * channels[c].stride, 4);
    }

    const std::string tmp = temporary_sibling(path).string();
    auto out = OIIO::ImageOutput::create("openexr");
    if (!out)
        throw FileError(path.string(), "OpenEXR writer unavailable: " + OIIO::geterror());
    auto fail = [&](const std::string& what) {
        std::string message = what + " (" + out->geterror() + ")";
        out.reset();
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw FileError(path.string(), message);
    };
    if (!out->open(tmp, spec))
        fail("cannot create the file, is the folder writable?");
    if (!out->write_image(OIIO::TypeDesc::UNKNOWN, data.data()))
        fail("cannot write the pixels, is the disk full?");
    if (!out->close())
        fail("cannot finish the file, is the disk full?");
    out.reset();
    commit_temporary(tmp, path, true, "cannot replace the file", "");
}

bool is_epix_file(const std::filesystem::path& path) {
    if (!io::is_exr_file(path))
        return false;
    auto in = OIIO::ImageInput::open(path.string());
    return in && in->spec().find_attribute("epix/version") != nullptr;
}

namespace io {
namespace {

/// A target for component `component` (of `components` floats or uints) of each pixel of `plane`.
template <class T>
ChannelTarget target(const ExrChannel& channel, Plane<T>& plane, std::size_t component = 0) {
    using Element = std::conditional_t<std::is_same_v<T, std::uint32_t>, std::uint32_t, float>;
    return {channel,
            std::is_same_v<Element, float> ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT32,
            reinterpret_cast<std::byte*>(plane.data()) + component * sizeof(Element), sizeof(T)};
}

/// The ranked id coverage planes `prefix0.id`, `prefix0.coverage`, `prefix1.id`, ..., sized and
/// targeted for one read.
std::optional<IdCoverage> coverage_targets(ExrReader& exr, const std::string& prefix,
                                           LoadReport& report, std::vector<ChannelTarget>& out) {
    IdCoverage c;
    for (int r = 0;; ++r) {
        const std::string base = prefix + std::to_string(r);
        auto id = exr.find(base + ".id"), cov = exr.find(base + ".coverage");
        if (!id || !cov)
            break;
        c.ids.emplace_back(exr.width(), exr.height(), 0u);
        c.coverage.emplace_back(exr.width(), exr.height(), 0.0f);
        report.channels.push_back(base + ".id");
        report.channels.push_back(base + ".coverage");
    }
    if (c.ids.empty())
        return std::nullopt;
    for (std::size_t r = 0; r < c.ids.size(); ++r) {
        const std::string base = prefix + std::to_string(r);
        out.push_back(target(*exr.find(base + ".id"), c.ids[r]));
        out.push_back(target(*exr.find(base + ".coverage"), c.coverage[r]));
    }
    return c;
}

} // namespace

LoadResult read_epix_file(ExrReader& exr) {
    const std::string path = exr.path().string();
    LoadResult result;
    LoadReport& report = result.report;
    report.format = "epix";
    const auto version = exr.number_attribute("epix/version");
    if (!version || *version < 1)
        throw FormatError(path, "epix/version is missing or invalid");
    if (*version > kEpixFormatVersion)
        throw FormatError(path, "written by a newer Capriccio (EPix version " +
                                    std::to_string(int(*version)) + "), please update");
    EPix& e = result.epix;
    const int w = exr.width(), h = exr.height();
    try {
        const auto camera_text = exr.string_attribute("epix/camera");
        if (!camera_text)
            throw std::invalid_argument("epix/camera is missing");
        e.camera = camera_from_json(json::parse(*camera_text), w, h);
        if (auto m = exr.matrix_attribute("worldToCamera")) {
            const glm::dmat4& mine = e.camera.world_to_camera();
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r)
                    if (std::abs((*m)[c][r] - mine[c][r]) > 1e-5 * (1.0 + std::abs(mine[c][r])))
                        throw std::invalid_argument(
                            "worldToCamera contradicts epix/camera; the file was edited");
        }
        if (auto t = exr.string_attribute("epix/materials"))
            e.materials = table_from_json(json::parse(*t));
        if (auto t = exr.string_attribute("epix/objects"))
            e.objects = table_from_json(json::parse(*t));
    } catch (const json::exception& ex) {
        throw FormatError(path, std::string("broken EPix metadata: ") + ex.what());
    } catch (const std::invalid_argument& ex) {
        throw FormatError(path, std::string("broken EPix metadata: ") + ex.what());
    } catch (const ParameterError& ex) {
        throw FormatError(path, std::string("broken EPix camera: ") + ex.what());
    }
    e.units.metres_per_unit = exr.number_attribute("epix/metersPerUnit").value_or(1.0);
    const std::string up = exr.string_attribute("epix/upAxis").value_or("Z");
    e.units.up_axis = up == "Y" ? 'Y' : 'Z';
    e.source = exr.string_attribute("epix/source").value_or("");

    auto need = [&](const char* name) {
        auto c = exr.find(name);
        if (!c)
            throw FormatError(path, std::string("EPix file lacks the ") + name + " channel");
        report.channels.push_back(name);
        return *c;
    };
    // Every plane in its final place first, then one pass over the file fills them all.
    std::vector<ChannelTarget> targets;
    e.colour = Plane<Rgba>(w, h, Rgba{0, 0, 0, 0});
    for (std::size_t k = 0; k < 4; ++k)
        targets.push_back(target(need(std::array{"R", "G", "B", "A"}[k]), e.colour, k));
    e.depth = Plane<float>(w, h, kEpixBackgroundDepth);
    targets.push_back(target(need("Z"), e.depth));
    e.material = Plane<std::uint32_t>(w, h, 0u);
    targets.push_back(target(need("materialid"), e.material));
    if (exr.find("objectid")) {
        e.object = Plane<std::uint32_t>(w, h, 0u);
        targets.push_back(target(need("objectid"), *e.object));
    }
    if (exr.find("N.X")) {
        e.normal = Plane<glm::vec3>(w, h, glm::vec3(0.0f));
        for (std::size_t k = 0; k < 3; ++k)
            targets.push_back(target(need(std::array{"N.X", "N.Y", "N.Z"}[k]), *e.normal, k));
    }
    e.material_coverage = coverage_targets(exr, "materialrank", report, targets);
    e.object_coverage = coverage_targets(exr, "objectrank", report, targets);
    exr.read_into(targets);
    sanitize_depth(e.depth, kEpixBackgroundDepth, report);
    report.has_depth = true;
    report.has_camera = true;
    report.camera_source = "file";
    e.validate(path);
    return result;
}

} // namespace io
} // namespace capriccio
