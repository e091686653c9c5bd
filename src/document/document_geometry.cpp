#include "capriccio/document/document_geometry.h"

#include <algorithm>

namespace capriccio {

void attach_geometry(Document& document, const Geometry& g) {
    // Locks read 32-bit keys for every id kind; orientations are stored narrower.
    Plane<std::uint32_t> orientation(g.orientation_id.width(), g.orientation_id.height(), 0u);
    std::copy(g.orientation_id.pixels().begin(), g.orientation_id.pixels().end(),
              orientation.pixels().begin());
    document.set_plane_ids(g.plane_id);
    document.set_orientation_ids(std::move(orientation));
}

Geometry attach_geometry(Document& document, const GeometryOptions& options) {
    Geometry g = derive_geometry(document.input(), options);
    attach_geometry(document, g);
    return g;
}

} // namespace capriccio
