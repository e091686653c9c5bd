#pragma once
/// One `load` for everything Capriccio opens: its own EPix files, Blender multilayer EXRs,
/// Cryptomatte EXRs from any renderer, EXRs with Z and camera matrices, and plain images with
/// a separate depth image.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "capriccio/core/epix.h"

namespace capriccio {

/// How a depth image's values become planar depth in scene units.
struct DepthEncoding {
    /// Metric: depth = raw × scale (raw is the integer value for 16-bit PNGs, the float otherwise).
    double scale = 1.0;
    /// Normalised: raw in [0, 1] maps linearly between `near` and `far`; white (1) is `near`
    /// when `near_is_white`, else black (0) is. Set both `near` and `far` to use it.
    std::optional<double> near, far;
    bool near_is_white = true;
    /// Radial (distance from the eye) instead of planar (along the view axis).
    bool radial = false;
    /// Raw values equal to this mean "no measurement" (0 for depth cameras).
    double invalid_raw = 0.0;
};

/// Pinhole intrinsics in OpenCV/Open3D convention: pixel centres at integer coordinates.
struct CameraIntrinsicsCv {
    double fx = 0, fy = 0, cx = 0, cy = 0;
};

/// What the user can tell `load` about a file that does not say it itself.
struct LoadOptions {
    /// Horizontal field of view in degrees, for files without a camera.
    std::optional<double> fov_deg;
    /// Intrinsics, for files without a camera (photographs).
    std::optional<CameraIntrinsicsCv> intrinsics;
    /// A camera sidecar (Blender add-on JSON, or Open3D intrinsics JSON); by default
    /// `<stem>.camera.json` beside the file is used when present.
    std::optional<std::filesystem::path> camera_sidecar;
    /// For plain images: the depth image, how to decode it, and an optional colour-coded id mask.
    std::optional<std::filesystem::path> depth_path;
    DepthEncoding depth_encoding;
    std::optional<std::filesystem::path> id_mask_path;
    /// When false, files without depth or camera load anyway (depth +inf, a default camera):
    /// `capriccio info` describes any file; painting needs `true`.
    bool strict = true;
};

/// What a load found besides the EPix, for `capriccio info` and for messages.
struct LoadReport {
    std::string format;                ///< e.g. "epix", "blender-multilayer", "image+depth"
    std::vector<std::string> channels; ///< channels read, as named in the file
    bool has_depth = false;
    bool has_camera = false;
    std::string camera_source; ///< "file", "sidecar <path>", "--fov", "intrinsics", "default"
    std::vector<std::string> warnings; ///< NaN or negative depth, disagreements, defaults used
};

struct LoadResult {
    EPix epix;
    LoadReport report;
};

/// Loads `path`, recognising what it is. Throws FileError, FormatError, LimitError or
/// ParameterError with one clear line.
LoadResult load(const std::filesystem::path& path, const LoadOptions& options = {});

/// Loads and returns just the EPix.
inline EPix load_epix(const std::filesystem::path& path, const LoadOptions& options = {}) {
    return load(path, options).epix;
}

} // namespace capriccio
