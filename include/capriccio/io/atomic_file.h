#pragma once
/// Writing files safely: into a temporary sibling, renamed into place only when complete, so a
/// crash, a full disk or a kill during a save leaves the old file as it was.
#include <filesystem>
#include <string>
#include <string_view>

namespace capriccio {

/// A fresh temporary name beside `path` with the same extension (writers pick the format from
/// it): "dir/name.ext.tmp-123456.ext".
std::filesystem::path temporary_sibling(const std::filesystem::path& path);

/// Writes `text` to `path` through a temporary sibling, flushed before the rename. Throws
/// FileError (and leaves no temporary behind) when it cannot.
void write_text_file_atomically(const std::filesystem::path& path, std::string_view text);

} // namespace capriccio
