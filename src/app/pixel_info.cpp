#include "pixel_info.h"

#include <cmath>

#include <fmt/format.h>

namespace capriccio::app {
namespace {

/// `v` as printed with three decimals, without "-0.000" for values that round to zero.
double tidy(double v) noexcept {
    const double r = std::round(v * 1000.0) / 1000.0;
    return r == 0.0 ? 0.0 : r;
}

} // namespace

std::optional<PixelInfo> pixel_info(const Document& document, const Geometry* geometry,
                                    glm::dvec2 image) {
    const int x = int(std::floor(image.x)), y = int(std::floor(image.y));
    if (!document.canvas().contains(x, y))
        return std::nullopt;
    const EPix& input = document.input();
    PixelInfo info{.x = x,
                   .y = y,
                   .colour = document.canvas().at(x, y),
                   .depth = document.depth().at(x, y),
                   .material =
                       document.materials().name_or_placeholder(document.material().at(x, y)),
                   .metres_per_unit = input.units.metres_per_unit};
    if (std::isfinite(info.depth) && info.depth > 0)
        info.world = input.camera.pixel_centre_world(x, y, info.depth);
    if (geometry && geometry->plane_id.contains(x, y))
        info.plane = geometry->plane_id.at(x, y);
    return info;
}

std::string format_pixel_info(const PixelInfo& info) {
    std::string s = fmt::format("x {}  y {}", info.x, info.y);
    const char* unit = info.metres_per_unit == 1.0 ? " m" : "";
    if (info.world)
        s += fmt::format("  depth {:.3f}{}  world ({:.3f}, {:.3f}, {:.3f})", info.depth, unit,
                         tidy(info.world->x), tidy(info.world->y), tidy(info.world->z));
    else
        s += "  depth none";
    s += "  material " + info.material;
    if (info.plane)
        s += *info.plane ? fmt::format("  plane {}", *info.plane) : std::string("  plane none");
    s += fmt::format("  rgb ({:.3f}, {:.3f}, {:.3f})", info.colour.r, info.colour.g, info.colour.b);
    return s;
}

} // namespace capriccio::app
