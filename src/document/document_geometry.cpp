#include "capriccio/document/document_geometry.h"

#include <algorithm>

namespace capriccio {

void attach_geometry(Document& document, std::shared_ptr<const Geometry> geometry) {
    const Geometry& g = *geometry;
    // Locks read 32-bit keys for every id kind; orientations are stored narrower.
    Plane<std::uint32_t> orientation(g.orientation_id.width(), g.orientation_id.height(), 0u);
    std::copy(g.orientation_id.pixels().begin(), g.orientation_id.pixels().end(),
              orientation.pixels().begin());
    document.set_plane_ids(g.plane_id);
    document.set_orientation_ids(std::move(orientation));
    document.set_geometry(std::move(geometry));
}

std::shared_ptr<const Geometry> attach_geometry(Document& document,
                                                const GeometryOptions& options) {
    auto g = std::make_shared<const Geometry>(derive_geometry(document.input(), options));
    attach_geometry(document, g);
    return g;
}

} // namespace capriccio
