#include "io/zip_archive.h"

#include "capriccio/core/error.h"

#include <array>
#include <cstring>

#include <fmt/format.h>
#include <unistd.h>
#include <zlib.h>

namespace capriccio::io {
namespace {

constexpr std::uint32_t kLocalSig = 0x04034b50, kCentralSig = 0x02014b50, kEndSig = 0x06054b50;
constexpr std::uint16_t kVersion = 20, kUtf8 = 0x0800;
constexpr std::uint16_t kDosDate = (0 << 9) | (1 << 5) | 1; // 1980-01-01: reproducible files
constexpr std::size_t kMaxEntries = 100000, kMaxName = 1024;

void put16(std::vector<unsigned char>& b, std::uint32_t v) {
    b.push_back(static_cast<unsigned char>(v & 0xff));
    b.push_back(static_cast<unsigned char>((v >> 8) & 0xff));
}
void put32(std::vector<unsigned char>& b, std::uint32_t v) {
    put16(b, v & 0xffff);
    put16(b, v >> 16);
}
std::uint32_t get16(const unsigned char* p) noexcept {
    return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8;
}
std::uint32_t get32(const unsigned char* p) noexcept {
    return get16(p) | get16(p + 2) << 16;
}

std::uint32_t crc_of(std::uint32_t crc, const void* data, std::size_t n) noexcept {
    const auto* p = static_cast<const Bytef*>(data);
    while (n > 0) { // zlib takes a uInt
        const uInt chunk = uInt(std::min<std::size_t>(n, 1u << 30));
        crc = std::uint32_t(::crc32(crc, p, chunk));
        p += chunk;
        n -= chunk;
    }
    return crc;
}

std::vector<unsigned char> local_header(const std::string& name, std::uint32_t crc,
                                        std::uint32_t size) {
    std::vector<unsigned char> h;
    put32(h, kLocalSig);
    put16(h, kVersion);
    put16(h, kUtf8);
    put16(h, 0); // stored
    put16(h, 0);
    put16(h, kDosDate);
    put32(h, crc);
    put32(h, size);
    put32(h, size);
    put16(h, std::uint32_t(name.size()));
    put16(h, 0);
    h.insert(h.end(), name.begin(), name.end());
    return h;
}

} // namespace

ZipWriter::ZipWriter(const std::filesystem::path& path) : m_path(path) {
    m_file = std::fopen(path.c_str(), "wb");
    if (!m_file)
        throw FileError(path.string(), std::string("cannot create: ") + std::strerror(errno));
}

ZipWriter::~ZipWriter() {
    if (m_file)
        std::fclose(m_file);
}

void ZipWriter::write(const void* data, std::size_t n) {
    if (n > 0 && std::fwrite(data, 1, n, m_file) != n)
        throw FileError(m_path.string(), std::string("cannot write: ") + std::strerror(errno));
    m_offset += n;
}

void ZipWriter::begin_entry(const std::string& name, std::uint32_t crc, std::uint32_t size) {
    if (name.empty() || name.size() > kMaxName)
        throw FileError(m_path.string(), "bad entry name '" + name + "'");
    if (m_offset > 0xfffffff0u)
        throw LimitError(m_path.string() + ": larger than 4 GiB (zip64 is not written)");
    m_entries.push_back({name, crc, size, std::uint32_t(m_offset)});
    const std::vector<unsigned char> h = local_header(name, crc, size);
    write(h.data(), h.size());
}

void ZipWriter::add(const std::string& name, std::span<const std::byte> bytes) {
    if (bytes.size() > 0xfffffff0u)
        throw LimitError(m_path.string() + ": entry " + name + " is larger than 4 GiB");
    begin_entry(name, crc_of(0, bytes.data(), bytes.size()), std::uint32_t(bytes.size()));
    write(bytes.data(), bytes.size());
}

void ZipWriter::add(const std::string& name, const std::string& text) {
    add(name, std::as_bytes(std::span(text.data(), text.size())));
}

void ZipWriter::add_file(const std::string& name, const std::filesystem::path& file) {
    std::FILE* in = std::fopen(file.c_str(), "rb");
    if (!in)
        throw FileError(file.string(), std::string("cannot read: ") + std::strerror(errno));
    const std::uint64_t header_at = m_offset;
    try {
        begin_entry(name, 0, 0); // patched below once the content is known
        std::vector<unsigned char> buffer(std::size_t(1) << 20);
        std::uint32_t crc = 0;
        std::uint64_t size = 0;
        for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), in)) > 0;) {
            crc = crc_of(crc, buffer.data(), n);
            size += n;
            write(buffer.data(), n);
        }
        if (std::ferror(in))
            throw FileError(file.string(), "read error");
        if (size > 0xfffffff0u)
            throw LimitError(m_path.string() + ": entry " + name + " is larger than 4 GiB");
        std::fclose(in);
        in = nullptr;
        m_entries.back().crc = crc;
        m_entries.back().size = std::uint32_t(size);
        std::vector<unsigned char> patch;
        put32(patch, crc);
        put32(patch, std::uint32_t(size));
        put32(patch, std::uint32_t(size));
        if (std::fseek(m_file, long(header_at + 14), SEEK_SET) != 0 ||
            std::fwrite(patch.data(), 1, patch.size(), m_file) != patch.size() ||
            std::fseek(m_file, 0, SEEK_END) != 0)
            throw FileError(m_path.string(), "cannot write");
    } catch (...) {
        if (in)
            std::fclose(in);
        throw;
    }
}

