#include "capriccio/document/document_export.h"

#include "capriccio/core/error.h"
#include "capriccio/io/epix_file.h"
#include "capriccio/io/file_io.h"
#include "io/zip_archive.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>
#include <unistd.h>

namespace capriccio {
namespace {

std::string lower_extension(const std::filesystem::path& path) {
    std::string e = path.extension().string();
    std::transform(e.begin(), e.end(), e.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return e;
}

/// Scene-linear premultiplied RGBA as sRGB-encoded channels in [0, 1]: un-premultiplied with
/// alpha kept, or composited over white paper.
std::vector<float> display_values(const Plane<Rgba>& colour, bool keep_alpha) {
    const int nc = keep_alpha ? 4 : 3;
    std::vector<float> out(colour.size() * std::size_t(nc));
    auto encode = [](float linear) {
        return std::clamp(linear_to_srgb(std::max(linear, 0.0f)), 0.0f, 1.0f);
    };
    for (std::size_t i = 0; i < colour.size(); ++i) {
        const Rgba p = colour.pixels()[i];
        float* o = &out[i * std::size_t(nc)];
        const float a = std::clamp(p.a, 0.0f, 1.0f);
        if (keep_alpha) {
            const float inv = a > 0 ? 1.0f / a : 0.0f;
            o[0] = encode(p.r * inv);
            o[1] = encode(p.g * inv);
            o[2] = encode(p.b * inv);
            o[3] = a;
        } else {
            o[0] = encode(p.r + 1 - a);
            o[1] = encode(p.g + 1 - a);
            o[2] = encode(p.b + 1 - a);
        }
    }
    return out;
}

/// Writes a display picture at `path` (to a name the caller commits), quantised by OIIO from
/// float to `bits` with the print resolution.
void write_display(const Plane<Rgba>& colour, const std::string& format,
                   const std::filesystem::path& path, const ExportOptions& o, bool keep_alpha) {
    const int nc = keep_alpha ? 4 : 3;
    const std::vector<float> values = display_values(colour, keep_alpha);
    auto out = OIIO::ImageOutput::create(format);
    if (!out)
        throw FileError(path.string(), "no writer for " + format);
    OIIO::ImageSpec spec(colour.width(), colour.height(), nc,
                         o.bits == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8);
    if (keep_alpha)
        spec.alpha_channel = 3;
    spec.attribute("oiio:ColorSpace", "sRGB");
    spec.attribute("ResolutionUnit", "in");
    spec.attribute("XResolution", float(o.dpi));
    spec.attribute("YResolution", float(o.dpi));
    if (format == "jpeg")
        spec.attribute("Compression", fmt::format("jpeg:{}", o.jpeg_quality));
    bool ok =
        out->open(path.string(), spec) && out->write_image(OIIO::TypeDesc::FLOAT, values.data());
    ok = out->close() && ok;
    if (!ok)
        throw FileError(path.string(), "cannot write: " + out->geterror());
}

/// Halves until the longer side is at most `side` (box filter), for thumbnails.
Plane<Rgba> shrunk(const Plane<Rgba>& in, int side) {
    Plane<Rgba> p = in;
    while (std::max(p.width(), p.height()) > side) {
        Plane<Rgba> half(std::max(1, p.width() / 2), std::max(1, p.height() / 2));
        for (int y = 0; y < half.height(); ++y)
            for (int x = 0; x < half.width(); ++x) {
                Rgba s{0, 0, 0, 0};
                for (int j = 0; j < 2; ++j)
                    for (int i = 0; i < 2; ++i) {
                        const Rgba& q = p.at(std::min(2 * x + i, p.width() - 1),
                                             std::min(2 * y + j, p.height() - 1));
                        s = {s.r + q.r, s.g + q.g, s.b + q.b, s.a + q.a};
                    }
                half.at(x, y) = {s.r / 4, s.g / 4, s.b / 4, s.a / 4};
            }
        p = std::move(half);
    }
    return p;
}

std::string xml_escaped(const std::string& s) {
    std::string out;
    for (char c : s)
        switch (c) {
        case '&':
            out += "&amp;";
            break;
        case '<':
            out += "&lt;";
            break;
        case '>':
            out += "&gt;";
            break;
        case '"':
            out += "&quot;";
            break;
        default:
            out += c;
        }
    return out;
}

/// OpenRaster: the painting on top (visible), the checkpoints under it (hidden), the input
/// render at the bottom (hidden), each an 8-bit sRGB PNG with alpha.
void write_openraster(const DocumentSnapshot& d, const std::filesystem::path& path,
                      const ExportOptions& o) {
    static std::atomic<int> counter{0};
    const std::filesystem::path scratch = std::filesystem::temp_directory_path() /
                                          fmt::format("capriccio-ora-{}-{}", ::getpid(), counter++);
    std::filesystem::create_directories(scratch);
    struct Layer {
        std::string name, file;
        const Plane<Rgba>* colour;
        bool visible;
    };
    std::vector<Layer> layers{{"Painting", "data/painting.png", &d.canvas, true}};
    int i = 0;
    for (const auto& [name, picture] : d.checkpoints)
        layers.push_back({"Checkpoint: " + name, fmt::format("data/checkpoint{}.png", i++),
                          picture.get(), false});
    layers.push_back({"Input render", "data/input.png", &d.input->colour, false});
    const ExportOptions png{.bits = 8, .dpi = o.dpi};
    const std::filesystem::path temporary = temporary_sibling(path);
    try {
        std::string stack = fmt::format(
            "<?xml version='1.0' encoding='UTF-8'?>\n<image version=\"0.0.3\" w=\"{}\" h=\"{}\" "
            "xres=\"{}\" yres=\"{}\">\n <stack>\n",
            d.canvas.width(), d.canvas.height(), std::lround(o.dpi), std::lround(o.dpi));
        for (const Layer& l : layers) {
            write_display(*l.colour, "png", scratch / std::filesystem::path(l.file).filename(), png,
                          true);
            stack += fmt::format("  <layer name=\"{}\" src=\"{}\" x=\"0\" y=\"0\" opacity=\"1.0\" "
                                 "visibility=\"{}\" composite-op=\"svg:src-over\"/>\n",
                                 xml_escaped(l.name), l.file, l.visible ? "visible" : "hidden");
        }
        stack += " </stack>\n</image>\n";
        write_display(d.canvas, "png", scratch / "mergedimage.png", png, true);
        write_display(shrunk(d.canvas, 256), "png", scratch / "thumbnail.png", png, true);
        io::ZipWriter zip(temporary);
        zip.add("mimetype", std::string("image/openraster")); // first and stored (the spec)
        zip.add("stack.xml", stack);
        for (const Layer& l : layers)
            zip.add_file(l.file, scratch / std::filesystem::path(l.file).filename());
        zip.add_file("mergedimage.png", scratch / "mergedimage.png");
        zip.add_file("Thumbnails/thumbnail.png", scratch / "thumbnail.png");
        zip.finish();
    } catch (const std::exception& e) {
        std::error_code ec;
        std::filesystem::remove_all(scratch, ec);
        commit_temporary(temporary, path, false, "cannot write the OpenRaster file", e.what());
    }
    std::error_code ec;
    std::filesystem::remove_all(scratch, ec);
    commit_temporary(temporary, path, true, "cannot write the OpenRaster file", "");
}

} // namespace

void export_document(const DocumentSnapshot& d, const std::filesystem::path& path,
                     const ExportOptions& o) {
    if (o.bits != 8 && o.bits != 16)
        throw ParameterError(fmt::format("export: bits must be 8 or 16, not {}", o.bits));
    if (!(o.dpi > 0 && o.dpi < 1e6))
        throw ParameterError(fmt::format("export: the resolution must be positive, not {}", o.dpi));
    if (o.jpeg_quality < 1 || o.jpeg_quality > 100)
        throw ParameterError("export: JPEG quality must be in [1, 100]");
    const std::string ext = lower_extension(path);
    if (ext == ".exr") {
        save_epix(current_epix(d), path);
        return;
    }
    if (ext == ".ora") {
        write_openraster(d, path, o);
        return;
    }
    std::string format;
    if (ext == ".png")
        format = "png";
    else if (ext == ".tif" || ext == ".tiff")
        format = "tiff";
    else if (ext == ".jpg" || ext == ".jpeg")
        format = "jpeg";
    else
        throw ParameterError("export: unknown picture type '" + ext +
                             "' (png, tif, jpg, exr, ora)");
    if (format == "jpeg" && o.bits != 8)
        throw ParameterError("export: JPEG is 8 bits per channel only");
    const std::filesystem::path temporary = temporary_sibling(path);
    try {
        write_display(d.canvas, format, temporary, o, o.keep_alpha && format != "jpeg");
    } catch (const std::exception& e) {
        commit_temporary(temporary, path, false, "cannot export", e.what());
    }
    commit_temporary(temporary, path, true, "cannot export", "");
}

} // namespace capriccio
