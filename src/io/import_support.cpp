#include "io/import_support.h"

#include "capriccio/core/error.h"

#include <cmath>
#include <cstddef>
#include <fstream>

namespace capriccio::io {

void check_readable_file(const std::filesystem::path& path) {
    const std::string p = path.string();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        throw FileError(p, "no such file");
    if (std::filesystem::is_directory(path, ec))
        throw FileError(p, "is a folder, not a file");
    if (!std::ifstream(path, std::ios::binary))
        throw FileError(p, "cannot be opened for reading");
}

void sanitize_depth(Plane<float>& depth, float background, LoadReport& report) {
    std::size_t nan = 0, negative = 0;
    const float inf = std::numeric_limits<float>::infinity();
    for (float& d : depth.pixels()) {
        nan += std::isnan(d) ? 1 : 0;
        negative += d <= 0.0f ? 1 : 0;
        d = (std::isnan(d) || d <= 0.0f || d >= background) ? inf : d;
    }
    if (nan > 0)
        report.warnings.push_back(std::to_string(nan) +
                                  " depth values are NaN; treated as no surface");
    if (negative > 0)
        report.warnings.push_back(std::to_string(negative) +
                                  " depth values are zero or negative; treated as no surface");
}

Camera camera_from_fov(double fov_deg, int width, int height) {
    if (!(fov_deg > 0 && fov_deg < 180))
        throw ParameterError("--fov must be between 0 and 180 degrees");
    const double f = 0.5 * width / std::tan(0.5 * fov_deg * M_PI / 180.0);
    // Camera +X = world +X, camera +Y (up) = world +Z, camera +Z (forward) = world +Y.
    const glm::dmat4 world_to_camera(1, 0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 1);
    return Camera(world_to_camera, ProjectionKind::Perspective,
                  {.fx = f, .fy = f, .cx = 0.5 * width, .cy = 0.5 * height}, width, height);
}

Camera camera_from_options(const LoadOptions& options, int width, int height,
                           const std::filesystem::path& path, LoadReport& report) {
    if (options.intrinsics) {
        const auto& k = *options.intrinsics;
        const glm::dmat4 world_to_camera(1, 0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 1);
        report.has_camera = true;
        report.camera_source = "intrinsics";
        // OpenCV puts pixel centres at integers; Capriccio at half-integers.
        return Camera(world_to_camera, ProjectionKind::Perspective,
                      {.fx = k.fx, .fy = k.fy, .cx = k.cx + 0.5, .cy = k.cy + 0.5}, width, height);
    }
    if (options.fov_deg) {
        report.has_camera = true;
        report.camera_source = "--fov";
        return camera_from_fov(*options.fov_deg, width, height);
    }
    if (options.strict)
        throw FormatError(path.string(), "the file records no camera; give --fov DEGREES or "
                                         "--camera FILE.json");
    report.has_camera = false;
    report.camera_source = "default";
    report.warnings.push_back("no camera in the file; a 50 degree field of view is assumed");
    return camera_from_fov(50.0, width, height);
}

} // namespace capriccio::io
