// `capriccio fill IN -o OUT --effect NAME --set KEY=VALUE ...`: applies an effect (or a colour)
// through the locks and a paint mode, over the whole image or the region the locks select.
#include "capriccio/core/error.h"
#include "capriccio/document/document.h"
#include "capriccio/document/document_geometry.h"
#include "capriccio/document/recipe.h"
#include "capriccio/effects/effect.h"
#include "capriccio/io/epix_file.h"
#include "capriccio/io/image_export.h"
#include "commands.h"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <memory>

namespace capriccio::cli {
namespace {

paint::LockSpec parse_locks(const std::vector<std::string>& names) {
    paint::LockSpec locks;
    for (const std::string& n : names) {
        if (n == "material")
            locks.material = true;
        else if (n == "plane")
            locks.plane = true;
        else if (n == "orientation")
            locks.orientation = true;
        else if (n == "colour")
            locks.colour = true;
        else if (n == "depth")
            locks.depth_range = true;
        else if (n == "background")
            locks.background = true;
        else if (n == "auto")
            locks.automatic = true;
        else
            throw ParameterError(fmt::format("unknown lock '{}' (material, plane, orientation, "
                                             "colour, depth, background, auto)",
                                             n));
    }
    return locks;
}

/// KEY=VALUE against the effect's declaration; a Point may be given as `pixel:X,Y`, the world
/// point of that pixel's surface.
void parse_setting(const effects::EffectInfo& effect, const std::string& setting, const EPix& e,
                   effects::EffectParams& params) {
    const std::size_t eq = setting.find('=');
    if (eq == std::string::npos)
        throw ParameterError(fmt::format("--set '{}': expected KEY=VALUE", setting));
    const std::string key = setting.substr(0, eq), value = setting.substr(eq + 1);
    for (const effects::ParamSpec& spec : effect.params) {
        if (spec.key != key)
            continue;
        if (spec.type == effects::ParamType::Point && value.rfind("pixel:", 0) == 0) {
            effects::ParamSpec xy = spec;
            const auto p = effects::parse_param_value(xy, value.substr(6) + ",0");
            const glm::dvec3 v = std::get<glm::dvec3>(p);
            const int x = int(v.x), y = int(v.y);
            if (x < 0 || y < 0 || x >= e.width() || y >= e.height())
                throw ParameterError(fmt::format("--set {}: pixel outside the image", key));
            const float d = e.depth.at(x, y);
            if (!std::isfinite(d))
                throw ParameterError(
                    fmt::format("--set {}: pixel {},{} has no surface", key, x, y));
            params.set(key, e.camera.pixel_centre_world(x, y, d));
        } else {
            params.set(key, effects::parse_param_value(spec, value));
        }
        return;
    }
    throw ParameterError(fmt::format("{}: no parameter '{}'", effect.name, key));
}

} // namespace

void add_fill_command(CLI::App& app) {
    struct Args {
        std::string input, output, effect = "colour", mode = "gouache", record;
        std::vector<std::string> settings, locks;
        std::vector<double> colour{1, 1, 1}, at;
        double opacity = 1;
        std::string grain;
        double grain_strength = 0.5, grain_scale = 1, grain_contrast = 4;
        LoadFlags load;
    };
    auto args = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand(
        "fill", "Apply an effect through locks and a paint mode, and write the result");
    c->add_option("input", args->input, "Any file `info` reads with depth")->required();
    c->add_option("-o,--output", args->output, "PNG/JPEG/TIFF picture, or .epix.exr")->required();
    c->add_option("--effect", args->effect, "An effect of `capriccio effects`");
    c->add_option("--set", args->settings, "KEY=VALUE of the effect (repeatable)");
    c->add_option("--colour", args->colour, "The current colour R,G,B, scene-linear")
        ->delimiter(',')
        ->expected(3);
    c->add_option("--mode", args->mode, "gouache, ink, lighten, darken, multiply, screen, ...");
    c->add_option("--lock", args->locks,
                  "material, plane, orientation, colour, depth, "
                  "background, auto (repeatable or comma-separated)")
        ->delimiter(',');
    c->add_option("--at", args->at, "X,Y: the pixel the locks are captured at")
        ->delimiter(',')
        ->expected(2);
    c->add_option("--opacity", args->opacity, "0 to 1");
    c->add_option("--record", args->record,
                  "Append this fill to a recipe (created when absent) for `capriccio apply`");
    c->add_option("--grain", args->grain, "A texture (paper, noise, or a file) the paint catches");
    c->add_option("--grain-strength", args->grain_strength, "0 to 1 (with --grain; 0.5)");
    c->add_option("--grain-scale", args->grain_scale, "Pixels per texel of the grain (1)");
    c->add_option("--grain-contrast", args->grain_contrast, "Peaks against valleys (4)");
    args->load.add_to(*c);
    c->callback([args] {
        const effects::EffectInfo* effect = effects::find_effect(args->effect);
        if (!effect)
            throw ParameterError(
                fmt::format("no effect named '{}' (see `capriccio effects`)", args->effect));
        const auto mode = paint::parse_paint_mode(args->mode);
        if (!mode)
            throw ParameterError(fmt::format("unknown paint mode '{}'", args->mode));
        if (!(args->opacity >= 0 && args->opacity <= 1))
            throw ParameterError("--opacity must be in [0, 1]");
        Operation op;
        op.kind = OperationKind::Fill;
        op.paint = {.mode = *mode, .locks = parse_locks(args->locks)};
        if (!args->at.empty() && (op.paint.locks == paint::LockSpec{}))
            throw ParameterError("--at only matters with --lock");
        if (args->at.empty() && !(op.paint.locks == paint::LockSpec{}))
            throw ParameterError("--lock needs --at X,Y: the pixel whose surface is locked");
        Document doc(load_epix(args->input, args->load.finish()));
        const EPix& e = doc.input();
        op.fill_x = args->at.empty() ? 0.0f : float(args->at[0]);
        op.fill_y = args->at.empty() ? 0.0f : float(args->at[1]);
        if (op.fill_x < 0 || op.fill_y < 0 || op.fill_x >= float(e.width()) ||
            op.fill_y >= float(e.height()))
            throw ParameterError("--at is outside the image");
        op.fill_opacity = float(args->opacity);
        op.colour.kind = ColourKind::Effect;
        op.colour.effect = effect->name;
        op.colour.flat = {float(args->colour[0]), float(args->colour[1]), float(args->colour[2]),
                          1.0f};
        op.colour.grain = args->grain;
        op.colour.grain_strength = args->grain.empty() ? 0.0f : float(args->grain_strength);
        op.colour.grain_scale = float(args->grain_scale);
        op.colour.grain_contrast = float(args->grain_contrast);
        for (const std::string& s : args->settings)
            parse_setting(*effect, s, e, op.colour.params);
        if (effect->needs_geometry || op.paint.locks.plane || op.paint.locks.orientation ||
            op.paint.locks.automatic)
            attach_geometry(doc);
        if (!args->record.empty()) {
            Recipe recipe =
                std::filesystem::exists(args->record) ? read_recipe(args->record) : Recipe{};
            record_step(recipe, doc, op);
            doc.apply(op); // before saving the recipe: a refused step is not recorded
            save_recipe(recipe, args->record);
        } else {
            doc.apply(op);
        }
        write_document(doc, args->output);
        fmt::print("wrote {} ({} over {}x{})\n", args->output, effect->name, e.width(), e.height());
    });
}

} // namespace capriccio::cli
