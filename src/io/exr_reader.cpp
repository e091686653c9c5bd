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
        // Every channel of a part is decoded at once, as float: its size is checked first.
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

namespace {

/// Reads channels [begin, end) of `part` as `type` into a buffer of the data window.
template <class T>
std::vector<T> read_range(OIIO::ImageInput& in, const OIIO::ImageSpec& s, int part, int begin,
                          int end, OIIO::TypeDesc type, const std::string& path) {
    std::vector<T> data(std::size_t(s.width) * std::size_t(s.height) * std::size_t(end - begin));
    if (!in.read_image(part, 0, begin, end, type, data.data()))
        throw FormatError(path,
                          "cannot read pixels, the file may be truncated (" + in.geterror() + ")");
    return data;
}

/// Copies channel `c` of an interleaved data-window buffer onto a display-window plane.
template <class T>
void place(const std::vector<T>& data, int nchannels, int c, const OIIO::ImageSpec& s,
           Plane<T>& out) {
    for (int y = 0; y < s.height; ++y) {
        const int dy = s.y - s.full_y + y;
        if (dy < 0 || dy >= out.height())
            continue;
        for (int x = 0; x < s.width; ++x) {
            const int dx = s.x - s.full_x + x;
            if (dx < 0 || dx >= out.width())
                continue;
            out.at(dx, dy) = data[(std::size_t(y) * std::size_t(s.width) + std::size_t(x)) *
                                      std::size_t(nchannels) +
                                  std::size_t(c)];
        }
    }
}

} // namespace

std::vector<Plane<float>> ExrReader::read_floats(const std::vector<ExrChannel>& channels,
                                                 float fill) {
    std::vector<Plane<float>> out;
    if (channels.empty())
        return out;
    const int part = channels.front().part;
    for (const ExrChannel& c : channels)
        if (c.part != part)
            throw FormatError(m_path.string(), "internal: channels from different parts");
    const OIIO::ImageSpec& s = spec(part);
    if (m_float_cache.size() < m_specs.size())
        m_float_cache.resize(m_specs.size());
    std::vector<float>& data = m_float_cache[std::size_t(part)];
    if (data.empty())
        data = read_range<float>(*m_input, s, part, 0, s.nchannels, OIIO::TypeDesc::FLOAT,
                                 m_path.string());
    for (const ExrChannel& c : channels) {
        Plane<float> plane(m_width, m_height, fill);
        place(data, s.nchannels, c.index, s, plane);
        out.push_back(std::move(plane));
    }
    return out;
}

Plane<std::uint32_t> ExrReader::read_uint(const ExrChannel& c) {
    const OIIO::ImageSpec& s = spec(c.part);
    const auto data = read_range<std::uint32_t>(*m_input, s, c.part, c.index, c.index + 1,
                                                OIIO::TypeDesc::UINT32, m_path.string());
    Plane<std::uint32_t> plane(m_width, m_height, 0u);
    place(data, 1, 0, s, plane);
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
