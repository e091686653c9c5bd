#pragma once
/// Small file helpers: writing safely, into a temporary sibling renamed into place only when
/// complete (so a crash, a full disk or a kill during a save leaves the old file as it was), and
/// reading small text files with a size limit.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace capriccio {

/// A fresh temporary name beside `path` with the same extension (writers pick the format from
/// it): "dir/name.ext.tmp-123456.ext".
std::filesystem::path temporary_sibling(const std::filesystem::path& path);

/// Finishes a save through `temporary`: renames it onto `path` when `written`, else (or when the
/// rename fails) removes it and throws FileError "`what` (`error` or the rename's reason)".
void commit_temporary(const std::filesystem::path& temporary, const std::filesystem::path& path,
                      bool written, const std::string& what, const std::string& error);

/// Writes `text` (any bytes) to `path` through a temporary sibling, flushed before the rename.
/// Throws FileError (and leaves no temporary behind) when it cannot.
void write_text_file_atomically(const std::filesystem::path& path, std::string_view text);

/// The whole of a text file (a palette, a recipe). Throws FileError when it cannot be read and
/// FormatError when it is larger than `max_bytes` (`what` names the kind of file).
std::string read_text_file(const std::filesystem::path& path, std::uintmax_t max_bytes,
                           const std::string& what);

} // namespace capriccio
