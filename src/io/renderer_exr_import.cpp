// EXRs from renderers other than Blender (Arnold, V-Ray, RenderMan, Karma, Nuke, OpenEXR's own
// samples): RGBA, a Z channel in any part, OpenEXR camera matrices and Cryptomatte.
#include "capriccio/core/error.h"
#include "io/exr_import.h"
#include "io/import_support.h"

#include <cmath>
#include <map>

namespace capriccio::io {
namespace {

/// The view suffix of a part name such as "rgba_right" → "right".
std::string view_of(const OIIO::ImageSpec& spec) {
    const std::string name = spec.get_string_attribute("oiio:subimagename");
    const auto cut = name.rfind('_');
    return cut == std::string::npos ? std::string{} : name.substr(cut + 1);
}

/// The depth channel: "Z" (or depth.Z / ZDepth) in the colour's part, else in the part of the
/// same stereo view, else anywhere.
std::optional<ExrChannel> find_depth(const ExrReader& exr, int colour_part) {
    std::vector<ExrChannel> candidates;
    for (const ExrChannel& c : exr.channels())
        if (c.name == "Z" || c.name == "depth.Z" || c.name == "ZDepth" || c.name == "depth.z" ||
            c.name == "Depth")
            candidates.push_back(c);
    for (const ExrChannel& c : candidates)
        if (c.part == colour_part)
            return c;
    const std::string view = view_of(exr.spec(colour_part));
    for (const ExrChannel& c : candidates)
        if (!view.empty() && view_of(exr.spec(c.part)) == view)
            return c;
    if (!candidates.empty())
        return candidates.front();
    return std::nullopt;
}

} // namespace

LoadResult import_renderer_exr(ExrReader& exr, const LoadOptions& options) {
    const std::string path = exr.path().string();
    const int w = exr.width(), h = exr.height();
    LoadResult result;
    LoadReport& report = result.report;
    report.format = "openexr";

    Camera camera;
    bool have_camera = false;
    for (int part = 0; part < exr.parts() && !have_camera; ++part) {
        auto w2c = exr.matrix_attribute("worldToCamera", part);
        auto w2n = exr.matrix_attribute("worldToNDC", part);
        if (!w2c || !w2n)
            continue;
        try {
            camera = Camera::from_ndc_matrices(*w2c, *w2n, w, h, path);
            have_camera = true;
            report.has_camera = true;
            report.camera_source = "file";
        } catch (const FormatError& e) {
            report.warnings.push_back(std::string("camera matrices ignored: ") + e.what());
        }
    }
    if (!have_camera)
        camera = camera_from_options(options, w, h, exr.path(), report);
    EPix& e = result.epix;
    e = EPix(camera);
    e.units = {1.0, 'Y'}; // renderers' convention; the file does not say

    auto r = exr.find("R"), g = exr.find("G"), b = exr.find("B"), a = exr.find("A");
    int colour_part = 0;
    if (r && g && b) {
        colour_part = r->part;
        std::vector<ExrChannel> chans{*r, *g, *b};
        if (a && a->part == r->part)
            chans.push_back(*a);
        auto planes = exr.read_floats(chans, 0.0f);
        for (std::size_t i = 0; i < e.colour.size(); ++i)
            e.colour.pixels()[i] = {planes[0].pixels()[i], planes[1].pixels()[i],
                                    planes[2].pixels()[i],
                                    chans.size() == 4 ? planes[3].pixels()[i] : 1.0f};
        for (const auto& c : chans)
            report.channels.push_back(c.name);
    } else if (options.strict) {
        throw FormatError(path, "no colour channels (R, G, B)");
    } else {
        report.warnings.push_back("no colour channels (R, G, B); the colour is black");
    }

    if (auto z = find_depth(exr, colour_part)) {
        Plane<float> depth = exr.read_float(*z, 0.0f);
        // Renderers leave Z = 0 where nothing was hit (alpha 0): that is background, not bad data.
        for (std::size_t i = 0; i < depth.size(); ++i)
            if (depth.pixels()[i] == 0.0f && e.colour.pixels()[i].a == 0.0f)
                depth.pixels()[i] = std::numeric_limits<float>::infinity();
        sanitize_depth(depth, 1e9f, report);
        e.depth = std::move(depth);
        report.channels.push_back(z->name);
        report.has_depth = true;
    } else if (options.strict) {
        throw FormatError(path, "the EXR has no depth channel (Z, depth.Z or ZDepth)");
    } else {
        report.warnings.push_back("no depth channel (Z, depth.Z or ZDepth)");
    }

    apply_cryptomatte(exr, e, report);
    if (!e.object)
        if (auto ob = exr.find("objectid"); ob && ob->type == OIIO::TypeDesc::UINT32) {
            // Deep-ID style ids without names: name them by number.
            Plane<std::uint32_t> raw = exr.read_uint(*ob);
            std::map<std::uint32_t, std::uint32_t> dense;
            for (auto& v : raw.pixels())
                if (v != 0) {
                    auto it = dense.find(v);
                    if (it == dense.end())
                        it = dense.emplace(v, e.objects.add("#" + std::to_string(v))).first;
                    v = it->second;
                }
            e.object = std::move(raw);
            report.channels.push_back(ob->name);
        }
    e.source = "openexr " + exr.path().filename().string() + " (" + report.camera_source + ")";
    e.validate(path);
    return result;
}

} // namespace capriccio::io
