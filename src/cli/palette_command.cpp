// `capriccio palette FILE [--merge OTHER ... -o OUT]`: checks and lists a brush palette, or
// merges palettes into a new file.
#include "capriccio/document/palette.h"
#include "commands.h"

#include <fmt/format.h>
#include <memory>

namespace capriccio::cli {

void add_palette_command(CLI::App& app) {
    struct Args {
        std::string file, output;
        std::vector<std::string> merge;
    };
    auto args = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand("palette", "Check and list a brush palette, or merge some");
    c->add_option("file", args->file, "A palette (.json)")->required();
    c->add_option("--merge", args->merge, "Palettes to merge into FILE's presets (repeatable)");
    c->add_option("-o,--output", args->output, "Where to write the merged palette");
    c->callback([args] {
        if (!args->merge.empty() && args->output.empty())
            throw ParameterError("--merge needs -o OUT (the inputs are never overwritten)");
        PaletteRead read = read_palette(args->file);
        std::vector<std::string> warnings = read.warnings;
        for (const std::string& other : args->merge) {
            PaletteRead o = read_palette(other);
            warnings.insert(warnings.end(), o.warnings.begin(), o.warnings.end());
            read.palette = merge_palettes(read.palette, o.palette);
        }
        for (const std::string& w : warnings)
            fmt::print(stderr, "warning: {}\n", w);
        if (!args->output.empty()) {
            save_palette(read.palette, args->output);
            fmt::print("wrote {} ({} presets)\n", args->output, read.palette.presets.size());
            return;
        }
        fmt::print("{}: {} presets\n", read.palette.name, read.palette.presets.size());
        for (const ToolPreset& p : read.palette.presets)
            fmt::print("  {:<28} {:<16} {:<9} {}\n", p.name, p.effect,
                       paint::paint_mode_name(p.paint.mode), p.help);
    });
}

} // namespace capriccio::cli
