#include "capriccio/io/file_io.h"

#include "capriccio/core/error.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include <fcntl.h>
#include <unistd.h>

namespace capriccio {

std::filesystem::path temporary_sibling(const std::filesystem::path& path) {
    std::random_device rd;
    return path.string() + ".tmp-" + std::to_string(rd()) + path.extension().string();
}

namespace {

/// Flushes `path` (a file or a folder) to the disk; the errno of the failure, or 0.
int sync_to_disk(const std::filesystem::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return errno;
    const int error = ::fsync(fd) == 0 ? 0 : errno;
    ::close(fd);
    return error;
}

} // namespace

void commit_temporary(const std::filesystem::path& temporary, const std::filesystem::path& path,
                      bool written, const std::string& what, const std::string& error) {
    // The new bytes reach the disk before the name moves to them, so that a system crash just
    // after the rename cannot leave an empty file where the old one was.
    const int sync_error = written ? sync_to_disk(temporary) : 0;
    std::error_code ec;
    if (written && sync_error == 0)
        std::filesystem::rename(temporary, path, ec);
    if (!written || sync_error != 0 || ec) {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        const std::string reason = !written          ? error
                                   : sync_error != 0 ? std::strerror(sync_error)
                                                     : ec.message();
        throw FileError(path.string(), what + " (" + reason + ")");
    }
    const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
    (void)sync_to_disk(folder); // the rename itself; the file is whole either way
}

void write_text_file_atomically(const std::filesystem::path& path, std::string_view text) {
    const std::filesystem::path tmp = temporary_sibling(path);
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f)
        throw FileError(path.string(), std::string("cannot write: ") + std::strerror(errno));
    bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    ok = std::fflush(f) == 0 && ok;
    ok = ::fsync(::fileno(f)) == 0 && ok; // on disk before it replaces the old file
    const int error = errno;
    ok = std::fclose(f) == 0 && ok;
    commit_temporary(tmp, path, ok, "cannot write", std::strerror(error));
}

std::string read_text_file(const std::filesystem::path& path, std::uintmax_t max_bytes,
                           const std::string& what) {
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec)
        throw FileError(path.string(), "cannot read the " + what + ": " + ec.message());
    if (size > max_bytes)
        throw FormatError(path.string(), "too large for a " + what);
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in)
        throw FileError(path.string(), "cannot read the " + what);
    return text.str();
}

} // namespace capriccio
