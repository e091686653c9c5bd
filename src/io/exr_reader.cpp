#include "io/exr_reader.h"

#include "capriccio/core/error.h"
#include "capriccio/core/pixel_budget.h"
#include "io/import_support.h"

#include <algorithm>
#include <cmath>
#include <fstream>

namespace capriccio::io {
namespace {

bool equal_ignoring_case(std::string_view a, std::string_view b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
               return std::tolower(static_cast<unsigned char>(x)) ==
                      std::tolower(static_cast<unsigned char>(y));
           });
}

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

void ExrReader::convert_channel(const ExrChannel& c, OIIO::TypeDesc type, void* plane,
                                std::size_t element_bytes) {
    const OIIO::ImageSpec& s = spec(c.part);
    const std::byte* data = decoded(c.part);
    std::size_t offset = 0;
    for (int i = 0; i < c.index; ++i)
        offset += s.channelformat(i).size();
    const auto pixel = OIIO::stride_t(s.pixel_bytes(true));
    // The data window where it overlaps the display window (the plane).
    const int left = s.x - s.full_x, top = s.y - s.full_y;
    const int x0 = std::max(0, left), y0 = std::max(0, top);
    const int x1 = std::min(m_width, left + s.width), y1 = std::min(m_height, top + s.height);
    if (x1 <= x0 || y1 <= y0)
        return;
    const std::byte* src = data +
                           (std::size_t(y0 - top) * std::size_t(s.width) + std::size_t(x0 - left)) *
                               std::size_t(pixel) +
                           offset;
    auto* dst = static_cast<std::byte*>(plane) +
                (std::size_t(y0) * std::size_t(m_width) + std::size_t(x0)) * element_bytes;
    const auto element = OIIO::stride_t(element_bytes);
    if (!OIIO::convert_image(1, x1 - x0, y1 - y0, 1, src, s.channelformat(c.index), pixel,
                             pixel * s.width, OIIO::AutoStride, dst, type, element,
                             element * m_width, OIIO::AutoStride))
        throw FormatError(m_path.string(), "cannot convert channel " + c.name);
}

std::vector<Plane<float>> ExrReader::read_floats(const std::vector<ExrChannel>& channels,
                                                 float fill) {
    std::vector<Plane<float>> out;
    for (const ExrChannel& c : channels) {
        Plane<float> plane(m_width, m_height, fill);
        convert_channel(c, OIIO::TypeDesc::FLOAT, plane.data(), sizeof(float));
        out.push_back(std::move(plane));
    }
    return out;
}

Plane<std::uint32_t> ExrReader::read_uint(const ExrChannel& c) {
    Plane<std::uint32_t> plane(m_width, m_height, 0u);
    convert_channel(c, OIIO::TypeDesc::UINT32, plane.data(), sizeof(std::uint32_t));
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
