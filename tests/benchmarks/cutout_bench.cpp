// Placing a cut-out at depth (a tree on the street, hidden behind what is nearer, with its depth,
// normal and material written) at 1920 × 1080 and 3840 × 2160, against OpenImageIO resizing the
// same picture to the same on-screen size and compositing it over the canvas (ImageBufAlgo
// resize + over), which knows nothing of depth.
#include "bench_support.h"
#include "capriccio/document/document.h"
#include "capriccio/model/cutout.h"
#include "capriccio/model/cutout_art.h"
#include "capriccio/model/document_view.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

using namespace capriccio;

namespace {

void BM_PlaceCutout(benchmark::State& state) {
    const EPix& e = bench::city(state);
    Document doc(e);
    Operation op;
    op.kind = OperationKind::PlaceCutout;
    op.cutout = model::make_cutout_art("tree", 512);
    op.cutout.height_m = 9;
    // On the street near the bottom edge, left of the avenue.
    op.placement = {.x = float(e.width()) * 0.42f, .y = float(e.height()) * 0.9f};
    const Rect r = model::cutout_frame(model::model_view(doc), op.cutout, op.placement).bounds;

    const Plane<Rgba>& art = op.cutout.image;
    OIIO::ImageBuf picture(OIIO::ImageSpec(art.width(), art.height(), 4, OIIO::TypeDesc::FLOAT));
    picture.set_pixels(picture.roi(), OIIO::TypeDesc::FLOAT, art.data());
    OIIO::ImageBuf canvas(OIIO::ImageSpec(e.width(), e.height(), 4, OIIO::TypeDesc::FLOAT));
    canvas.set_pixels(canvas.roi(), OIIO::TypeDesc::FLOAT, e.colour.data());
    const OIIO::ROI at(r.x0, r.x1, r.y0, r.y1);
    OIIO::ImageBuf sized, under, over;
    bench::time_against(
        state,
        {.name = "OIIO resize + over",
         .run =
             [&] {
                 sized.reset(OIIO::ImageSpec(r.width(), r.height(), 4, OIIO::TypeDesc::FLOAT));
                 OIIO::ImageBufAlgo::resize(sized, picture);
                 sized.set_origin(r.x0, r.y0);
                 OIIO::ImageBufAlgo::over(over, sized, canvas, at);
             },
         .copy_bytes = std::size_t(r.width()) * std::size_t(r.height()) * sizeof(Rgba)},
        [&] { doc.apply(op); }, [&] { doc.undo(); });
    state.SetLabel("tree " + std::to_string(r.width()) + "x" + std::to_string(r.height()) +
                   " px; vs OIIO resize + over");
}
BENCHMARK(BM_PlaceCutout)->Apply(bench::hd_and_uhd)->UseManualTime()->Unit(benchmark::kMillisecond);

} // namespace
