// `capriccio sample NAME -o FILE.epix.exr`: the built-in analytic scenes.
#include "capriccio/io/epix_file.h"
#include "capriccio/samples/sample_scenes.h"
#include "commands.h"

#include <fmt/format.h>
#include <memory>

namespace capriccio::cli {

void add_sample_command(CLI::App& app) {
    struct Args {
        std::string name, output;
        std::vector<int> size;
        bool ortho = false;
        std::uint32_t seed = 1;
    };
    auto args = std::make_shared<Args>();
    std::string names;
    for (const auto& n : sample_scene_names())
        names += (names.empty() ? "" : ", ") + n;
    CLI::App* c = app.add_subcommand("sample", "Generate a sample scene of exactly known geometry");
    c->add_option("name", args->name, "One of: " + names)->required();
    c->add_option("-o,--output", args->output, "The .epix.exr to write")->required();
    c->add_option("--size", args->size, "WIDTH,HEIGHT in pixels")->delimiter(',')->expected(2);
    c->add_flag("--ortho", args->ortho, "Orthographic instead of perspective");
    c->add_option("--seed", args->seed, "Seed for the scene's variations");
    c->callback([args] {
        SampleOptions o;
        if (!args->size.empty()) {
            o.width = args->size[0];
            o.height = args->size[1];
        }
        o.orthographic = args->ortho;
        o.seed = args->seed;
        const EPix e = render_sample_scene(args->name, o);
        save_epix(e, args->output);
        fmt::print("wrote {} ({}x{}, {} materials)\n", args->output, e.width(), e.height(),
                   e.materials.size());
    });
}

} // namespace capriccio::cli
