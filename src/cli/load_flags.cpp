#include "capriccio/core/error.h"
#include "commands.h"

namespace capriccio::cli {

void LoadFlags::add_to(CLI::App& c) {
    LoadOptions& o = options;
    c.add_option_function<double>(
         "--fov", [&o](double v) { o.fov_deg = v; },
         "Horizontal field of view in degrees, for files without a camera")
        ->check(CLI::Range(0.01, 179.99));
    c.add_option("--intrinsics", intrinsics,
                 "fx,fy,cx,cy in pixels (OpenCV convention), for photographs")
        ->delimiter(',')
        ->expected(4);
    c.add_option_function<std::string>(
        "--camera", [&o](const std::string& v) { o.camera_sidecar = v; },
        "Camera sidecar JSON (Blender exporter, or Open3D intrinsics)");
    c.add_option_function<std::string>(
        "--depth", [&o](const std::string& v) { o.depth_path = v; },
        "Depth image for a plain colour image (EXR, PFM, TIFF, 16-bit PNG)");
    c.add_option("--depth-scale", o.depth_encoding.scale,
                 "Scene units per raw depth value (TUM: 0.0002, millimetres: 0.001)")
        ->check(CLI::PositiveNumber);
    c.add_option("--depth-near", depth_near, "Normalised depth: distance of white");
    c.add_option("--depth-far", depth_far, "Normalised depth: distance of black");
    c.add_flag("--depth-near-black", near_is_black,
               "Normalised depth: black is near (default: white is near)");
    c.add_flag("--depth-radial", o.depth_encoding.radial,
               "Depth is distance from the eye, not along the view axis");
    c.add_option_function<std::string>(
        "--ids", [&o](const std::string& v) { o.id_mask_path = v; },
        "Colour-coded material id mask (PNG)");
}

LoadOptions LoadFlags::finish() const {
    LoadOptions o = options;
    const LoadFlags& p = *this;
    if (!p.intrinsics.empty()) {
        if (p.intrinsics[0] <= 0 || p.intrinsics[1] <= 0)
            throw ParameterError("--intrinsics: focal lengths must be positive");
        o.intrinsics =
            CameraIntrinsicsCv{p.intrinsics[0], p.intrinsics[1], p.intrinsics[2], p.intrinsics[3]};
    }
    if ((p.depth_near >= 0) != (p.depth_far >= 0))
        throw ParameterError("--depth-near and --depth-far go together");
    if (p.depth_near >= 0) {
        if (!(p.depth_far > p.depth_near))
            throw ParameterError("--depth-far must be greater than --depth-near");
        o.depth_encoding.near = p.depth_near;
        o.depth_encoding.far = p.depth_far;
        o.depth_encoding.near_is_white = !p.near_is_black;
        // Black marks "no surface" only where black is the far end (architectural renderers
        // paint the sky black); with black near, black is a real depth.
        if (p.near_is_black)
            o.depth_encoding.invalid_raw = -1.0;
    }
    return o;
}

} // namespace capriccio::cli
