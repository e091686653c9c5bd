#include "capriccio/core/epix.h"

#include "capriccio/core/error.h"

#include <cmath>
#include <limits>

namespace capriccio {

float IdCoverage::coverage_of(std::uint32_t id, int x, int y) const noexcept {
    float sum = 0;
    for (std::size_t r = 0; r < ids.size(); ++r)
        sum += ids[r].at(x, y) == id ? coverage[r].at(x, y) : 0.0f;
    return sum;
}

EPix::EPix(const Camera& cam)
    : colour(cam.width(), cam.height()),
      depth(cam.width(), cam.height(), std::numeric_limits<float>::infinity()),
      material(cam.width(), cam.height(), 0u), camera(cam) {}

bool EPix::has_surface(int x, int y) const noexcept {
    return std::isfinite(depth.at(x, y));
}

namespace {

template <class T>
void check_size(const Plane<T>& p, int w, int h, const char* name, const std::string& what) {
    if (p.width() != w || p.height() != h)
        throw FormatError(what, std::string(name) + " is " + std::to_string(p.width()) + "x" +
                                    std::to_string(p.height()) + " but the image is " +
                                    std::to_string(w) + "x" + std::to_string(h));
}

void check_ids(const Plane<std::uint32_t>& p, const IdTable& table, const char* name,
               const std::string& what) {
    for (std::uint32_t id : p.pixels())
        if (id > table.size())
            throw FormatError(what, std::string(name) + " id " + std::to_string(id) +
                                        " has no name in the table");
}

void check_coverage(const IdCoverage& c, const IdTable& table, int w, int h, const char* name,
                    const std::string& what) {
    if (c.ids.size() != c.coverage.size())
        throw FormatError(what, std::string(name) + " coverage ranks are incomplete");
    for (std::size_t r = 0; r < c.ids.size(); ++r) {
        check_size(c.ids[r], w, h, name, what);
        check_size(c.coverage[r], w, h, name, what);
        check_ids(c.ids[r], table, name, what);
    }
}

} // namespace

void EPix::validate(const std::string& what) const {
    const int w = camera.width(), h = camera.height();
    check_size(colour, w, h, "colour", what);
    check_size(depth, w, h, "depth", what);
    check_size(material, w, h, "material", what);
    check_ids(material, materials, "material", what);
    if (object) {
        check_size(*object, w, h, "object", what);
        check_ids(*object, objects, "object", what);
    }
    if (normal)
        check_size(*normal, w, h, "normal", what);
    if (material_coverage)
        check_coverage(*material_coverage, materials, w, h, "material", what);
    if (object_coverage)
        check_coverage(*object_coverage, objects, w, h, "object", what);
    for (float d : depth.pixels())
        if (!(d > 0) || std::isnan(d))
            throw FormatError(what,
                              "depth must be positive or +inf (found " + std::to_string(d) + ")");
}

} // namespace capriccio
