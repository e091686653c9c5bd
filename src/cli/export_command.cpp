// `capriccio export IN -o OUT.png`: the picture as a person sees it, 8-bit sRGB.
#include "capriccio/io/image_export.h"
#include "commands.h"

#include <fmt/format.h>
#include <memory>

namespace capriccio::cli {

void add_export_command(CLI::App& app) {
    struct Args {
        std::string input, output;
        bool alpha = false;
        LoadFlags load;
    };
    auto args = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand("export", "Write the colour as an 8-bit sRGB picture");
    c->add_option("input", args->input, "Any file `info` reads")->required();
    c->add_option("-o,--output", args->output, "PNG, JPEG or TIFF to write")->required();
    c->add_flag("--alpha", args->alpha, "Keep alpha instead of compositing over white");
    args->load.add_to(*c);
    c->callback([args] {
        LoadOptions options = args->load.finish();
        options.strict = false; // a picture needs no depth
        const LoadResult r = load(args->input, options);
        save_display_image(r.epix.colour, args->output, args->alpha);
        fmt::print("wrote {} ({}x{})\n", args->output, r.epix.width(), r.epix.height());
    });
}

} // namespace capriccio::cli
