#include "document_source.h"

#include "capriccio/io/load.h"
#include "capriccio/samples/sample_scenes.h"

#include <utility>

namespace capriccio::app {

std::string DocumentSource::label() const {
    return path.empty() ? sample + " (built-in sample)" : path.filename().string();
}

OpenedDocument open_document(const DocumentSource& source) {
    OpenedDocument opened{.source = source};
    EPix epix;
    if (source.path.empty()) {
        epix = render_sample_scene(source.sample, {.width = kSampleWidth, .height = kSampleHeight});
    } else {
        LoadResult r = load(source.path);
        epix = std::move(r.epix);
        opened.warnings = std::move(r.report.warnings);
    }
    opened.document = std::make_shared<Document>(std::move(epix));
    return opened;
}

Geometry derive_document_geometry(const Document& document) {
    return derive_geometry(document.input());
}

} // namespace capriccio::app
