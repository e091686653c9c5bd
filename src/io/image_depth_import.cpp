#include "io/image_depth_import.h"

#include "capriccio/core/error.h"
#include "capriccio/core/pixel_budget.h"
#include "io/exr_reader.h"
#include "io/import_support.h"
#include "io/intrinsics_json.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>
#include <fmt/format.h>
#include <glm/geometric.hpp>

namespace capriccio::io {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

std::string size_text(int w, int h) {
    return std::to_string(w) + "x" + std::to_string(h);
}

/// OpenImageIO's error text on one line: it joins the messages of a failure with newlines.
std::string one_line(std::string text) {
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
        text.pop_back();
    std::string out;
    for (char ch : text)
        out += ch == '\n' ? std::string("; ") : std::string(1, ch);
    return out;
}

bool is_integer(OIIO::TypeDesc t) {
    return !t.is_floating_point();
}

/// The largest value of an integer channel type: the raw value OpenImageIO maps to 1.0.
double integer_max(OIIO::TypeDesc t) {
    switch (t.basetype) {
    case OIIO::TypeDesc::UINT8:
        return 255.0;
    case OIIO::TypeDesc::INT8:
        return 127.0;
    case OIIO::TypeDesc::UINT16:
        return 65535.0;
    case OIIO::TypeDesc::INT16:
        return 32767.0;
    case OIIO::TypeDesc::UINT32:
        return 4294967295.0;
    case OIIO::TypeDesc::INT32:
        return 2147483647.0;
    default:
        return 1.0;
    }
}

/// An image file opened for reading: OpenEXR through ExrReader (all parts, display window),
/// anything else through OpenImageIO's first subimage. The size is checked against the image
/// limits on opening, before any pixel is read.
class PixelFile {
public:
    PixelFile(const std::filesystem::path& path, const std::string& role);

    const std::string& path() const noexcept { return m_path; }
    std::string file_name() const { return std::filesystem::path(m_path).filename().string(); }
    int width() const noexcept { return m_width; }
    int height() const noexcept { return m_height; }
    bool is_exr() const noexcept { return m_exr != nullptr; }
    const std::vector<ExrChannel>& channels() const noexcept { return m_channels; }
    /// The header of the (first) image.
    const OIIO::ImageSpec& spec() const { return m_exr ? m_exr->spec(0) : m_spec; }
    /// The first channel called `name`, ignoring case.
    std::optional<ExrChannel> find(std::string_view name) const;
    /// Reads channels as floats: integer types normalised to [0, 1] as OpenImageIO does, or with
    /// `raw_integers` their integer values. Pixels outside an OpenEXR data window get `fill`.
    std::vector<Plane<float>> read(const std::vector<ExrChannel>& channels, bool raw_integers,
                                   float fill);

private:
    template <class T>
    std::vector<Plane<float>> read_as(const std::vector<ExrChannel>& channels, OIIO::TypeDesc type);

    std::string m_path;
    std::unique_ptr<ExrReader> m_exr;
    std::unique_ptr<OIIO::ImageInput> m_input;
    OIIO::ImageSpec m_spec;
    std::vector<ExrChannel> m_channels;
    int m_width = 0;
    int m_height = 0;
};

PixelFile::PixelFile(const std::filesystem::path& path, const std::string& role)
    : m_path(path.string()) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        throw FileError(m_path, "no such file (the " + role + ")");
    if (std::filesystem::is_directory(path, ec))
        throw FileError(m_path, "is a folder, not a file (the " + role + ")");
    {
        std::ifstream probe(path, std::ios::binary);
        if (!probe)
            throw FileError(m_path, "cannot be opened for reading (the " + role + ")");
    }
    if (is_exr_file(path)) {
        m_exr = std::make_unique<ExrReader>(path);
        m_width = m_exr->width();
        m_height = m_exr->height();
        m_channels = m_exr->channels();
        return;
    }
    // Straight alpha as stored: sRGB decoding must happen before premultiplication.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    m_input = OIIO::ImageInput::open(m_path, &config);
    if (!m_input)
        throw FormatError(m_path, "the " + role + " is not an image OpenImageIO can read (" +
                                      one_line(OIIO::geterror()) + ")");
    m_spec = m_input->spec();
    check_decoded_size(m_spec.width, m_spec.height, m_spec.nchannels, m_path);
    if (m_spec.depth > 1 || m_spec.deep)
        throw FormatError(m_path, "deep or volume images are not supported");
    if (m_spec.nchannels < 1)
        throw FormatError(m_path, "the " + role + " has no channels");
    m_width = m_spec.width;
    m_height = m_spec.height;
    for (int c = 0; c < m_spec.nchannels; ++c)
        m_channels.push_back({0, c, std::string(m_spec.channel_name(c)), m_spec.channelformat(c)});
}

