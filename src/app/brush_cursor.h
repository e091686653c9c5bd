#pragma once
/// The brush cursor's perspective footprint (the outline App::draw_brush_cursor draws).
#include <vector>

#include <glm/vec2.hpp>

#include "capriccio/document/document.h"

namespace capriccio::app {

/// The outline, in image pixel coordinates, of a disc of `radius` scene units lying on the
/// surface under `image_point` (its tangent plane), as `segments` points; empty over the
/// background or where the disc reaches behind the camera.
std::vector<glm::dvec2> perspective_footprint(const Document& document, glm::dvec2 image_point,
                                              double radius, int segments);

} // namespace capriccio::app
