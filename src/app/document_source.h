#pragma once
/// Where a document comes from, and how it is made on a worker thread.
#include <cstdint>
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
    /// A document file (.capriccio): its generation, which its autosave journal begins from.
    bool document_file = false;
    std::string generation{};
    /// The work an autosave journal beside the file holds beyond the file (a session that did
    /// not close cleanly): the document it recovers, with the events replayed. Null when there
    /// is no journal or it holds nothing new.
    std::shared_ptr<Document> recovered{};
    std::uint64_t recovered_events = 0;
    bool recovered_damaged = false; ///< the journal's last line was cut short (and is lost)
    std::string recovery_error{};   ///< why a journal beside the file could not be read
};

/// Loads or renders `source` into a new Document (a .capriccio document with its history), and
/// reads the autosave journal beside a file. Throws capriccio::Error (FileError,
/// FormatError, LimitError, ParameterError) with one line. Thread-safe.
OpenedDocument open_document(const DocumentSource& source);

/// Derives the geometry of `document`'s input. Reads only the input, which a Document never
/// changes, so it may run while the UI thread paints on the same document.
Geometry derive_document_geometry(const Document& document);

} // namespace capriccio::app