std::optional<ExrChannel> PixelFile::find(std::string_view name) const {
    for (const ExrChannel& c : m_channels)
        if (OIIO::Strutil::iequals(c.name, name))
            return c;
    return std::nullopt;
}

template <class T>
std::vector<Plane<float>> PixelFile::read_as(const std::vector<ExrChannel>& channels,
                                             OIIO::TypeDesc type) {
    int begin = channels.front().index, end = begin + 1;
    for (const ExrChannel& c : channels) {
        begin = std::min(begin, c.index);
        end = std::max(end, c.index + 1);
    }
    const std::size_t n = std::size_t(m_width) * std::size_t(m_height);
    const std::size_t stride = std::size_t(end - begin);
    std::vector<T> data(n * stride);
    if (!m_input->read_image(0, 0, begin, end, type, data.data()))
        throw FormatError(m_path, "cannot read pixels, the file may be truncated (" +
                                      one_line(m_input->geterror()) + ")");
    std::vector<Plane<float>> out;
    for (const ExrChannel& c : channels) {
        Plane<float> plane(m_width, m_height);
        const std::size_t offset = std::size_t(c.index - begin);
        float* dst = plane.data();
        for (std::size_t i = 0; i < n; ++i)
            dst[i] = static_cast<float>(data[i * stride + offset]);
        out.push_back(std::move(plane));
    }
    return out;
}

std::vector<Plane<float>> PixelFile::read(const std::vector<ExrChannel>& channels,
                                          bool raw_integers, float fill) {
    if (m_exr) {
        std::vector<Plane<float>> out(channels.size());
        for (std::size_t i = 0; i < channels.size(); ++i) {
            const ExrChannel& c = channels[i];
            if (raw_integers && is_integer(c.type)) {
                const Plane<std::uint32_t> ints = m_exr->read_uint(c);
                out[i] = Plane<float>(m_width, m_height);
                std::transform(ints.pixels().begin(), ints.pixels().end(), out[i].data(),
                               [](std::uint32_t v) { return static_cast<float>(v); });
            } else {
                out[i] = m_exr->read_float(c, fill);
            }
        }
        return out;
    }
    const OIIO::TypeDesc type = channels.front().type;
    if (!raw_integers || !is_integer(type))
        return read_as<float>(channels, OIIO::TypeDesc::FLOAT);
    // Read integers in their own type: OpenImageIO would normalise them on conversion.
    switch (type.basetype) {
    case OIIO::TypeDesc::UINT8:
        return read_as<std::uint8_t>(channels, type);
    case OIIO::TypeDesc::INT8:
        return read_as<std::int8_t>(channels, type);
    case OIIO::TypeDesc::UINT16:
        return read_as<std::uint16_t>(channels, type);
    case OIIO::TypeDesc::INT16:
        return read_as<std::int16_t>(channels, type);
    case OIIO::TypeDesc::UINT32:
        return read_as<std::uint32_t>(channels, type);
    case OIIO::TypeDesc::INT32:
        return read_as<std::int32_t>(channels, type);
    default:
        throw FormatError(m_path, std::string("pixel type ") + type.c_str() + " is not supported");
    }
}

void check_same_size(const PixelFile& f, const std::string& role, const PixelFile& colour) {
    if (f.width() != colour.width() || f.height() != colour.height())
        throw FormatError(f.path(), role + " is " + size_text(f.width(), f.height()) +
                                        " but the colour image is " +
                                        size_text(colour.width(), colour.height()));
}

/// The colour channels of an image (R, G, B, or one grey channel) and its alpha, if any.
struct ColourChannels {
    std::vector<ExrChannel> rgb;
    std::optional<ExrChannel> alpha;
};

