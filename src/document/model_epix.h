#pragma once
// The one rule for putting a document's model together as an EPix, shared by the live document
// (Document::model_epix) and the snapshot a background save writes (current_epix). Internal to
// src/document.
#include "capriccio/core/epix.h"

namespace capriccio::document_detail {

/// What replaces the input's own planes; a null plane keeps the input's.
struct ModelParts {
    const Plane<Rgba>* colour = nullptr;
    const Plane<float>* depth = nullptr;
    const Plane<std::uint32_t>* material = nullptr;
    const Plane<glm::vec3>* normal = nullptr;
    const IdTable* materials = nullptr;
};

/// The input with `parts` in place of its planes. The material coverage (Cryptomatte) describes
/// the input's materials, so it is dropped once modelling has changed them.
inline EPix model_epix(const EPix& input, const ModelParts& parts) {
    EPix e = input;
    if (parts.colour)
        e.colour = *parts.colour;
    if (parts.depth)
        e.depth = *parts.depth;
    if (parts.material)
        e.material = *parts.material;
    if (parts.normal)
        e.normal = *parts.normal;
    if (parts.materials && *parts.materials != input.materials) {
        e.materials = *parts.materials;
        e.material_coverage.reset();
    }
    return e;
}

} // namespace capriccio::document_detail
