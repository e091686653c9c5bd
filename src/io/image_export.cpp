#include "capriccio/io/image_export.h"

#include "capriccio/io/file_io.h"

#include "capriccio/core/error.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <algorithm>
#include <cmath>
#include <random>
#include <string_view>
#include <system_error>

namespace capriccio {
namespace {

unsigned char to_byte(float linear) {
    const float v = std::clamp(linear_to_srgb(std::max(linear, 0.0f)), 0.0f, 1.0f);
    return static_cast<unsigned char>(std::lround(v * 255.0f));
}

} // namespace

void save_display_image(const Plane<Rgba>& colour, const std::filesystem::path& path,
                        bool keep_alpha) {
    const int w = colour.width(), h = colour.height(), nc = keep_alpha ? 4 : 3;
    std::vector<unsigned char> bytes(std::size_t(w) * std::size_t(h) * std::size_t(nc));
    for (std::size_t i = 0; i < colour.size(); ++i) {
        const Rgba p = colour.pixels()[i];
        unsigned char* out = &bytes[i * std::size_t(nc)];
        if (keep_alpha) {
            const float a = std::clamp(p.a, 0.0f, 1.0f);
            const float inv = a > 0 ? 1.0f / a : 0.0f;
            out[0] = to_byte(p.r * inv);
            out[1] = to_byte(p.g * inv);
            out[2] = to_byte(p.b * inv);
            out[3] = static_cast<unsigned char>(std::lround(a * 255.0f));
        } else {
            const float paper = 1.0f - std::clamp(p.a, 0.0f, 1.0f); // premultiplied over white
            out[0] = to_byte(p.r + paper);
            out[1] = to_byte(p.g + paper);
            out[2] = to_byte(p.b + paper);
        }
    }
    auto out = OIIO::ImageOutput::create(path.string());
    if (!out)
        throw FileError(path.string(), "no writer for this file type (" + OIIO::geterror() + ")");
    OIIO::ImageSpec spec(w, h, nc, OIIO::TypeDesc::UINT8);
    // Encoded in memory, then written with every write checked: OpenImageIO's PNG writer does
    // not report a failed write, so on a full disk a truncated picture would replace the old one.
    std::vector<unsigned char> encoded;
    OIIO::Filesystem::IOVecOutput proxy(encoded);
    const bool in_memory = out->supports("ioproxy") && out->set_ioproxy(&proxy);
    const std::string tmp = in_memory ? path.string() : temporary_sibling(path).string();
    bool ok = out->open(tmp, spec) && out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
    ok = out->close() && ok;
    const std::string error = out->geterror();
    out.reset();
    if (!in_memory) {
        commit_temporary(tmp, path, ok, "cannot write the image", error);
        return;
    }
    if (!ok)
        throw FileError(path.string(), "cannot encode the image (" + error + ")");
    write_text_file_atomically(
        path, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
}

} // namespace capriccio
