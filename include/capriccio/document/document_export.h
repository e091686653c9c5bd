#pragma once
/// Exports of a document for other programs: PNG (8 or 16 bit), TIFF (8 or 16 bit) and JPEG in
/// sRGB, EXR (scene-linear float with the current depth, materials and normals: an EPix), and
/// layered OpenRaster (.ora: the input render, the checkpoints and the painting as layers, which
/// Krita, GIMP and MyPaint open). Pictures carry the print resolution.
#include <filesystem>

#include "capriccio/document/document.h"
#include "capriccio/document/document_file.h"

namespace capriccio {

struct ExportOptions {
    int bits = 8;            ///< PNG and TIFF: 8 or 16 bits per channel (JPEG is always 8)
    double dpi = 300;        ///< print resolution written into the file, dots per inch, > 0
    int jpeg_quality = 95;   ///< 1 to 100
    bool keep_alpha = false; ///< PNG/TIFF: keep the canvas alpha instead of white paper
};

/// Writes `snapshot` to `path` in the format its extension names (.png, .tif/.tiff, .jpg/.jpeg,
/// .exr, .ora), through a temporary file renamed into place. Throws ParameterError for an
/// unknown extension or bad options, FileError when it cannot write. A snapshot (the copy a
/// background save writes) lets the application export on another thread while painting goes on.
void export_document(const DocumentSnapshot& snapshot, const std::filesystem::path& path,
                     const ExportOptions& options = {});
inline void export_document(const Document& document, const std::filesystem::path& path,
                            const ExportOptions& options = {}) {
    export_document(snapshot_document(document), path, options);
}

} // namespace capriccio
