#include "io/exr_reader.h"

#include "capriccio/core/error.h"
#include "capriccio/core/pixel_budget.h"
#include "io/import_support.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include <fcntl.h>
#include <unistd.h>

namespace capriccio::io {
namespace {

bool equal_ignoring_case(std::string_view a, std::string_view b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
               return std::tolower(static_cast<unsigned char>(x)) ==
                      std::tolower(static_cast<unsigned char>(y));
           });
}

/// The bytes [offset, offset + size) of a file, as OpenImageIO reads a file.
class FileRange final : public OIIO::Filesystem::IOProxy {
public:
    FileRange(const std::filesystem::path& path, std::uint64_t offset, std::uint64_t size)
        : IOProxy(path.string(), Read), m_offset(offset), m_size(size) {
        m_fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (m_fd < 0)
            throw FileError(path.string(), std::string("cannot read: ") + std::strerror(errno));
    }
    ~FileRange() override { ::close(m_fd); }
    FileRange(const FileRange&) = delete;
    FileRange& operator=(const FileRange&) = delete;

    const char* proxytype() const override { return "capriccio-file-range"; }
    bool seek(int64_t offset) override {
        if (offset < 0 || std::uint64_t(offset) > m_size)
            return false;
        m_pos = offset;
        return true;
    }
    size_t read(void* buffer, size_t n) override {
        const size_t got = pread(buffer, n, m_pos);
        m_pos += int64_t(got);
        return got;
    }
    size_t pread(void* buffer, size_t n, int64_t at) override {
        if (at < 0 || std::uint64_t(at) >= m_size)
            return 0;
        n = size_t(std::min<std::uint64_t>(n, m_size - std::uint64_t(at)));
        size_t done = 0;
        while (done < n) {
            const ssize_t r = ::pread(m_fd, static_cast<char*>(buffer) + done, n - done,
                                      off_t(m_offset + std::uint64_t(at) + done));
            if (r < 0 && errno == EINTR)
                continue;
            if (r <= 0)
                break;
            done += size_t(r);
        }
        return done;
    }
    size_t size() const override { return size_t(m_size); }

private:
    int m_fd = -1;
    std::uint64_t m_offset, m_size;
};

} // namespace

bool is_exr_file(const std::filesystem::path& path) {
    std::ifstream f(path, std::ios::binary);
    unsigned char magic[4] = {};
    f.read(reinterpret_cast<char*>(magic), 4);
    return f.gcount() == 4 && magic[0] == 0x76 && magic[1] == 0x2f && magic[2] == 0x31 &&
           magic[3] == 0x01;
}

ExrReader::ExrReader(const std::filesystem::path& path) : m_path(path) {
    const std::string p = path.string();
    check_readable_file(path);
    if (!is_exr_file(path))
        throw FormatError(p, "not an OpenEXR file");
    m_input = OIIO::ImageInput::open(p);
    if (!m_input)
        throw FormatError(p, "broken OpenEXR header (" + OIIO::geterror() + ")");
    open_parts();
}

ExrReader::ExrReader(const std::filesystem::path& path, std::uint64_t offset, std::uint64_t size)
    : m_path(path), m_range(std::make_unique<FileRange>(path, offset, size)) {
    const std::string p = path.string();
    unsigned char magic[4] = {};
    if (m_range->pread(magic, 4, 0) != 4 || magic[0] != 0x76 || magic[1] != 0x2f ||
        magic[2] != 0x31 || magic[3] != 0x01)
        throw FormatError(p, "not an OpenEXR file");
    // The name only picks OpenImageIO's reader; the bytes come from the range.
    m_input = OIIO::ImageInput::open("range.exr", nullptr, m_range.get());
    if (!m_input)
        throw FormatError(p, "broken OpenEXR header (" + OIIO::geterror() + ")");
    open_parts();
}