ColourChannels colour_channels(const PixelFile& f, const std::string& role) {
    ColourChannels out;
    out.alpha = f.find("A");
    if (!out.alpha && !f.is_exr() && f.spec().alpha_channel >= 0)
        out.alpha = f.channels()[std::size_t(f.spec().alpha_channel)];
    const auto r = f.find("R"), g = f.find("G"), b = f.find("B"), y = f.find("Y");
    if (r && g && b) {
        out.rgb = {*r, *g, *b};
    } else if (y) {
        out.rgb = {*y};
    } else if (f.is_exr()) {
        throw FormatError(f.path(), "the " + role + " has no R, G, B or Y channel");
    } else {
        // Unnamed channels: the first three that are not alpha, or the first one as grey.
        for (const ExrChannel& c : f.channels())
            if ((!out.alpha || c.index != out.alpha->index) && out.rgb.size() < 3)
                out.rgb.push_back(c);
        if (out.rgb.empty())
            throw FormatError(f.path(), "the " + role + " has only an alpha channel");
        if (out.rgb.size() == 2)
            out.rgb.resize(1);
    }
    return out;
}

void add_channels(const PixelFile& f, const ColourChannels& cc, LoadReport& report) {
    for (const ExrChannel& c : cc.rgb)
        report.channels.push_back(f.file_name() + ":" + c.name);
    if (cc.alpha)
        report.channels.push_back(f.file_name() + ":" + cc.alpha->name);
}

/// True when the file's alpha is straight (unassociated): OpenImageIO returns it so for files
/// that store it so, because the file was opened with oiio:UnassociatedAlpha.
bool straight_alpha(const PixelFile& f) {
    return !f.is_exr() && f.spec().get_int_attribute("oiio:UnassociatedAlpha", 0) != 0;
}

void read_colour(PixelFile& f, Plane<Rgba>& out, LoadReport& report) {
    const ColourChannels cc = colour_channels(f, "colour image");
    add_channels(f, cc, report);
    std::vector<ExrChannel> chans = cc.rgb;
    if (cc.alpha)
        chans.push_back(*cc.alpha);
    const OIIO::TypeDesc type = cc.rgb.front().type;
    const bool encoded = is_integer(type);
    const double max = encoded ? integer_max(type) : 1.0;
    // A lookup table for every code value of 8- and 16-bit sRGB files.
    std::vector<float> lut;
    if (encoded && max <= 65535.0) {
        lut.resize(std::size_t(max) + 1);
        for (std::size_t i = 0; i < lut.size(); ++i)
            lut[i] = srgb_to_linear(static_cast<float>(double(i) / max));
    }
    const auto decode = [&](float raw) {
        if (!encoded)
            return raw;
        if (!lut.empty() && raw >= 0.0f)
            return lut[std::min(std::size_t(raw), lut.size() - 1)];
        return srgb_to_linear(static_cast<float>(std::max(0.0, double(raw) / max)));
    };
    const std::vector<Plane<float>> p = f.read(chans, encoded, 0.0f);
    const bool grey = cc.rgb.size() == 1;
    const Plane<float>& r = p[0];
    const Plane<float>& g = grey ? p[0] : p[1];
    const Plane<float>& b = grey ? p[0] : p[2];
    const Plane<float>* a = cc.alpha ? &p.back() : nullptr;
    const bool straight = a && straight_alpha(f);
    const float amax = static_cast<float>(max);
    const std::size_t n = out.size();
    Rgba* dst = out.data();
    for (std::size_t i = 0; i < n; ++i) {
        const float alpha = a ? a->data()[i] / amax : 1.0f;
        const float rv = r.data()[i], gv = g.data()[i], bv = b.data()[i];
        Rgba c{.r = decode(rv), .g = decode(gv), .b = decode(bv), .a = alpha};
        if (a && encoded && !straight && alpha > 0.0f) {
            // Premultiplied sRGB code values: decode the colour itself, then premultiply again.
            const auto unpremultiplied = [&](float v) {
                return srgb_to_linear(static_cast<float>(double(v) / max) / alpha);
            };
            c = {unpremultiplied(rv), unpremultiplied(gv), unpremultiplied(bv), alpha};
        }
        if (a && (straight || encoded)) {
            c.r *= alpha;
            c.g *= alpha;
            c.b *= alpha;
        }
        dst[i] = c;
    }
}

/// The channel that holds depth: Z, Y (grey), "depth", the only channel, or else the first one.
ExrChannel depth_channel(const PixelFile& f, LoadReport& report) {
    for (const char* name : {"Z", "Y", "depth"})
        if (const auto c = f.find(name))
            return *c;
    if (f.channels().size() > 1) {
        std::string names;
        for (const ExrChannel& c : f.channels())
            names += (names.empty() ? "" : ", ") + c.name;
        report.warnings.push_back("depth image " + f.file_name() + " has channels " + names +
                                  "; depth read from " + f.channels().front().name);
    }
    return f.channels().front();
}

std::string number(double v) {
    return fmt::format("{}", v);
}

