#pragma once
/// The document file, `*.capriccio`: one zip archive holding the input EPix, the current canvas
/// with the depth and material as modelled, the checkpoints and the history as operations, so
/// that undo survives a save and a reopen. Format: docs/document-format.md.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "capriccio/core/epix.h"
#include "capriccio/document/document.h"

namespace capriccio {

/// Current version of the document format, `capriccio_document` in document.json.
inline constexpr int kDocumentFormatVersion = 1;

/// Which journal a saved document has taken in (autosave, document_journal.h): the journal's id
/// and how many of its events the save covers. Empty id: none.
struct JournalMark {
    std::string id;
    std::uint64_t events = 0;
};

/// Everything a save writes, taken out of a document so that the writing can run on another
/// thread while the document goes on changing. What the document never changes (its input, its
/// checkpoints) is shared, not copied, so that taking it holds up painting as little as can be.
struct DocumentSnapshot {
    std::shared_ptr<const EPix> input;
    Plane<Rgba> canvas;
    /// The model where it differs from the input's (modelling changed it); else empty.
    std::optional<Plane<float>> depth;
    std::optional<Plane<std::uint32_t>> material;
    std::optional<Plane<glm::vec3>> normal;
    IdTable materials;
    bool geometry = false; ///< the input's geometry was attached (derived again on open)
    std::vector<Operation> operations; ///< the applied ones, then the undone ones (redo order)
    std::size_t applied = 0;
    std::map<std::string, std::shared_ptr<const Plane<Rgba>>> checkpoints;
    JournalMark journal;
};

/// The snapshot of `document`: copies the canvas, and the depth, material and normals only
/// where modelling changed them.
DocumentSnapshot snapshot_document(const Document& document, JournalMark journal = {});

/// The model a snapshot holds as one EPix (the input with the canvas as its colour and the
/// current depth, material and normals), as Document::model_epix(true) gives it.
EPix current_epix(const DocumentSnapshot& snapshot);

/// Writes `snapshot` to `path` through a temporary sibling renamed into place (an existing file
/// is never left half-written). Returns the new file's generation (a random id recorded in it).
/// Throws FileError, or ParameterError for what the format cannot hold.
std::string save_document(const DocumentSnapshot& snapshot, const std::filesystem::path& path);
inline std::string save_document(const Document& document, const std::filesystem::path& path) {
    return save_document(snapshot_document(document), path);
}

/// What open_document read besides the document.
struct DocumentFileInfo {
    std::string generation;
    JournalMark journal;
};

struct OpenOptions {
    DocumentSettings settings;
    /// Also read the saved canvas, depth and material and check the replayed history makes
    /// them exactly (FormatError when not).
    bool verify = false;
};

/// Opens a document file: the input, the history replayed (undo and redo as they were saved).
/// Throws FileError or FormatError with one line naming the file and what is wrong.
std::unique_ptr<Document> open_document(const std::filesystem::path& path,
                                        const OpenOptions& options = {},
                                        DocumentFileInfo* info = nullptr);

/// True when `path` is a zip archive whose first entry is the Capriccio mimetype.
bool is_document_file(const std::filesystem::path& path);

/// "a/b/city.epix.exr" -> "a/b/city": the name without the extensions a picture or a document
/// carries (.exr .epix .capriccio .png .tif .tiff .jpg .jpeg), to name what is made from it.
std::filesystem::path without_picture_extensions(std::filesystem::path path);

} // namespace capriccio
