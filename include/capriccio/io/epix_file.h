#pragma once
/// The native EPix file, `*.epix.exr`: an OpenEXR profile specified in docs/epix-format.md.
#include <filesystem>

#include "capriccio/core/epix.h"
#include "capriccio/io/load.h"

namespace capriccio {

/// Current version of the profile, written as `epix/version`.
inline constexpr int kEpixFormatVersion = 1;
/// Depth written for "no surface" (+inf in memory), as Cycles does.
inline constexpr float kEpixBackgroundDepth = 1e10f;

/// Writes `epix` to `path` through a temporary file renamed into place, so an existing file is
/// never left half-written. Throws FileError when the folder is not writable or the disk full.
void save_epix(const EPix& epix, const std::filesystem::path& path);

/// True when `path` is an OpenEXR file carrying the `epix/version` attribute.
bool is_epix_file(const std::filesystem::path& path);

namespace io {
class ExrReader;
/// Reads an EPix file already opened as `exr` (is_epix_file was true).
LoadResult read_epix_file(ExrReader& exr);
} // namespace io

} // namespace capriccio