void ExrReader::open_parts() {
    const std::string p = m_path.string();
    for (int part = 0; m_input->seek_subimage(part, 0); ++part) {
        const OIIO::ImageSpec& s = m_input->spec();
        if (part == 0) {
            check_image_size(s.full_width, s.full_height, p + " (display window)");
            m_width = s.full_width;
            m_height = s.full_height;
        }
        // Every channel of a part is decoded at once (each ≤ 4 bytes, the size of a float): its
        // size is checked first.
        check_decoded_size(s.width, s.height, s.nchannels,
                           p + " (data window of part " + std::to_string(part) + ")");
        if (s.depth > 1 || s.deep)
            throw FormatError(p, "deep or volume OpenEXR files are not supported");
        m_specs.push_back(s);
        for (int c = 0; c < s.nchannels; ++c)
            m_channels.push_back({part, c, s.channelnames[std::size_t(c)], s.channelformat(c)});
    }
    if (m_specs.empty())
        throw FormatError(p, "OpenEXR file has no parts");
}

ExrReader::~ExrReader() = default;

std::optional<ExrChannel> ExrReader::find(std::string_view name, bool ignore_case) const {
    for (const ExrChannel& c : m_channels)
        if (c.name == name)
            return c;
    if (ignore_case)
        for (const ExrChannel& c : m_channels)
            if (equal_ignoring_case(c.name, name))
                return c;
    return std::nullopt;
}

const std::byte* ExrReader::decoded(int part) {
    if (m_decoded.size() < m_specs.size())
        m_decoded.resize(m_specs.size());
    std::unique_ptr<std::byte[]>& data = m_decoded[std::size_t(part)];
    if (!data) {
        const OIIO::ImageSpec& s = spec(part);
        // Uninitialised: the decoder writes every byte, and zeroing hundreds of MB costs.
        data.reset(new std::byte[s.image_bytes(true)]);
        if (!m_input->read_image(part, 0, 0, s.nchannels, OIIO::TypeDesc::UNKNOWN, data.get())) {
            data.reset();
            throw FormatError(m_path.string(), "cannot read pixels, the file may be truncated (" +
                                                   m_input->geterror() + ")");
        }
    }
    return data.get();
}

void ExrReader::scatter(const ChannelTarget& t, const std::byte* rows, int row0, int row1,
                        int chbegin, int chend) const {
    const ExrChannel& c = t.channel;
    const OIIO::ImageSpec& s = spec(c.part);
    std::size_t offset = 0, pixel_bytes = 0;
    for (int i = chbegin; i < chend; ++i)
        (i < c.index ? offset : pixel_bytes) += s.channelformat(i).size();
    pixel_bytes += offset;
    const auto pixel = OIIO::stride_t(pixel_bytes);
    // The data window's rows [row0, row1) where they overlap the display window (the plane).
    const int left = s.x - s.full_x, top = s.y - s.full_y;
    const int x0 = std::max(0, left), y0 = std::max(0, top + row0);
    const int x1 = std::min(m_width, left + s.width), y1 = std::min(m_height, top + row1);
    if (x1 <= x0 || y1 <= y0)
        return;
    const std::byte* src =
        rows +
        (std::size_t(y0 - top - row0) * std::size_t(s.width) + std::size_t(x0 - left)) *
            pixel_bytes +
        offset;
    std::byte* dst =
        t.first + (std::size_t(y0) * std::size_t(m_width) + std::size_t(x0)) * t.stride;
    const auto element = OIIO::stride_t(t.stride);
    if (!OIIO::convert_image(1, x1 - x0, y1 - y0, 1, src, s.channelformat(c.index), pixel,
                             pixel * s.width, OIIO::AutoStride, dst, t.type, element,
                             element * m_width, OIIO::AutoStride))
        throw FormatError(m_path.string(), "cannot convert channel " + c.name);
}

