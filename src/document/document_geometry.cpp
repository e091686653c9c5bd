#include "capriccio/document/document_geometry.h"

namespace capriccio {

Geometry attach_geometry(Document& document, const GeometryOptions& options) {
    Geometry g = derive_geometry(document.input(), options);
    // Locks read 32-bit keys for every id kind; orientations are stored narrower.
    Plane<std::uint32_t> orientation(g.orientation_id.width(), g.orientation_id.height(), 0u);
    for (std::size_t i = 0; i < orientation.size(); ++i)
        orientation.pixels()[i] = g.orientation_id.pixels()[i];
    document.set_plane_ids(g.plane_id);
    document.set_orientation_ids(std::move(orientation));
    return g;
}

} // namespace capriccio
