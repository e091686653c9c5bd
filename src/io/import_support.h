#pragma once
// Small pieces every importer shares: cleaning depth, cameras from a field of view.
#include <filesystem>
#include <limits>
#include <string>

#include "capriccio/core/camera.h"
#include "capriccio/core/plane.h"
#include "capriccio/io/load.h"

namespace capriccio::io {

/// Throws FileError when `path` is missing, a folder, or cannot be opened for reading.
void check_readable_file(const std::filesystem::path& path);

/// Turns values that are not a surface into +inf: NaN, zero or negative values (reported in
/// `report.warnings` with their count, as broken data), and values at or beyond `background`
/// (a renderer's "no hit" marker such as Cycles' 1e10, not reported).
void sanitize_depth(Plane<float>& depth, float background, LoadReport& report);

/// A perspective camera at the origin looking down +Y with Z up (world = the camera's frame
/// rotated to Z up), with the horizontal field of view `fov_deg`.
Camera camera_from_fov(double fov_deg, int width, int height);

/// The camera the options give for a file without one: intrinsics, else --fov; when neither is
/// given, throws FormatError naming `path` (strict) or returns a 50° default (lenient).
Camera camera_from_options(const LoadOptions& options, int width, int height,
                           const std::filesystem::path& path, LoadReport& report);

} // namespace capriccio::io
