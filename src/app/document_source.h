#pragma once
/// Where a document comes from, and how it is made on a worker thread.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "capriccio/document/document.h"
#include "capriccio/geometry/geometry.h"

namespace capriccio::app {

/// A file to load, or a built-in sample scene.
struct DocumentSource {
    std::filesystem::path path{}; ///< empty for a sample
    std::string sample{};         ///< sample scene name when `path` is empty
    /// "city (built-in sample)" or the file name, for the title bar and messages.
    std::string label() const;
};

/// The built-in sample's size: the one `capriccio sample` writes by default.
inline constexpr int kSampleWidth = 960, kSampleHeight = 600;

struct OpenedDocument {
    std::shared_ptr<Document> document{};
    DocumentSource source{};
    std::vector<std::string> warnings{}; ///< what the loader reported (defaults used, NaN depth)
};

/// Loads or renders `source` into a new Document. Throws capriccio::Error (FileError,
/// FormatError, LimitError, ParameterError) with one line. Thread-safe.
OpenedDocument open_document(const DocumentSource& source);

/// Derives the geometry of `document`'s input. Reads only the input, which a Document never
/// changes, so it may run while the UI thread paints on the same document.
Geometry derive_document_geometry(const Document& document);

} // namespace capriccio::app
