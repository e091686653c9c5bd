#include "capriccio/io/atomic_file.h"

#include "capriccio/core/error.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>

#include <unistd.h>

namespace capriccio {

std::filesystem::path temporary_sibling(const std::filesystem::path& path) {
    std::random_device rd;
    return path.string() + ".tmp-" + std::to_string(rd()) + path.extension().string();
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
    std::error_code ec;
    if (ok)
        std::filesystem::rename(tmp, path, ec);
    if (!ok || ec) {
        std::filesystem::remove(tmp, ec);
        throw FileError(path.string(),
                        std::string("cannot write: ") + (ok ? ec.message() : std::strerror(error)));
    }
}

} // namespace capriccio
