#pragma once
/// Connects the geometry module to a document, so plane and orientation locks work on it.
#include "capriccio/document/document.h"
#include "capriccio/geometry/geometry.h"

namespace capriccio {

/// Gives the document the plane and orientation ids of `geometry`, derived from its input.
void attach_geometry(Document& document, const Geometry& geometry);

/// Derives the geometry of the document's input (with `options`) and gives the document its
/// plane and orientation ids. Returns the geometry for other uses (inspection, info).
Geometry attach_geometry(Document& document, const GeometryOptions& options = {});

} // namespace capriccio
