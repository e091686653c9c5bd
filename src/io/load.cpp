// The one entry point for opening files: an explicit list of loaders, tried in order.
#include "capriccio/io/load.h"

#include "capriccio/core/error.h"
#include "capriccio/io/epix_file.h"
#include "io/exr_import.h"
#include "io/exr_reader.h"
#include "io/image_depth_import.h"
#include "io/import_support.h"

#include <algorithm>
#include <fstream>

namespace capriccio {
namespace {

std::string lower_extension(const std::filesystem::path& p) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

} // namespace

LoadResult load(const std::filesystem::path& path, const LoadOptions& options) {
    const std::string p = path.string();
    io::check_readable_file(path);
    const std::string ext = lower_extension(path);
    if (ext == ".epx" || ext == ".epp")
        throw FormatError(p, "Informatix Piranesi EPix (.epx/.epp) is a proprietary format with "
                             "no public specification and is not supported; export an OpenEXR "
                             "with depth from the modeler instead");
    if (io::is_exr_file(path)) {
        io::ExrReader exr(path);
        if (exr.number_attribute("epix/version"))
            return io::read_epix_file(exr);
        if (io::is_blender_multilayer(exr))
            return io::import_blender_multilayer(exr, options);
        return io::import_renderer_exr(exr, options);
    }
    return io::import_image_with_depth(path, options);
}

} // namespace capriccio