void ZipWriter::finish() {
    const std::uint64_t start = m_offset;
    std::vector<unsigned char> cd;
    for (const Entry& e : m_entries) {
        put32(cd, kCentralSig);
        put16(cd, kVersion);
        put16(cd, kVersion);
        put16(cd, kUtf8);
        put16(cd, 0);
        put16(cd, 0);
        put16(cd, kDosDate);
        put32(cd, e.crc);
        put32(cd, e.size);
        put32(cd, e.size);
        put16(cd, std::uint32_t(e.name.size()));
        put16(cd, 0);
        put16(cd, 0);
        put16(cd, 0);
        put16(cd, 0);
        put32(cd, 0);
        put32(cd, e.offset);
        cd.insert(cd.end(), e.name.begin(), e.name.end());
    }
    const std::uint32_t cd_size = std::uint32_t(cd.size());
    put32(cd, kEndSig);
    put16(cd, 0);
    put16(cd, 0);
    put16(cd, std::uint32_t(m_entries.size()));
    put16(cd, std::uint32_t(m_entries.size()));
    put32(cd, cd_size);
    put32(cd, std::uint32_t(start));
    put16(cd, 0);
    write(cd.data(), cd.size());
    const bool ok = std::fflush(m_file) == 0 && ::fsync(::fileno(m_file)) == 0;
    const bool closed = std::fclose(m_file) == 0;
    m_file = nullptr;
    if (!ok || !closed)
        throw FileError(m_path.string(), std::string("cannot write: ") + std::strerror(errno));
}

ZipReader::ZipReader(const std::filesystem::path& path) : m_path(path) {
    std::error_code ec;
    m_file_size = std::filesystem::file_size(path, ec);
    if (ec)
        throw FileError(path.string(), "cannot read: " + ec.message());
    m_file = std::fopen(path.c_str(), "rb");
    if (!m_file)
        throw FileError(path.string(), std::string("cannot read: ") + std::strerror(errno));
    if (m_file_size < 22)
        fail("too short to be a zip archive (truncated?)");
    // The end record is within the last 64 KiB + 22 bytes (its comment is at most 64 KiB).
    const std::uint64_t tail = std::min<std::uint64_t>(m_file_size, 65535 + 22);
    std::vector<unsigned char> t(tail);
    if (std::fseek(m_file, long(m_file_size - tail), SEEK_SET) != 0 ||
        std::fread(t.data(), 1, t.size(), m_file) != t.size())
        fail("cannot read its end");
    std::int64_t end = -1;
    for (std::int64_t i = std::int64_t(tail) - 22; i >= 0 && end < 0; --i)
        if (get32(&t[std::size_t(i)]) == kEndSig)
            end = i;
    if (end < 0)
        fail("not a zip archive, or truncated (no end of central directory)");
    const unsigned char* e = &t[std::size_t(end)];
    const std::uint32_t count = get16(e + 10), cd_size = get32(e + 12), cd_offset = get32(e + 16);
    const std::uint64_t end_at = m_file_size - tail + std::uint64_t(end);
    if (count == 0xffff || cd_offset == 0xffffffffu)
        fail("zip64 archives are not read");
    if (std::uint64_t(cd_offset) + cd_size > end_at || count > kMaxEntries)
        fail("its central directory lies outside the file (truncated or damaged)");
    std::vector<unsigned char> cd(cd_size);
    if (std::fseek(m_file, long(cd_offset), SEEK_SET) != 0 ||
        std::fread(cd.data(), 1, cd.size(), m_file) != cd.size())
        fail("cannot read its central directory");
    std::size_t at = 0;
    for (std::uint32_t i = 0; i < count; ++i) {
        if (at + 46 > cd.size() || get32(&cd[at]) != kCentralSig)
            fail(fmt::format("central directory entry {} is damaged", i));
        const unsigned char* c = &cd[at];
        Entry entry;
        entry.method = std::uint16_t(get16(c + 10));
        entry.crc = get32(c + 16);
        entry.compressed = get32(c + 20);
        entry.size = get32(c + 24);
        const std::size_t n = get16(c + 28), extra = get16(c + 30), comment = get16(c + 32);
        entry.header_offset = get32(c + 42);
        if (at + 46 + n + extra + comment > cd.size() || n == 0 || n > kMaxName)
            fail(fmt::format("central directory entry {} is damaged", i));
        entry.name.assign(reinterpret_cast<const char*>(c + 46), n);
        if (entry.header_offset + 30 + entry.compressed > cd_offset)
            fail("entry " + entry.name + " lies outside the file (truncated or damaged)");
        m_entries.push_back(std::move(entry));
        at += 46 + n + extra + comment;
    }
    if (m_entries.empty())
        fail("the archive is empty");
}

