#pragma once
/// What the info bar says about the pixel under the cursor.
#include <cstdint>
#include <optional>
#include <string>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "capriccio/core/colour.h"
#include "capriccio/document/document.h"
#include "capriccio/geometry/geometry.h"

namespace capriccio::app {

struct PixelInfo {
    int x = 0, y = 0;                     ///< image pixel
    Rgba colour;                          ///< the canvas, scene-linear premultiplied
    float depth = 0;                      ///< planar depth, scene units; +inf for no surface
    std::optional<glm::dvec3> world{};    ///< world position of the pixel centre on the surface
    std::string material{};               ///< material name, "none" for no material
    std::optional<std::uint32_t> plane{}; ///< plane id when the geometry is known (0 = none)
    double metres_per_unit = 1;
};

/// The pixel of `document` under image point `image` (continuous pixel coordinates), or nothing
/// outside the image. `geometry` may be null.
std::optional<PixelInfo> pixel_info(const Document& document, const Geometry* geometry,
                                    glm::dvec2 image);

/// One line: "x 480  y 300  depth 23.412 m  world (1.234, -5.678, 0.000)  material Brick  plane 3".
std::string format_pixel_info(const PixelInfo& info);

} // namespace capriccio::app
