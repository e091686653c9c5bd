#include "capriccio/document/document_geometry.h"

#include <algorithm>

namespace capriccio {

void attach_geometry(Document& document, std::shared_ptr<const Geometry> geometry) {
    const Geometry& g = *geometry;
    document.set_plane_ids(g.plane_id);
    document.set_orientation_ids(orientation_ids(g));
    document.set_geometry(std::move(geometry));
}

std::shared_ptr<const Geometry> attach_geometry(Document& document,
                                                const GeometryOptions& options) {
    auto g = std::make_shared<const Geometry>(derive_geometry(document.input(), options));
    attach_geometry(document, g);
    return g;
}

} // namespace capriccio
