#pragma once
/// Built-in sample scenes of exactly known geometry, ray cast on the CPU.
///
/// The world is in metres, Z up, with the ground plane at z = 0 (`EPix::units` = {1.0, 'Z'}).
/// Every pixel is the nearest hit of the ray through its centre, so the planes are exact: depth
/// is the planar camera-space z of the hit, normals are the analytic unit world normals of the
/// surface (facing the camera), and every geometry pixel unprojects onto its primitive.
///
/// What each plane holds:
/// - colour: scene-linear Rec.709, premultiplied, alpha 1 everywhere. Geometry is lit by a fixed
///   sun (Lambert, with hard shadows) plus sky ambient, with a little haze in perspective. The sky
///   is painted too (a gradient, alpha 1), because colour is what the artist sees; sky pixels are
///   told apart by depth +inf, material 0 and object 0.
/// - depth: camera-space z in metres; +inf for the sky.
/// - material: dense ids 1..n of architectural materials ("Ground", "Street", "Brick", ...) with
///   display colours; 0 for the sky.
/// - object: one id per primitive ("Ground", "Block 3", "Column 2", ...); 0 for the sky.
/// - normal: unit world normals; (0, 0, 0) for the sky.
#include <cstdint>
#include <string>
#include <vector>

#include "capriccio/core/epix.h"

namespace capriccio {

/// Names of the built-in sample scenes, in a stable order: "boxes", "city", "city_aerial",
/// "courtyard".
std::vector<std::string> sample_scene_names();

/// How to render a sample scene.
struct SampleOptions {
    int width = 960;  ///< image width in pixels
    int height = 600; ///< image height in pixels
    /// Orthographic (an axonometric view from above at an angle) instead of perspective.
    bool orthographic = false;
    /// Varies the city's block heights, splits and materials; the other scenes ignore it.
    std::uint32_t seed = 1;
    /// Worker threads; 0 (or less) uses every core. The image does not depend on it.
    int threads = 0;
};

/// Renders the named sample scene. Throws ParameterError for an unknown name (the message lists
/// the known names) or a non-positive image size, LimitError beyond the image limits.
EPix render_sample_scene(const std::string& name, const SampleOptions& options = {});

} // namespace capriccio
