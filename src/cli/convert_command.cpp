// `capriccio convert IN -o OUT.epix.exr`: import anything `load` reads into a native EPix file.
#include "capriccio/io/epix_file.h"
#include "commands.h"

#include <fmt/format.h>
#include <memory>

namespace capriccio::cli {

void add_convert_command(CLI::App& app) {
    struct Args {
        std::string input, output;
        LoadFlags load;
    };
    auto args = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand("convert", "Import a file into a native .epix.exr");
    c->add_option("input", args->input, "EXR from a renderer, or a colour image with --depth")
        ->required();
    c->add_option("-o,--output", args->output, "The .epix.exr to write")->required();
    args->load.add_to(*c);
    c->callback([args] {
        const LoadResult r = load(args->input, args->load.finish());
        for (const auto& w : r.report.warnings)
            fmt::print(stderr, "capriccio: warning: {}\n", w);
        save_epix(r.epix, args->output);
        fmt::print("wrote {} ({}x{}, {} materials)\n", args->output, r.epix.width(),
                   r.epix.height(), r.epix.materials.size());
    });
}

} // namespace capriccio::cli
