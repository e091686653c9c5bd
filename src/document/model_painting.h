#pragma once
// A modelling operation under way (a cut-out, or a z-buffer stroke that may still grow): the
// material table before it, the before-images of the tiles it writes, what it writes and where
// it wrote. Internal to src/document (document.cpp and document_model.cpp).
#include "capriccio/document/document.h"
#include "capriccio/document/tile_snapshot.h"
#include "capriccio/model/depth_brush.h"

namespace capriccio {

struct Document::ModelPainting {
    ModelPainting(Document& d, const std::vector<int>& plane_ids)
        : materials_before(d.m_materials),
          recorder(d.planes_of(plane_ids), plane_ids, &d.m_tile_pool) {}

    IdTable materials_before;
    TileRecorder recorder;
    std::uint32_t material = 0;  ///< the material id the operation names (0: none)
    model::DepthStrokeFill fill; ///< z-buffer strokes
    Rect changed;                ///< the union of what the pieces wrote
};

} // namespace capriccio