/// Decodes the depth image into planar depth (see the header); returns the provenance text.
std::string read_depth(PixelFile& f, const DepthEncoding& e, const Camera& camera,
                       Plane<float>& out, LoadReport& report) {
    const ExrChannel c = depth_channel(f, report);
    report.channels.push_back(f.file_name() + ":" + c.name);
    const bool integer = is_integer(c.type);
    const int bits = int(c.type.size()) * 8;
    if (e.near.has_value() != e.far.has_value())
        throw ParameterError("a normalised depth image needs both --depth-near and --depth-far");
    const bool normalised = e.near.has_value();
    std::string text;
    if (normalised) {
        const double near = *e.near, far = *e.far;
        if (!(std::isfinite(near) && std::isfinite(far) && near > 0 && near < far))
            throw ParameterError(
                "--depth-near and --depth-far must be finite with 0 < near < far (got " +
                number(near) + " and " + number(far) + ")");
        text = "normalised near " + number(near) + " far " + number(far) +
               (e.near_is_white ? " (near is white)" : " (near is black)");
    } else {
        if (integer && bits <= 8)
            throw FormatError(f.path(),
                              "an 8-bit depth image cannot hold metric depth; give "
                              "its range with --depth-near and --depth-far (normalised depth)");
        if (!(std::isfinite(e.scale) && e.scale > 0))
            throw ParameterError("--depth-scale must be a positive number (got " + number(e.scale) +
                                 ")");
        if (integer && e.scale == 1.0)
            report.warnings.push_back(
                "integer depth taken as whole metres (scale 1); depth cameras usually need "
                "--depth-scale 0.001 (millimetres) or 0.0002 (TUM)");
        text = "scale " + number(e.scale);
    }
    text += ", invalid raw " + number(e.invalid_raw);
    if (e.radial)
        text += ", radial";

    // Pixels outside an OpenEXR data window are no surface, like an infinite depth.
    const Plane<float> raw = std::move(f.read({c}, true, kInf).front());
    const double max = integer ? integer_max(c.type) : 1.0;
    const bool radial = e.radial && camera.kind() == ProjectionKind::Perspective;
    for (int y = 0; y < out.height(); ++y) {
        const std::span<const float> src = raw.row(y);
        const std::span<float> dst = out.row(y);
        for (int x = 0; x < out.width(); ++x) {
            const float r = src[std::size_t(x)];
            if (double(r) == e.invalid_raw || r == kInf) {
                dst[std::size_t(x)] = kInf;
                continue;
            }
            double d = r * e.scale;
            if (normalised) {
                const double t = r / max;
                d = e.near_is_white ? *e.far + t * (*e.near - *e.far)
                                    : *e.near + t * (*e.far - *e.near);
            }
            // The ray through the pixel at planar depth 1 is this long per unit of depth.
            if (radial)
                d /= glm::length(camera.camera_point({x + 0.5, y + 0.5}, 1.0));
            dst[std::size_t(x)] = static_cast<float>(d);
        }
    }
    sanitize_depth(out, 1e10f, report);
    return text;
}

// A colour covering fewer than 1 / kRareFraction of the pixels is an edge, not a material.
constexpr std::size_t kRareFraction = 1000;
constexpr std::uint32_t kUnresolved = std::numeric_limits<std::uint32_t>::max();
constexpr std::uint32_t kQueued = kUnresolved - 1;
constexpr std::uint64_t kNoMaterialKey = std::numeric_limits<std::uint64_t>::max();

