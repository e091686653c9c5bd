// `capriccio apply INPUT RECIPE... -o OUTPUT`: replays recipes headless, one after another, on
// one image or on a sequence of frames (`frame.%04d.epix.exr` → `out.%04d.png`); `--each DIR`
// keeps the picture after each recipe (the steps of a walkthrough).
#include "capriccio/core/error.h"
#include "capriccio/document/document.h"
#include "capriccio/document/document_file.h"
#include "capriccio/document/document_geometry.h"
#include "capriccio/document/recipe.h"
#include "capriccio/io/epix_file.h"
#include "capriccio/io/image_export.h"
#include "commands.h"

#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <memory>
#include <unistd.h>

namespace capriccio::cli {
namespace {

bool is_sequence(const std::string& pattern) {
    return pattern.find("%0") != std::string::npos;
}

/// `pattern` with its %0Nd replaced by `frame`.
std::string frame_path(const std::string& pattern, int frame) {
    const std::size_t at = pattern.find("%0");
    const std::size_t end = pattern.find('d', at);
    if (end == std::string::npos || end - at > 3)
        throw ParameterError("a sequence pattern needs %0Nd (e.g. frame.%04d.epix.exr)");
    const int digits = std::stoi(pattern.substr(at + 2, end - at - 2));
    return pattern.substr(0, at) + fmt::format("{:0{}d}", frame, digits) + pattern.substr(end + 1);
}

/// A progress bar on a terminal, nothing when the output is a file or a pipe.
void show_progress(const std::string& label, std::size_t done, std::size_t total) {
    if (!::isatty(::fileno(stderr)) || total == 0)
        return;
    const int width = 30, filled = int(width * done / total);
    fmt::print(stderr, "\r{} [{}{}] {}/{}", label, std::string(std::size_t(filled), '#'),
               std::string(std::size_t(width - filled), '.'), done, total);
    if (done == total)
        fmt::print(stderr, "\n");
}

} // namespace

void add_apply_command(CLI::App& app) {
    struct Args {
        std::string input, output, anchor = "image", each;
        std::vector<std::string> recipes;
        int first = 1;
        LoadFlags load;
    };
    auto args = std::make_shared<Args>();
    CLI::App* c =
        app.add_subcommand("apply", "Replay recipes, one after another, on an image or a sequence");
    c->add_option("input", args->input,
                  "An image with depth, a document (.capriccio), or a pattern frame.%04d.epix.exr")
        ->required();
    c->add_option("recipes", args->recipes, "The recipes (.json), applied in this order")
        ->required();
    c->add_option("-o,--output", args->output,
                  "PNG/JPEG/TIFF, .epix.exr or .capriccio (a pattern for sequences)")
        ->required();
    c->add_option("--anchor", args->anchor,
                  "image: strokes by position, fills by material name (the same view); world: "
                  "by their 3D points (another camera)");
    c->add_option("--first", args->first, "The first frame number of a sequence");
    c->add_option("--each", args->each,
                  "A folder: writes the picture after each recipe there, as RECIPE-NAME.png");
    args->load.add_to(*c);
    c->callback([args] {
        if (args->anchor != "image" && args->anchor != "world")
            throw ParameterError("--anchor must be image or world");
        const RecipeAnchor anchor =
            args->anchor == "world" ? RecipeAnchor::World : RecipeAnchor::Image;
        std::vector<Recipe> recipes;
        std::size_t steps = 0;
        for (const std::string& file : args->recipes) {
            std::vector<std::string> warnings;
            recipes.push_back(read_recipe(file, &warnings));
            steps += recipes.back().steps.size();
            for (const std::string& w : warnings)
                fmt::print(stderr, "warning: {}\n", w);
        }
        if (!args->each.empty() && is_sequence(args->input))
            throw ParameterError("--each keeps the steps of one image, not of a sequence");
        const LoadOptions options = args->load.finish();
        auto run = [&](const std::string& in, const std::string& out) {
            // A document goes on from its history; an image starts one.
            std::unique_ptr<Document> opened;
            if (is_document_file(in)) {
                opened = open_document(in);
            } else {
                opened = std::make_unique<Document>(load_epix(in, options));
                attach_geometry(*opened);
            }
            Document& doc = *opened;
            std::size_t before = 0;
            for (std::size_t r = 0; r < recipes.size(); ++r) {
                apply_recipe(recipes[r], doc, anchor, [&](std::size_t done, std::size_t) {
                    show_progress(std::filesystem::path(in).filename().string(), before + done,
                                  steps);
                });
                before += recipes[r].steps.size();
                if (!args->each.empty()) {
                    std::filesystem::create_directories(args->each);
                    const std::string name =
                        std::filesystem::path(args->recipes[r]).stem().string() + ".png";
                    write_document(doc, (std::filesystem::path(args->each) / name).string());
                }
            }
            write_document(doc, out);
            fmt::print("wrote {} ({} steps)\n", out, steps);
        };
        if (!is_sequence(args->input)) {
            run(args->input, args->output);
            return;
        }
        if (!is_sequence(args->output))
            throw ParameterError("a sequence needs an output pattern too (out.%04d.png)");
        int frames = 0;
        for (int f = args->first; std::filesystem::exists(frame_path(args->input, f));
             ++f, ++frames)
            run(frame_path(args->input, f), frame_path(args->output, f));
        if (frames == 0)
            throw FileError(frame_path(args->input, args->first), "no such frame");
    });
}

} // namespace capriccio::cli
