#include "document_source.h"

#include "capriccio/core/error.h"
#include "capriccio/document/document_file.h"
#include "capriccio/document/document_journal.h"
#include "capriccio/io/load.h"
#include "capriccio/samples/sample_scenes.h"

#include <utility>

namespace capriccio::app {

std::string DocumentSource::label() const {
    return path.empty() ? sample + " (built-in sample)" : path.filename().string();
}

namespace {

/// Painting is the interactive path: strokes and fills use every core (the pixels do not depend
/// on the thread count).
constexpr DocumentSettings kSettings{.threads = 0};

} // namespace

OpenedDocument open_document(const DocumentSource& source) {
    OpenedDocument opened{.source = source};
    if (source.path.empty()) {
        opened.document = std::make_shared<Document>(
            render_sample_scene(source.sample, {.width = kSampleWidth, .height = kSampleHeight}),
            kSettings);
        return opened;
    }
    if (is_document_file(source.path)) {
        DocumentFileInfo info;
        opened.document = ::capriccio::open_document(source.path, {.settings = kSettings}, &info);
        opened.document_file = true;
        opened.generation = info.generation;
    } else {
        LoadResult r = load(source.path);
        opened.document = std::make_shared<Document>(std::move(r.epix), kSettings);
        opened.warnings = std::move(r.report.warnings);
    }
    const std::filesystem::path journal = journal_path(source.path);
    std::error_code ec;
    if (std::filesystem::exists(journal, ec)) {
        try {
            RecoveredDocument r = recover_journal(journal, kSettings);
            if (r.events > 0) {
                opened.recovered = std::move(r.document);
                opened.recovered_events = r.events;
                opened.recovered_damaged = r.damaged_tail;
            }
        } catch (const Error& e) {
            opened.recovery_error = e.what();
        }
    }
    return opened;
}

Geometry derive_document_geometry(const Document& document) {
    return derive_geometry(document.input());
}

} // namespace capriccio::app