/// Gives every unresolved pixel the majority material of its resolved 8 neighbours, layer by
/// layer inwards from the resolved regions, so the result does not depend on scan order.
/// Returns false when no pixel is resolved to start from.
bool fill_from_neighbours(Plane<std::uint32_t>& ids) {
    const int w = ids.width(), h = ids.height();
    const auto resolved = [&](int x, int y) { return ids.at(x, y) < kQueued; };
    std::vector<std::pair<int, int>> frontier;
    bool any_resolved = false;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (resolved(x, y)) {
                any_resolved = true;
                continue;
            }
            bool touches = false;
            for (int dy = -1; dy <= 1 && !touches; ++dy)
                for (int dx = -1; dx <= 1 && !touches; ++dx)
                    touches = ids.contains(x + dx, y + dy) && resolved(x + dx, y + dy);
            if (touches) {
                ids.at(x, y) = kQueued;
                frontier.emplace_back(x, y);
            }
        }
    if (!any_resolved)
        return false;
    std::vector<std::uint32_t> labels;
    std::vector<std::pair<int, int>> next;
    while (!frontier.empty()) {
        labels.clear();
        for (const auto& [x, y] : frontier) {
            std::array<std::pair<std::uint32_t, int>, 8> votes{};
            std::size_t count = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    if ((dx == 0 && dy == 0) || !ids.contains(x + dx, y + dy) ||
                        !resolved(x + dx, y + dy))
                        continue;
                    const std::uint32_t id = ids.at(x + dx, y + dy);
                    std::size_t k = 0;
                    while (k < count && votes[k].first != id)
                        ++k;
                    if (k == count)
                        votes[count++] = {id, 0};
                    ++votes[k].second;
                }
            std::pair<std::uint32_t, int> best = votes[0];
            for (std::size_t k = 1; k < count; ++k)
                if (votes[k].second > best.second ||
                    (votes[k].second == best.second && votes[k].first < best.first))
                    best = votes[k];
            labels.push_back(best.first);
        }
        // Commit the whole layer at once, then queue its unresolved neighbours.
        for (std::size_t i = 0; i < frontier.size(); ++i)
            ids.at(frontier[i].first, frontier[i].second) = labels[i];
        next.clear();
        for (const auto& [x, y] : frontier)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    if (ids.contains(x + dx, y + dy) && ids.at(x + dx, y + dy) == kUnresolved) {
                        ids.at(x + dx, y + dy) = kQueued;
                        next.emplace_back(x + dx, y + dy);
                    }
        frontier.swap(next);
    }
    return true;
}

/// Dense material ids from a colour-coded mask (the rule is in the header).
std::string read_id_mask(PixelFile& f, Plane<std::uint32_t>& ids, IdTable& table,
                         LoadReport& report) {
    const ColourChannels cc = colour_channels(f, "id mask");
    const OIIO::TypeDesc type = cc.rgb.front().type;
    if (!is_integer(type) || type.size() > 2)
        throw FormatError(f.path(), "an id mask must be an 8- or 16-bit integer image (PNG or "
                                    "TIFF), not " +
                                        std::string(type.c_str()));
    add_channels(f, cc, report);
    std::vector<ExrChannel> chans = cc.rgb;
    if (cc.alpha)
        chans.push_back(*cc.alpha);
    const std::vector<Plane<float>> p = f.read(chans, true, 0.0f);
    const bool grey = cc.rgb.size() == 1;
    const std::size_t n = ids.size();
    const auto key = [&](std::size_t i) -> std::uint64_t {
        if (cc.alpha && p.back().data()[i] == 0.0f)
            return kNoMaterialKey;
        const auto v = [&](std::size_t plane) {
            return std::uint64_t(std::max(0.0f, p[grey ? 0 : plane].data()[i]));
        };
        return (v(0) << 32) | (v(1) << 16) | v(2);
    };

    struct Count {
        std::size_t pixels = 0;
        std::size_t first = 0;
    };
    std::unordered_map<std::uint64_t, Count> counts;
    // Neighbouring pixels mostly share a colour: look a colour up once per run.
    std::uint64_t run_key = 0;
    Count* run = nullptr;
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint64_t k = key(i);
        if (!run || k != run_key) {
            run_key = k;
            run = &counts[k];
            run->first = run->pixels == 0 ? i : run->first;
        }
        ++run->pixels;
    }
    std::vector<std::pair<std::size_t, std::uint64_t>> materials; // (first pixel, colour)
    std::size_t rare_colours = 0, rare_pixels = 0;
    for (const auto& [k, c] : counts) {
        if (k == kNoMaterialKey)
            continue;
        if (c.pixels * kRareFraction >= n) {
            materials.emplace_back(c.first, k);
        } else {
            ++rare_colours;
            rare_pixels += c.pixels;
        }
    }
    std::sort(materials.begin(), materials.end());
    const bool wide = type.size() == 2;
    const double max = integer_max(type);
    std::unordered_map<std::uint64_t, std::uint32_t> id_of;
    for (const auto& [first, k] : materials) {
        const unsigned r = unsigned(k >> 32), g = unsigned(k >> 16 & 0xffff),
                       b = unsigned(k & 0xffff);
        const std::string name = wide ? fmt::format("#{:04X}{:04X}{:04X}", r, g, b)
                                      : fmt::format("#{:02X}{:02X}{:02X}", r, g, b);
        const auto lin = [&](unsigned v) { return srgb_to_linear(float(double(v) / max)); };
        id_of[k] = table.add(name, Rgb{lin(r), lin(g), lin(b)});
    }
    std::uint32_t* dst = ids.data();
    run_key = 0;
    std::uint32_t run_id = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint64_t k = key(i);
        if (i == 0 || k != run_key) {
            const auto it = id_of.find(k);
            run_key = k;
            run_id = k == kNoMaterialKey ? 0u : it != id_of.end() ? it->second : kUnresolved;
        }
        dst[i] = run_id;
    }
    if (!fill_from_neighbours(ids))
        throw FormatError(f.path(), "no colour of the id mask covers 0.1% of the image; an id "
                                    "mask needs flat colours");
    if (rare_pixels > 0)
        report.warnings.push_back(
            "id mask: " + std::to_string(rare_pixels) + " pixels in " +
            std::to_string(rare_colours) +
            " colours rarer than 0.1% (anti-aliased or compressed edges) took the "
            "material of their neighbours");
    return std::to_string(table.size()) + " materials";
}

