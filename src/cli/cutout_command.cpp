// `capriccio cutouts -o DIR`: writes the project's own cut-outs (PNG with alpha + cutouts.json).
// `capriccio paste IN -o OUT --cutout FILE --at X,Y`: places a cut-out into the model at depth.
#include "capriccio/core/error.h"
#include "capriccio/document/document.h"
#include "capriccio/document/document_geometry.h"
#include "capriccio/document/recipe.h"
#include "capriccio/io/epix_file.h"
#include "capriccio/io/image_export.h"
#include "capriccio/model/cutout.h"
#include "capriccio/model/cutout_art.h"
#include "commands.h"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

namespace capriccio::cli {
namespace {

constexpr const char* kIndexName = "cutouts.json";

/// The cut-out `spec`: `art:NAME` draws the project's own; a file is read, its height and origin
/// taken from a cutouts.json beside it unless the flags give them.
model::Cutout cutout_from(const std::string& spec, double height, const std::vector<double>& origin,
                          const std::string& name) {
    model::Cutout c;
    if (spec.rfind("art:", 0) == 0) {
        c = model::make_cutout_art(spec.substr(4));
    } else {
        const std::filesystem::path path(spec);
        double known_height = -1;
        glm::dvec2 known_origin{0.5, 1.0};
        std::string known_name;
        const std::filesystem::path index = path.parent_path() / kIndexName;
        if (std::filesystem::exists(index)) {
            std::ifstream in(index);
            const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
            if (j.is_discarded() || !j.is_object() || !j.contains("cutouts"))
                throw FormatError(index.string(),
                                  "not a cut-out index (expected {\"cutouts\": [...]})");
            for (const auto& e : j["cutouts"])
                if (e.value("file", "") == path.filename().string()) {
                    known_height = e.value("height_m", -1.0);
                    known_name = e.value("name", "");
                    if (e.contains("origin") && e["origin"].size() == 2)
                        known_origin = {e["origin"][0].get<double>(), e["origin"][1].get<double>()};
                }
        }
        if (height < 0 && known_height < 0)
            throw ParameterError(fmt::format(
                "--height is needed: {} has no entry in a {} beside it", spec, kIndexName));
        c = model::load_cutout(path, known_name, height < 0 ? known_height : height,
                               origin.empty() ? known_origin : glm::dvec2{origin[0], origin[1]});
    }
    if (height > 0)
        c.height_m = height;
    if (!origin.empty())
        c.origin = {origin[0], origin[1]};
    if (!name.empty())
        c.name = name;
    return c;
}

} // namespace

void record_and_apply(Document& doc, const Operation& op, const std::string& recipe_file) {
    if (recipe_file.empty()) {
        doc.apply(op);
        return;
    }
    Recipe recipe = std::filesystem::exists(recipe_file) ? read_recipe(recipe_file) : Recipe{};
    record_step(recipe, doc, op);
    doc.apply(op); // before saving the recipe: a refused step is not recorded
    save_recipe(recipe, recipe_file);
}

void add_cutouts_command(CLI::App& app) {
    struct Args {
        std::string output;
        int height = 512;
    };
    auto args = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand(
        "cutouts", "Write the project's own cut-outs (tree, person, lamp) as PNGs with alpha");
    c->add_option("-o,--output", args->output, "The folder to write into")->required();
    c->add_option("--height", args->height, "Picture height in pixels (16 to 4096)");
    c->callback([args] {
        const std::filesystem::path dir(args->output);
        std::error_code ec;
        std::filesystem::create_directories(dir, ec);
        if (ec)
            throw FileError(dir.string(), "cannot create the folder: " + ec.message());
        nlohmann::json index = {{"cutouts", nlohmann::json::array()}};
        for (const std::string& n : model::cutout_art_names()) {
            const model::Cutout cut = model::make_cutout_art(n, args->height);
            const std::string file = n + ".png";
            save_display_image(cut.image, dir / file, true);
            index["cutouts"].push_back({{"file", file},
                                        {"name", cut.name},
                                        {"height_m", cut.height_m},
                                        {"origin", {cut.origin.x, cut.origin.y}}});
            fmt::print("wrote {} ({}x{}, {} m)\n", (dir / file).string(), cut.image.width(),
                       cut.image.height(), cut.height_m);
        }
        std::ofstream out(dir / kIndexName);
        out << index.dump(2) << '\n';
        if (!out)
            throw FileError((dir / kIndexName).string(), "cannot write");
    });
}

void add_paste_command(CLI::App& app) {
    struct Args {
        std::string input, output, cutout, name, record;
        std::vector<double> at, origin, tint, shadow;
        double height = -1, scale = 1, rotate = 0, slide = 0, lift = 0, shadow_strength = 0.6;
        bool flat = false, wall = false, tinted = false, transparent = false;
        LoadFlags load;
    };
    auto args = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand(
        "paste", "Place a cut-out into the model at depth: it hides and is hidden correctly");
    c->add_option("input", args->input, "Any file `info` reads with depth")->required();
    c->add_option("-o,--output", args->output, "PNG/JPEG/TIFF picture, or .epix.exr")->required();
    c->add_option("--cutout", args->cutout,
                  "A picture with alpha (or a key colour at its top-left), or art:tree, "
                  "art:person, art:lamp")
        ->required();
    c->add_option("--at", args->at, "X,Y: the picture pixel it stands on")
        ->delimiter(',')
        ->expected(2)
        ->required();
    c->add_option("--height", args->height, "Real height of the picture in metres");
    c->add_option("--origin", args->origin, "U,V: where it stands, fractions of the picture")
        ->delimiter(',')
        ->expected(2);
    c->add_option("--name", args->name, "The material it becomes (default: the cut-out's name)");
    auto* flat = c->add_flag("--flat", args->flat, "Lie on the surface under the click");
    c->add_flag("--wall", args->wall, "Stand parallel to the wall under the click")->excludes(flat);
    c->add_option("--scale", args->scale, "Multiplies the height");
    c->add_option("--rotate", args->rotate,
                  "Degrees: about the vertical, or in the surface (--flat)");
    c->add_option("--slide", args->slide, "Metres along the wall (--wall)");
    c->add_option("--lift", args->lift, "Metres off the surface (--flat, --wall)");
    c->add_option("--tint", args->tint, "R,G,B: paint its luminance in this colour")
        ->delimiter(',')
        ->expected(3);
    c->add_flag("--transparent", args->transparent, "Change only the material");
    c->add_option("--shadow", args->shadow, "X,Y,Z: world direction towards the sun")
        ->delimiter(',')
        ->expected(3);
    c->add_option("--shadow-strength", args->shadow_strength, "0 to 1");
    c->add_option("--record", args->record, "Append the paste to this recipe (.json)");
    args->load.add_to(*c);
    c->callback([args] {
        if (args->height != -1 && !(args->height > 0))
            throw ParameterError(
                fmt::format("--height must be a positive number of metres, not {}", args->height));
        const model::Cutout cut = cutout_from(args->cutout, args->height, args->origin, args->name);
        Document doc(load_epix(args->input, args->load.finish()));
        attach_geometry(doc);
        Operation op;
        op.kind = OperationKind::PlaceCutout;
        op.cutout = cut;
        op.placement = {.x = float(args->at[0]),
                        .y = float(args->at[1]),
                        .stance = args->flat   ? model::CutoutStance::Flat
                                  : args->wall ? model::CutoutStance::Wall
                                               : model::CutoutStance::Upright,
                        .colour = args->transparent     ? model::CutoutColour::Transparent
                                  : !args->tint.empty() ? model::CutoutColour::Tinted
                                                        : model::CutoutColour::Own,
                        .scale = args->scale,
                        .rotation_deg = args->rotate,
                        .slide_m = args->slide,
                        .lift_m = args->lift,
                        .shadow_strength = float(args->shadow_strength)};
        if (!args->shadow.empty())
            op.placement.shadow_light =
                glm::dvec3{args->shadow[0], args->shadow[1], args->shadow[2]};
        if (!args->tint.empty())
            op.colour.flat = {float(args->tint[0]), float(args->tint[1]), float(args->tint[2]), 1};
        record_and_apply(doc, op, args->record);
        write_document(doc, args->output);
        fmt::print("wrote {} ({} placed at {},{})\n", args->output, cut.name, args->at[0],
                   args->at[1]);
    });
}

} // namespace capriccio::cli
