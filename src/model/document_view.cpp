#include "capriccio/model/document_view.h"

namespace capriccio::model {

ModelView model_view(const Document& document) noexcept {
    return {document.input().camera, document.input().units,
            document.canvas(),       document.depth(),
            document.material(),     document.normal() ? &*document.normal() : nullptr,
            document.geometry()};
}

} // namespace capriccio::model
