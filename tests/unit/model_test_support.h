#pragma once
// Helpers for the modelling tests: solid test cut-outs, placing them, and reading back which
// pixels a material owns.
#include <cmath>
#include <string>

#include "capriccio/document/document.h"
#include "capriccio/model/cutout.h"
#include "capriccio/model/document_view.h"
#include "effect_test_support.h"

namespace capriccio::test {

/// An opaque rectangle `width_px × height_px` that is `height_m` tall, standing on its bottom
/// centre.
inline model::Cutout solid_cutout(const std::string& name, int width_px, int height_px,
                                  double height_m, Rgba colour = {0.8f, 0.2f, 0.1f, 1}) {
    return {.name = name,
            .source = "test",
            .image = Plane<Rgba>(width_px, height_px, colour),
            .origin = {0.5, 1.0},
            .height_m = height_m};
}

inline Operation place(const model::Cutout& cutout, float x, float y,
                       model::CutoutStance stance = model::CutoutStance::Upright) {
    Operation op;
    op.kind = OperationKind::PlaceCutout;
    op.cutout = cutout;
    op.placement = {.x = x, .y = y, .stance = stance};
    return op;
}

/// True where the surface is the ground of the sample scenes.
inline bool is_ground(const Document& doc, int x, int y) {
    const std::uint32_t m = doc.material().at(x, y);
    if (m == 0)
        return false;
    const std::string& n = doc.materials().entry(m).name;
    return n == "Ground" || n == "Paving" || n == "Street";
}

inline int count_material(const Document& doc, std::uint32_t id) {
    int n = 0;
    for (std::uint32_t m : doc.material().pixels())
        n += m == id;
    return n;
}

} // namespace capriccio::test