void ExrReader::read_into(const std::vector<ChannelTarget>& targets) {
    for (int part = 0; part < parts(); ++part) {
        int chbegin = std::numeric_limits<int>::max(), chend = -1;
        for (const ChannelTarget& t : targets)
            if (t.channel.part == part) {
                chbegin = std::min(chbegin, t.channel.index);
                chend = std::max(chend, t.channel.index + 1);
            }
        if (chend < 0)
            continue;
        const OIIO::ImageSpec& s = spec(part);
        // A part decoded already is read from memory; tiled parts (rare in renders) are decoded
        // whole.
        const bool in_memory = part < int(m_decoded.size()) && m_decoded[std::size_t(part)];
        if (in_memory || s.tile_width > 0) {
            const std::byte* data = decoded(part);
            for (const ChannelTarget& t : targets)
                if (t.channel.part == part)
                    scatter(t, data, 0, s.height, 0, s.nchannels);
            continue;
        }
        // Bands of 64 rows, a whole number of the compression's blocks (DWAB's hold 256): a
        // band decodes in parallel and is small enough to stay in cache while it is scattered.
        const std::string compression = s.get_string_attribute("compression");
        const int band = compression.rfind("dwab", 0) == 0 ? 256 : 64;
        std::size_t pixel_bytes = 0;
        for (int i = chbegin; i < chend; ++i)
            pixel_bytes += s.channelformat(i).size();
        std::vector<std::byte> rows(std::size_t(band) * std::size_t(s.width) * pixel_bytes);
        for (int row0 = 0; row0 < s.height; row0 += band) {
            const int row1 = std::min(s.height, row0 + band);
            if (!m_input->read_scanlines(part, 0, s.y + row0, s.y + row1, 0, chbegin, chend,
                                         OIIO::TypeDesc::UNKNOWN, rows.data()))
                throw FormatError(m_path.string(),
                                  "cannot read pixels, the file may be truncated (" +
                                      m_input->geterror() + ")");
            for (const ChannelTarget& t : targets)
                if (t.channel.part == part)
                    scatter(t, rows.data(), row0, row1, chbegin, chend);
        }
    }
}

std::vector<Plane<float>> ExrReader::read_floats(const std::vector<ExrChannel>& channels,
                                                 float fill) {
    std::vector<Plane<float>> out;
    for (const ExrChannel& c : channels) {
        Plane<float> plane(m_width, m_height, fill);
        scatter(
            {c, OIIO::TypeDesc::FLOAT, reinterpret_cast<std::byte*>(plane.data()), sizeof(float)},
            decoded(c.part), 0, spec(c.part).height, 0, spec(c.part).nchannels);
        out.push_back(std::move(plane));
    }
    return out;
}

Plane<std::uint32_t> ExrReader::read_uint(const ExrChannel& c) {
    Plane<std::uint32_t> plane(m_width, m_height, 0u);
    scatter({c, OIIO::TypeDesc::UINT32, reinterpret_cast<std::byte*>(plane.data()),
             sizeof(std::uint32_t)},
            decoded(c.part), 0, spec(c.part).height, 0, spec(c.part).nchannels);
    return plane;
}

std::optional<std::string> ExrReader::string_attribute(std::string_view name, int part) const {
    const OIIO::ParamValue* p = spec(part).find_attribute(name, OIIO::TypeDesc::STRING);
    if (!p)
        return std::nullopt;
    return std::string(p->get_ustring().string());
}

std::optional<double> ExrReader::number_attribute(std::string_view name, int part) const {
    const OIIO::ParamValue* p = spec(part).find_attribute(name);
    if (!p || p->type().aggregate != OIIO::TypeDesc::SCALAR || p->type().arraylen != 0)
        return std::nullopt;
    if (p->type().basetype == OIIO::TypeDesc::FLOAT)
        return double(p->get_float());
    if (p->type().basetype == OIIO::TypeDesc::DOUBLE)
        return *static_cast<const double*>(p->data());
    if (p->type().basetype == OIIO::TypeDesc::INT)
        return double(p->get_int());
    return std::nullopt;
}

std::optional<glm::dmat4> ExrReader::matrix_attribute(std::string_view name, int part) const {
    const OIIO::ParamValue* p = spec(part).find_attribute(name);
    if (!p || p->type().aggregate != OIIO::TypeDesc::MATRIX44)
        return std::nullopt;
    glm::dmat4 m(1.0);
    for (int i = 0; i < 16; ++i) {
        const double v = p->type().basetype == OIIO::TypeDesc::DOUBLE
                             ? static_cast<const double*>(p->data())[i]
                             : double(static_cast<const float*>(p->data())[i]);
        // The file stores M row-major for row vectors (p' = p·M), element i = M[i/4][i%4].
        // glm holds Mᵀ column-major, whose column c, row r is M[c][r]: the same element.
        m[i / 4][i % 4] = v;
    }
    return m;
}

} // namespace capriccio::io
