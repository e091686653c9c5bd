#pragma once
// Reads channels of an OpenEXR file (all parts) by name through OpenImageIO, onto the display
// window of the first part, with size limits checked before anything is allocated. The file may
// be a byte range of another file (an entry stored in a document's zip archive).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <glm/mat4x4.hpp>

#include "capriccio/core/plane.h"

namespace capriccio::io {

/// One channel of one part (OIIO subimage) of the file.
struct ExrChannel {
    int part = 0;
    int index = 0;
    std::string name;
    OIIO::TypeDesc type;
};

/// Where read_into puts one channel: converted to `type` (FLOAT or UINT32), into the element
/// at `first` (the display window's top left pixel, the component's offset applied) and every
/// `stride` bytes after it, row after row of the display window.
struct ChannelTarget {
    ExrChannel channel;
    OIIO::TypeDesc type;
    std::byte* first = nullptr;
    std::size_t stride = 0;
};

class ExrReader {
public:
    /// Opens `path`; throws FileError (cannot open), FormatError (not an OpenEXR file or broken
    /// header) or LimitError (display or data window beyond the image limits).
    explicit ExrReader(const std::filesystem::path& path);
    /// Opens the `size` bytes at `offset` in `path` as an OpenEXR file (read in place, never
    /// copied out); errors name `path`.
    ExrReader(const std::filesystem::path& path, std::uint64_t offset, std::uint64_t size);
    ~ExrReader();

    const std::filesystem::path& path() const noexcept { return m_path; }
    /// Size of the display window of the first part: the size of the EPix.
    int width() const noexcept { return m_width; }
    int height() const noexcept { return m_height; }
    int parts() const noexcept { return int(m_specs.size()); }
    const OIIO::ImageSpec& spec(int part = 0) const { return m_specs.at(std::size_t(part)); }

    /// Every channel of every part, in file order.
    const std::vector<ExrChannel>& channels() const noexcept { return m_channels; }
    /// The first channel called exactly `name`, or (when `ignore_case`) the first that matches
    /// without regard to case.
    std::optional<ExrChannel> find(std::string_view name, bool ignore_case = false) const;

    /// Reads float channels (each part is decoded once and kept), placed on the display
    /// window; pixels outside the part's data window get `fill`. Throws FormatError on truncated
    /// data.
    std::vector<Plane<float>> read_floats(const std::vector<ExrChannel>& channels, float fill);
    Plane<float> read_float(const ExrChannel& channel, float fill) {
        return std::move(read_floats({channel}, fill).front());
    }
    /// Reads a UINT channel exactly (no float conversion), 0 outside the data window.
    Plane<std::uint32_t> read_uint(const ExrChannel& channel);
    /// Reads every target in one pass over the file, decoding a band of scanlines at a time
    /// straight into the targets (a part already decoded whole is read from memory). Pixels
    /// outside a part's data window are left as they are.
    void read_into(const std::vector<ChannelTarget>& targets);

    /// A string attribute of part `part`, if present.
    std::optional<std::string> string_attribute(std::string_view name, int part = 0) const;
    /// A float or int attribute of part `part`, if present.
    std::optional<double> number_attribute(std::string_view name, int part = 0) const;
    /// A 4×4 matrix attribute (e.g. `worldToCamera`), converted from the file's row-vector layout
    /// to glm's column-vector form, so that `m * p` applies it.
    std::optional<glm::dmat4> matrix_attribute(std::string_view name, int part = 0) const;

private:
    std::filesystem::path m_path;
    std::unique_ptr<OIIO::Filesystem::IOProxy> m_range; // outlives m_input, which reads it
    std::unique_ptr<OIIO::ImageInput> m_input;
    std::vector<OIIO::ImageSpec> m_specs;
    std::vector<ExrChannel> m_channels;
    int m_width = 0;
    int m_height = 0;
    // Every channel of a part decoded once, in its own type: OpenEXR decompresses whole
    // scanline blocks whatever channels are asked for, so reading channel by channel would
    // decode the file once per channel. Channels are converted from it on request.
    std::vector<std::unique_ptr<std::byte[]>> m_decoded;
    const std::byte* decoded(int part);
    void open_parts();
    /// Converts target `t` from `rows`, which hold data-window rows [row0, row1) of its part,
    /// native channels [chbegin, chend) of each pixel.
    void scatter(const ChannelTarget& t, const std::byte* rows, int row0, int row1, int chbegin,
                 int chend) const;
};

/// True when the first bytes of `path` are the OpenEXR magic number.
bool is_exr_file(const std::filesystem::path& path);

} // namespace capriccio::io
