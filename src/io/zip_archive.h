#pragma once
// A small zip archive writer and reader (the container of documents and OpenRaster files):
// entries are stored uncompressed (their content, EXR and PNG, is compressed already) or, when
// read from others, deflated. Internal to the library.
//
// Reading is defensive: every offset and size in a hostile file is checked against the file
// before it is used, names are limited, CRCs are verified, and any fault is a FormatError
// naming the archive.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace capriccio::io {

class ZipWriter {
public:
    /// Creates `path` (truncating it). Throws FileError.
    explicit ZipWriter(const std::filesystem::path& path);
    ~ZipWriter();
    ZipWriter(const ZipWriter&) = delete;
    ZipWriter& operator=(const ZipWriter&) = delete;

    /// Adds an entry holding `bytes`, stored.
    void add(const std::string& name, std::span<const std::byte> bytes);
    void add(const std::string& name, const std::string& text);
    /// Adds an entry holding the content of `file`, stored.
    void add_file(const std::string& name, const std::filesystem::path& file);
    /// Writes the central directory, flushes and syncs, and closes. Throws FileError.
    void finish();

private:
    struct Entry {
        std::string name;
        std::uint32_t crc = 0, size = 0, offset = 0;
    };
    void write(const void* data, std::size_t n);
    void begin_entry(const std::string& name, std::uint32_t crc, std::uint32_t size);
    std::filesystem::path m_path;
    std::FILE* m_file = nullptr;
    std::uint64_t m_offset = 0;
    std::vector<Entry> m_entries;
};

class ZipReader {
public:
    /// Opens `path` and reads its central directory. Throws FileError, FormatError.
    explicit ZipReader(const std::filesystem::path& path);
    ~ZipReader();
    ZipReader(const ZipReader&) = delete;
    ZipReader& operator=(const ZipReader&) = delete;

    /// The entries' names, in the archive's order.
    std::vector<std::string> names() const;
    bool contains(const std::string& name) const noexcept;
    /// The content of entry `name`, at most `max_bytes` (FormatError beyond, or when missing
    /// or corrupt).
    std::vector<std::byte> read(const std::string& name, std::uint64_t max_bytes) const;
    std::string read_text(const std::string& name, std::uint64_t max_bytes) const;
    /// Where a stored (uncompressed) entry's bytes lie in the archive.
    struct Span {
        std::uint64_t offset = 0, size = 0;
    };
    /// The bytes of stored entry `name`, their CRC checked, to be read in place; nullopt when
    /// the entry is compressed. FormatError when missing, larger than `max_bytes` or corrupt.
    std::optional<Span> stored_span(const std::string& name, std::uint64_t max_bytes) const;
    /// Writes entry `name` to `file`.
    void extract(const std::string& name, const std::filesystem::path& file,
                 std::uint64_t max_bytes) const;
    /// The first entry's name (a mimetype entry comes first in documents and OpenRaster).
    const std::string& first_name() const;

private:
    struct Entry {
        std::string name;
        std::uint16_t method = 0;
        std::uint32_t crc = 0;
        std::uint64_t compressed = 0, size = 0, header_offset = 0;
    };
    const Entry& find(const std::string& name) const;
    /// Checks the entry's local header and size; the offset of its data.
    std::uint64_t data_offset(const Entry& e, std::uint64_t max_bytes) const;
    [[noreturn]] void fail(const std::string& message) const;
    std::filesystem::path m_path;
    std::FILE* m_file = nullptr;
    std::uint64_t m_file_size = 0;
    std::vector<Entry> m_entries;
};

} // namespace capriccio::io
