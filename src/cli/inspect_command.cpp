// `capriccio inspect FILE --show normals|planes|orientations|edges|depth -o OUT.png`: a
// false-colour picture of one derived buffer.
#include "capriccio/geometry/geometry.h"
#include "capriccio/geometry/inspection.h"
#include "commands.h"

#include <fmt/format.h>
#include <memory>

namespace capriccio::cli {

void add_inspect_command(CLI::App& app) {
    struct Args {
        std::string file, show = "normals", output;
        LoadFlags load;
    };
    auto args = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand("inspect", "Write a false-colour picture of what the depth "
                                                "tells: normals, planes, orientations, edges");
    c->add_option("file", args->file, "EPix, EXR, or colour image (with --depth)")->required();
    c->add_option("--show", args->show, "normals, planes, orientations, edges or depth");
    c->add_option("-o,--output", args->output, "The PNG to write")->required();
    args->load.add_to(*c);
    c->callback([args] {
        const InspectionView view = parse_inspection_view(args->show);
        const EPix e = load_epix(args->file, args->load.finish());
        const Geometry g = derive_geometry(e);
        write_inspection_png(inspection_image(e, g, view), args->output);
        fmt::print("wrote {} ({} of {}x{}: {} planes, {} orientations)\n", args->output, args->show,
                   e.width(), e.height(), g.planes.size() - 1, g.orientations.size() - 1);
    });
}

} // namespace capriccio::cli
