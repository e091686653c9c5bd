#include "capriccio/io/file_io.h"

#include "capriccio/core/error.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include <unistd.h>

namespace capriccio {

std::filesystem::path temporary_sibling(const std::filesystem::path& path) {
    std::random_device rd;
    return path.string() + ".tmp-" + std::to_string(rd()) + path.extension().string();
}

void commit_temporary(const std::filesystem::path& temporary, const std::filesystem::path& path,
                      bool written, const std::string& what, const std::string& error) {
    std::error_code ec;
    if (written)
        std::filesystem::rename(temporary, path, ec);
    if (!written || ec) {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        throw FileError(path.string(), what + " (" + (written ? ec.message() : error) + ")");
    }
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
