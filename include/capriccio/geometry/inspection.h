#pragma once
/// False-colour pictures of the derived geometry, for `capriccio inspect` and inspection views.
#include <cstdint>
#include <filesystem>
#include <string>

#include "capriccio/core/colour.h"
#include "capriccio/core/epix.h"
#include "capriccio/geometry/geometry.h"

namespace capriccio {

/// Which buffer a picture shows.
enum class InspectionView {
    Normals,      ///< world normal n as RGB (n + 1) / 2; background black
    Planes,       ///< a distinct hue per plane id; no plane (curved) grey, background black
    Orientations, ///< a distinct hue per orientation id; none grey, background black
    Edges,        ///< silhouette red, crease green, material boundary blue
    Depth,        ///< near white to far black (logarithmic); background dark blue
};

/// Parses "normals", "planes", "orientations", "edges" or "depth"; throws ParameterError.
InspectionView parse_inspection_view(const std::string& name);

/// The picture, display-referred sRGB values in [0, 1], alpha 1.
Plane<Rgba> inspection_image(const EPix& epix, const Geometry& geometry, InspectionView view);

/// Writes `image` as an 8-bit sRGB PNG (or any format OpenImageIO knows by the extension).
/// Throws FileError when it cannot be written.
void write_inspection_png(const Plane<Rgba>& image, const std::filesystem::path& path);

} // namespace capriccio
