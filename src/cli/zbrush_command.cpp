// `capriccio zbrush IN -o OUT --mode extend|plane|background --stroke X,Y,...`: the z-buffer
// brush, which paints depth: extends a plane, lays in a new one, or demolishes to the sky.
#include "capriccio/core/error.h"
#include "capriccio/document/document.h"
#include "capriccio/document/document_geometry.h"
#include "capriccio/io/epix_file.h"
#include "capriccio/io/image_export.h"
#include "capriccio/model/depth_brush.h"
#include "commands.h"

#include <fmt/format.h>
#include <memory>

namespace capriccio::cli {

void add_zbrush_command(CLI::App& app) {
    struct Args {
        std::string input, output, mode = "extend", material, exposed = "keep", record;
        std::vector<double> stroke, points;
        double radius = 8;
        LoadFlags load;
    };
    auto args = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand(
        "zbrush", "Paint depth: extend a plane, lay in a new plane, or demolish to the sky");
    c->add_option("input", args->input, "Any file `info` reads with depth")->required();
    c->add_option("-o,--output", args->output, "PNG/JPEG/TIFF picture, or .epix.exr")->required();
    c->add_option("--mode", args->mode, "extend, plane (new plane) or background (demolish)");
    c->add_option("--stroke", args->stroke, "X0,Y0,X1,Y1,...: the brush's path in pixels")
        ->delimiter(',')
        ->required();
    c->add_option("--radius", args->radius, "Brush radius in pixels");
    c->add_option("--points", args->points,
                  "plane: X,Y three times (the plane through them) or twice (a vertical plane "
                  "through two ground points)")
        ->delimiter(',');
    c->add_option("--material", args->material, "The material written (default: the plane's)");
    c->add_option("--exposed", args->exposed,
                  "background: colour of demolished pixels, keep or background (the sky)");
    c->add_option("--record", args->record, "Append the stroke to this recipe (.json)");
    args->load.add_to(*c);
    c->callback([args] {
        model::DepthStrokeSpec spec;
        if (args->mode == "extend")
            spec.mode = model::DepthBrushMode::ExtendPlane;
        else if (args->mode == "plane")
            spec.mode = model::DepthBrushMode::NewPlane;
        else if (args->mode == "background")
            spec.mode = model::DepthBrushMode::Background;
        else
            throw ParameterError(
                fmt::format("--mode: unknown '{}' (extend, plane, background)", args->mode));
        if (args->exposed == "keep")
            spec.exposed = model::ExposedColour::Keep;
        else if (args->exposed == "background")
            spec.exposed = model::ExposedColour::Background;
        else
            throw ParameterError(
                fmt::format("--exposed: unknown '{}' (keep, background)", args->exposed));
        if (args->stroke.empty() || args->stroke.size() % 2 != 0)
            throw ParameterError("--stroke needs X,Y pairs");
        if (args->points.size() % 2 != 0)
            throw ParameterError("--points needs X,Y pairs");
        for (std::size_t i = 0; i < args->points.size(); i += 2)
            spec.plane_points.push_back({args->points[i], args->points[i + 1]});
        spec.radius = float(args->radius);
        spec.material = args->material;
        Operation op;
        op.kind = OperationKind::DepthStroke;
        op.depth_stroke = spec;
        for (std::size_t i = 0; i < args->stroke.size(); i += 2)
            op.samples.push_back({.x = float(args->stroke[i]), .y = float(args->stroke[i + 1])});
        Document doc(load_epix(args->input, args->load.finish()));
        attach_geometry(doc);
        record_and_apply(doc, op, args->record);
        write_document(doc, args->output);
        fmt::print("wrote {} ({} stroke of {} samples)\n", args->output, args->mode,
                   op.samples.size());
    });
}

} // namespace capriccio::cli
