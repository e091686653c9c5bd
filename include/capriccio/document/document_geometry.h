#pragma once
/// Connects the geometry module to a document, so plane and orientation locks work on it.
#include <memory>

#include "capriccio/document/document.h"
#include "capriccio/geometry/geometry.h"

namespace capriccio {

/// Gives the document `geometry` (derived from its input) and its plane and orientation ids.
void attach_geometry(Document& document, std::shared_ptr<const Geometry> geometry);

/// Derives the geometry of the document's input (with `options`) and attaches it. Returns it
/// for other uses (inspection, info); the document keeps a reference.
std::shared_ptr<const Geometry> attach_geometry(Document& document,
                                                const GeometryOptions& options = {});

} // namespace capriccio
