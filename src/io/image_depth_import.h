#pragma once
// Imports a plain image with a separate depth image and an optional colour-coded id mask: what
// depth cameras (TUM, Redwood, Kinect-class sensors) and architects' renderers hand over.
//
// Colour: 8- and 16-bit integer images are sRGB-encoded and decoded to scene-linear; float
// images (EXR, PFM, float TIFF) are taken as linear. Alpha comes from the file (else 1); the
// EPix colour is premultiplied. Greyscale is replicated to RGB.
//
// Depth (options.depth_path, decoded by options.depth_encoding), per pixel:
// - raw == invalid_raw: no surface;
// - normalised (near and far both set; 8- or 16-bit integer, or float in [0, 1]): t = raw / max,
//   depth = far + t·(near − far) when near_is_white (white is near), else near + t·(far − near);
// - metric (float or 16-bit integer): depth = raw × scale, raw being the integer value for
//   integer images; 8-bit images must be normalised;
// - radial: the value is the distance from the eye and becomes planar depth;
// then sanitize_depth. Depth is in metres; the world is camera_from_options' (Z up).
//
// Id mask (options.id_mask_path, 8- or 16-bit integer, RGB or grey): each exact colour covering
// at least 0.1% of the pixels is a material, numbered 1..n in order of first appearance
// (row-major scan), named "#RRGGBB" ("#RRRRGGGGBBBB" for 16-bit masks) and displayed in that
// colour. Black is a material like any other; only pixels with alpha 0 (masks with alpha) have
// no material. Rarer colours are anti-aliased or compressed edges: each such pixel takes the
// most common material among its 8 neighbours (ties: the smaller id), growing inwards from the
// flat regions, so a blended band of any width is filled. Without a mask every pixel with depth
// gets the one material "Surface".
//
// Camera: options.intrinsics, else the Open3D intrinsics JSON options.camera_sidecar, else
// --fov, else `<stem>.camera.json` beside the colour image when it holds intrinsics (see
// camera_from_options for the strict / lenient default).
#include <filesystem>

#include "capriccio/io/load.h"

namespace capriccio::io {

/// Colour from `colour_path`, depth from options.depth_path, ids from options.id_mask_path.
/// Throws FileError (missing or unreadable file), FormatError (not an image, sizes that differ,
/// an undecodable depth encoding, no depth in strict mode), LimitError (an image beyond the
/// image limits, checked before any pixel is read) or ParameterError (bad near / far).
LoadResult import_image_with_depth(const std::filesystem::path& colour_path,
                                   const LoadOptions& options);

} // namespace capriccio::io
