#pragma once
/// The model of a document as the modelling functions read it (for the live preview of a
/// cut-out, or to check a placement before committing it).
#include "capriccio/document/document.h"
#include "capriccio/model/model_target.h"

namespace capriccio::model {

/// A read-only view of `document`'s current colour, depth, material, normals and geometry; valid
/// until the document next changes.
ModelView model_view(const Document& document) noexcept;

} // namespace capriccio::model
