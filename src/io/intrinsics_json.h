#pragma once
// Reads pinhole intrinsics from an Open3D-style JSON file (PinholeCameraIntrinsic::
// write_pinhole_camera_intrinsic): {"width": W, "height": H, "intrinsic_matrix": [9 numbers]},
// the 3×3 matrix stored column-major, i.e. [fx, 0, 0, 0, fy, 0, cx, cy, 1].
#include <filesystem>

#include "capriccio/io/load.h"

namespace capriccio::io {

/// The intrinsics in `path`, in OpenCV convention (pixel centres at integers). Throws FileError
/// when the file cannot be read, FormatError when it is not such a JSON file, the matrix is not
/// a pinhole matrix, or its width and height differ from `expected_width` × `expected_height`.
CameraIntrinsicsCv read_intrinsics_json(const std::filesystem::path& path, int expected_width,
                                        int expected_height);

/// True when `path` is a readable JSON object with an "intrinsic_matrix" (an Open3D intrinsics
/// file rather than, say, a Blender camera sidecar). Never throws.
bool is_intrinsics_json(const std::filesystem::path& path) noexcept;

} // namespace capriccio::io
