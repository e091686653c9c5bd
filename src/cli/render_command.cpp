// `capriccio render MODEL -o OUT.epix.exr`: the converter from 3D models (after Piranesi's
// Vedute): depth, materials, objects, normals and a lit colour picture, with the camera.
#include "capriccio/core/error.h"
#include "capriccio/io/epix_file.h"
#include "capriccio/render/model.h"
#include "capriccio/render/render_model.h"
#include "commands.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <memory>
#include <sstream>

namespace capriccio::cli {
namespace {

glm::dvec3 point(const std::vector<double>& v) {
    return {v[0], v[1], v[2]};
}

/// "WxH" or "W,H" in pixels.
std::pair<int, int> parse_size(const std::string& text) {
    int w = 0, h = 0;
    char sep = 0, rest = 0;
    std::istringstream in(text);
    if (!(in >> w >> sep >> h) || (sep != 'x' && sep != 'X' && sep != ',') || (in >> rest) ||
        w <= 0 || h <= 0)
        throw ParameterError("--size: expected WIDTHxHEIGHT in pixels, got '" + text + "'");
    return {w, h};
}

} // namespace

void add_render_command(CLI::App& app) {
    struct Args {
        std::string input, output, camera, size = "1280x800", up;
        std::vector<double> eye, target, sun;
        double fov = 45, ortho = 0, units = 0;
        bool shadows = false;
        int samples = 8;
    };
    auto args = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand(
        "render",
        "Render a 3D model (OBJ, glTF, 3DS, DXF, COLLADA, FBX, PLY, STL, IFC) to an EPix");
    c->add_option("model", args->input, "The model file; textures are looked up beside it")
        ->required();
    c->add_option("-o,--output", args->output, "The .epix.exr to write")->required();
    c->add_option("--camera", args->camera, "A camera stored in the model, by name");
    c->add_option("--eye", args->eye, "X,Y,Z: the eye in metres (world Z up)")
        ->delimiter(',')
        ->expected(3);
    c->add_option("--target", args->target, "X,Y,Z: the point looked at")
        ->delimiter(',')
        ->expected(3);
    c->add_option("--fov", args->fov, "Vertical field of view in degrees (perspective)");
    c->add_option("--ortho", args->ortho,
                  "Orthographic, showing WIDTH metres across (0: fit the model)");
    c->add_option("--size", args->size, "WIDTHxHEIGHT in pixels");
    c->add_option("--sun", args->sun,
                  "AZIMUTH,ELEVATION in degrees (azimuth clockwise from north, +Y)")
        ->delimiter(',')
        ->expected(2);
    c->add_flag("--shadows", args->shadows, "The sun casts shadows");
    c->add_option("--samples", args->samples, "Colour samples per pixel (anti-aliasing)");
    c->add_option("--units", args->units, "Metres per model unit, overriding the file");
    c->add_option("--up", args->up, "The model's up axis, Y or Z, overriding the format's habit");
    c->callback([args, c] {
        using clock = std::chrono::steady_clock;
        const auto start = clock::now();
        auto seconds = [&] { return std::chrono::duration<double>(clock::now() - start).count(); };
        const auto [width, height] = parse_size(args->size);
        const bool has_eye = !args->eye.empty(), has_target = !args->target.empty();
        const bool ortho = c->count("--ortho") > 0;
        if (has_eye != has_target)
            throw ParameterError("render: --eye and --target go together");
        if (!args->camera.empty() && (has_eye || ortho))
            throw ParameterError("render: --camera excludes --eye, --target and --ortho");
        if (ortho && args->ortho < 0)
            throw ParameterError("--ortho: the view width must be positive (or 0 to fit)");
        if (has_eye && ortho && args->ortho == 0)
            throw ParameterError("--ortho: with --eye, give the view width in metres");
        if (!(args->fov > 0 && args->fov < 180))
            throw ParameterError("--fov: must be between 0 and 180 degrees");
        if (args->samples < 1 || args->samples > 64)
            throw ParameterError("--samples: must be 1 to 64");

        render::ModelOptions options;
        if (c->count("--units") > 0) {
            if (!(args->units > 0 && std::isfinite(args->units)))
                throw ParameterError("--units: metres per unit must be positive");
            options.metres_per_unit = args->units;
        }
        if (!args->up.empty()) {
            if (args->up != "Y" && args->up != "y" && args->up != "Z" && args->up != "z")
                throw ParameterError("--up: Y or Z, got '" + args->up + "'");
            options.up_axis = char(std::toupper(static_cast<unsigned char>(args->up[0])));
        }

        fmt::print("loading {}\n", args->input);
        std::fflush(stdout);
        const render::Model model = render::load_model(args->input, options);
        const glm::dvec3 extent = model.bounds_max - model.bounds_min;
        fmt::print("  {} meshes, {} triangles, {} materials, {} objects, {} textures, {} cameras\n",
                   model.meshes.size(), model.triangles, model.materials.size(),
                   model.objects.size(), model.textures.size(), model.cameras.size());
        fmt::print("  units: {}\n  extent {:.3g} x {:.3g} x {:.3g} m (Z up)\n", model.units_note,
                   extent.x, extent.y, extent.z);
        for (const std::string& w : model.warnings)
            fmt::print("  warning: {}\n", w);

        render::RenderSettings settings;
        if (!args->camera.empty())
            settings.camera = render::model_camera(model, args->camera, width, height);
        else if (has_eye && ortho)
            settings.camera = Camera::look_at_ortho(point(args->eye), point(args->target),
                                                    {0, 0, 1}, args->ortho, width, height);
        else if (has_eye)
            settings.camera = Camera::look_at(point(args->eye), point(args->target), {0, 0, 1},
                                              args->fov, width, height);
        else
            settings.camera =
                render::frame_model(model, width, height, args->fov,
                                    ortho ? std::optional<double>(args->ortho) : std::nullopt);
        const glm::dvec3 eye = settings.camera.eye();
        fmt::print("  camera: {} from ({:.3g}, {:.3g}, {:.3g}){}\n",
                   settings.camera.kind() == ProjectionKind::Perspective ? "perspective"
                                                                         : "orthographic",
                   eye.x, eye.y, eye.z,
                   !args->camera.empty() ? " (" + args->camera + ")"
                   : has_eye             ? ""
                                         : " (framed automatically)");
        if (!args->sun.empty()) {
            settings.lighting.sun_azimuth_deg = args->sun[0];
            settings.lighting.sun_elevation_deg = args->sun[1];
            if (!(args->sun[1] >= -90 && args->sun[1] <= 90))
                throw ParameterError("--sun: the elevation must be between -90 and 90 degrees");
        }
        settings.lighting.shadows = args->shadows;
        settings.colour_samples = args->samples;
        settings.progress = [&](std::string_view line) {
            fmt::print("  {:6.2f} s  {}\n", seconds(), line);
            std::fflush(stdout);
        };
        fmt::print("rendering {}x{}\n", width, height);
        EPix epix = render::render_model(model, settings);
        epix.source = "capriccio render " + std::filesystem::path(args->input).filename().string() +
                      " (" + model.units_note + ")";
        save_epix(epix, args->output);
        fmt::print("wrote {} ({}x{}, {} materials, {} objects) in {:.2f} s\n", args->output,
                   epix.width(), epix.height(), epix.materials.size(), epix.objects.size(),
                   seconds());
    });
}

} // namespace capriccio::cli