/// Fills `options.intrinsics` from an Open3D intrinsics JSON sidecar when no intrinsics were
/// given: the explicit sidecar, or `<stem>.camera.json` beside the image when neither it nor
/// --fov is given. Returns the sidecar used, or an empty path.
std::filesystem::path resolve_sidecar(LoadOptions& options, const std::filesystem::path& colour,
                                      int w, int h, LoadReport& report) {
    if (options.intrinsics)
        return {};
    if (options.camera_sidecar) {
        options.intrinsics = read_intrinsics_json(*options.camera_sidecar, w, h);
        return *options.camera_sidecar;
    }
    if (options.fov_deg)
        return {};
    const std::filesystem::path beside =
        colour.parent_path() / (colour.stem().string() + ".camera.json");
    std::error_code ec;
    if (!std::filesystem::exists(beside, ec))
        return {};
    if (!is_intrinsics_json(beside)) {
        report.warnings.push_back(beside.string() +
                                  " is not an Open3D intrinsics JSON file; ignored");
        return {};
    }
    options.intrinsics = read_intrinsics_json(beside, w, h);
    return beside;
}

} // namespace

LoadResult import_image_with_depth(const std::filesystem::path& colour_path,
                                   const LoadOptions& options) {
    LoadResult result;
    LoadReport& report = result.report;
    report.format = "image+depth";

    // Open every file and check its size before any pixel is read.
    PixelFile colour(colour_path, "colour image");
    const int w = colour.width(), h = colour.height();
    std::optional<PixelFile> depth;
    if (options.depth_path) {
        depth.emplace(*options.depth_path, "depth image");
        check_same_size(*depth, "depth image", colour);
    } else if (options.strict) {
        throw FormatError(colour_path.string(),
                          "a plain image has no depth; pass --depth FILE (a 16-bit PNG with "
                          "--depth-scale, a float EXR, PFM or TIFF, or an 8-bit image with "
                          "--depth-near and --depth-far)");
    }
    std::optional<PixelFile> mask;
    if (options.id_mask_path) {
        mask.emplace(*options.id_mask_path, "id mask");
        check_same_size(*mask, "id mask", colour);
    }
    LoadOptions camera_options = options;
    const std::filesystem::path sidecar =
        resolve_sidecar(camera_options, colour_path, w, h, report);
    const Camera camera = camera_from_options(camera_options, w, h, colour_path, report);
    if (!sidecar.empty())
        report.camera_source = "sidecar " + sidecar.string();

    EPix& epix = result.epix;
    epix = EPix(camera);
    read_colour(colour, epix.colour, report);
    std::string source = "image+depth: " + colour_path.string();
    if (depth) {
        const std::string how =
            read_depth(*depth, options.depth_encoding, camera, epix.depth, report);
        report.has_depth = true;
        source += " + " + options.depth_path->string() + " " + how;
    } else {
        report.has_depth = false;
        report.warnings.push_back("no depth image given; no pixel has a surface");
        source += " + no depth";
    }
    if (mask) {
        const std::string how = read_id_mask(*mask, epix.material, epix.materials, report);
        source += "; ids " + options.id_mask_path->string() + " (" + how + ")";
    } else {
        const std::uint32_t surface = epix.materials.add("Surface");
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                epix.material.at(x, y) = epix.has_surface(x, y) ? surface : 0u;
    }
    source += "; camera " + report.camera_source;
    epix.units = {.metres_per_unit = 1.0, .up_axis = 'Z'};
    epix.source = std::move(source);
    epix.validate(colour_path.string());
    return result;
}

} // namespace capriccio::io