ZipReader::~ZipReader() {
    if (m_file)
        std::fclose(m_file);
}

void ZipReader::fail(const std::string& message) const {
    throw FormatError(m_path.string(), message);
}

std::vector<std::string> ZipReader::names() const {
    std::vector<std::string> out;
    for (const Entry& e : m_entries)
        out.push_back(e.name);
    return out;
}

bool ZipReader::contains(const std::string& name) const noexcept {
    for (const Entry& e : m_entries)
        if (e.name == name)
            return true;
    return false;
}

const std::string& ZipReader::first_name() const {
    return m_entries.front().name;
}

const ZipReader::Entry& ZipReader::find(const std::string& name) const {
    for (const Entry& e : m_entries)
        if (e.name == name)
            return e;
    fail("has no entry " + name);
}

std::uint64_t ZipReader::data_offset(const Entry& e, std::uint64_t max_bytes) const {
    if (e.size > max_bytes)
        fail(fmt::format("entry {} is larger ({} bytes) than it may be", e.name, e.size));
    std::array<unsigned char, 30> h{};
    if (std::fseek(m_file, long(e.header_offset), SEEK_SET) != 0 ||
        std::fread(h.data(), 1, h.size(), m_file) != h.size() || get32(h.data()) != kLocalSig)
        fail("entry " + e.name + " is damaged (no local header)");
    const std::uint64_t data_at = e.header_offset + 30 + get16(&h[26]) + get16(&h[28]);
    if (data_at + e.compressed > m_file_size)
        fail("entry " + e.name + " is truncated");
    return data_at;
}

std::optional<ZipReader::Span> ZipReader::stored_span(const std::string& name,
                                                      std::uint64_t max_bytes) const {
    const Entry& e = find(name);
    const std::uint64_t data_at = data_offset(e, max_bytes);
    if (e.method != 0)
        return std::nullopt;
    if (e.compressed != e.size)
        fail("entry " + name + " is damaged (sizes disagree)");
    std::vector<unsigned char> chunk(std::size_t(1) << 20);
    std::uint32_t crc = 0;
    if (std::fseek(m_file, long(data_at), SEEK_SET) != 0)
        fail("entry " + name + " is truncated");
    for (std::uint64_t left = e.size; left > 0;) {
        const std::size_t n = std::size_t(std::min<std::uint64_t>(left, chunk.size()));
        if (std::fread(chunk.data(), 1, n, m_file) != n)
            fail("entry " + name + " is truncated");
        crc = crc_of(crc, chunk.data(), n);
        left -= n;
    }
    if (crc != e.crc)
        fail("entry " + name + " is damaged (CRC mismatch)");
    return Span{data_at, e.size};
}

std::vector<std::byte> ZipReader::read(const std::string& name, std::uint64_t max_bytes) const {
    const Entry& e = find(name);
    const std::uint64_t data_at = data_offset(e, max_bytes);
    std::vector<unsigned char> packed(e.compressed);
    if (std::fseek(m_file, long(data_at), SEEK_SET) != 0 ||
        std::fread(packed.data(), 1, packed.size(), m_file) != packed.size())
        fail("entry " + name + " is truncated");
    std::vector<std::byte> out(e.size);
    if (e.method == 0) {
        if (e.compressed != e.size)
            fail("entry " + name + " is damaged (sizes disagree)");
        std::memcpy(out.data(), packed.data(), packed.size());
    } else if (e.method == 8) {
        z_stream z{};
        if (inflateInit2(&z, -15) != Z_OK)
            fail("cannot inflate");
        z.next_in = packed.data();
        z.avail_in = uInt(packed.size());
        z.next_out = reinterpret_cast<Bytef*>(out.data());
        z.avail_out = uInt(out.size());
        const int rc = inflate(&z, Z_FINISH);
        const bool whole = rc == Z_STREAM_END && z.total_out == out.size();
        inflateEnd(&z);
        if (!whole)
            fail("entry " + name + " is damaged (cannot inflate)");
    } else {
        fail(fmt::format("entry {} uses compression method {} (only stored and deflated are "
                         "read)",
                         name, e.method));
    }
    if (crc_of(0, out.data(), out.size()) != e.crc)
        fail("entry " + name + " is damaged (CRC mismatch)");
    return out;
}

std::string ZipReader::read_text(const std::string& name, std::uint64_t max_bytes) const {
    const std::vector<std::byte> b = read(name, max_bytes);
    return {reinterpret_cast<const char*>(b.data()), b.size()};
}

void ZipReader::extract(const std::string& name, const std::filesystem::path& file,
                        std::uint64_t max_bytes) const {
    const std::vector<std::byte> b = read(name, max_bytes);
    std::FILE* out = std::fopen(file.c_str(), "wb");
    if (!out)
        throw FileError(file.string(), "cannot create");
    const bool ok = std::fwrite(b.data(), 1, b.size(), out) == b.size();
    if (std::fclose(out) != 0 || !ok)
        throw FileError(file.string(), "cannot write");
}

} // namespace capriccio::io
