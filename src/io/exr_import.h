#pragma once
// Importers for OpenEXR files from renderers: Blender's multilayer files and any EXR with Z,
// camera matrices and Cryptomatte.
#include "capriccio/io/load.h"
#include "io/exr_reader.h"

namespace capriccio::io {

/// True when the file has Blender's `<ViewLayer>.<Pass>.<Channel>` layout (Combined or Depth).
bool is_blender_multilayer(const ExrReader& exr);

/// Blender 3.x–5.x multilayer EXR, with the camera from a sidecar (options.camera_sidecar or
/// `<stem>.camera.json`) or options.fov_deg.
LoadResult import_blender_multilayer(ExrReader& exr, const LoadOptions& options);

/// Any other EXR: RGBA, Z (in any part), worldToCamera/worldToNDC, Cryptomatte layers.
LoadResult import_renderer_exr(ExrReader& exr, const LoadOptions& options);

/// Sets material and object ids (with coverage and names) from the file's Cryptomatte layers.
/// A layer named like a material gives materials, one named like an object gives objects; when
/// no material layer exists, the first other layer gives materials too. Returns true when
/// materials were set.
bool apply_cryptomatte(ExrReader& exr, EPix& epix, LoadReport& report);

} // namespace capriccio::io
