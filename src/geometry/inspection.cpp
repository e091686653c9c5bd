#include "capriccio/geometry/inspection.h"

#include "capriccio/core/error.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <OpenImageIO/imageio.h>

namespace capriccio {
namespace {

/// A well-spread colour for id `i` (golden-ratio hues), never grey.
Rgba id_colour(std::uint32_t i) {
    const double h = std::fmod(double(i) * 0.618033988749895, 1.0) * 6.0;
    const double v = 0.55 + 0.45 * double((i * 7u) % 3u) / 2.0;
    const double f = h - std::floor(h);
    const double p = v * 0.25, q = v * (1 - 0.75 * f), t = v * (0.25 + 0.75 * f);
    double r, g, b;
    switch (int(h)) {
    case 0:
        r = v, g = t, b = p;
        break;
    case 1:
        r = q, g = v, b = p;
        break;
    case 2:
        r = p, g = v, b = t;
        break;
    case 3:
        r = p, g = q, b = v;
        break;
    case 4:
        r = t, g = p, b = v;
        break;
    default:
        r = v, g = p, b = q;
        break;
    }
    return {float(r), float(g), float(b), 1.0f};
}

} // namespace

InspectionView parse_inspection_view(const std::string& name) {
    if (name == "normals")
        return InspectionView::Normals;
    if (name == "planes")
        return InspectionView::Planes;
    if (name == "orientations")
        return InspectionView::Orientations;
    if (name == "edges")
        return InspectionView::Edges;
    if (name == "depth")
        return InspectionView::Depth;
    throw ParameterError(
        "--show must be one of normals, planes, orientations, edges, depth; not '" + name + "'");
}

Plane<Rgba> inspection_image(const EPix& e, const Geometry& g, InspectionView view) {
    const int w = g.width(), h = g.height();
    Plane<Rgba> out(w, h, Rgba{0, 0, 0, 1});
    float lo = INFINITY, hi = -INFINITY;
    if (view == InspectionView::Depth)
        for (float d : e.depth.pixels())
            if (std::isfinite(d) && d > 0) {
                lo = std::min(lo, d);
                hi = std::max(hi, d);
            }
    const float span = std::log(hi / lo) > 0 ? std::log(hi / lo) : 1.0f;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const bool surface = g.normal.at(x, y) != glm::vec3(0.0f);
            Rgba& o = out.at(x, y);
            switch (view) {
            case InspectionView::Normals: {
                const glm::vec3 n = g.normal.at(x, y);
                if (surface)
                    o = {0.5f * (n.x + 1), 0.5f * (n.y + 1), 0.5f * (n.z + 1), 1};
                break;
            }
            case InspectionView::Planes:
            case InspectionView::Orientations: {
                const std::uint32_t id =
                    view == InspectionView::Planes ? g.plane_id.at(x, y) : g.orientation_at(x, y);
                if (surface)
                    o = id == 0 ? Rgba{0.35f, 0.35f, 0.35f, 1} : id_colour(id);
                break;
            }
            case InspectionView::Edges:
                o = {g.silhouette.at(x, y) / 255.0f, g.crease.at(x, y) / 255.0f,
                     g.material_edge.at(x, y) / 255.0f, 1};
                break;
            case InspectionView::Depth: {
                const float d = e.depth.at(x, y);
                const float v = 1.0f - std::log(d / lo) / span;
                o = surface && std::isfinite(v) ? Rgba{v, v, v, 1} : Rgba{0.02f, 0.03f, 0.12f, 1};
                break;
            }
            }
        }
    return out;
}

void write_inspection_png(const Plane<Rgba>& image, const std::filesystem::path& path) {
    const int w = image.width(), h = image.height();
    std::vector<std::uint8_t> bytes(std::size_t(w) * std::size_t(h) * 3);
    for (std::size_t i = 0; i < image.size(); ++i) {
        const Rgba& p = image.pixels()[i];
        const float c[3] = {p.r, p.g, p.b};
        for (int k = 0; k < 3; ++k)
            bytes[i * 3 + std::size_t(k)] =
                std::uint8_t(std::clamp(c[k], 0.0f, 1.0f) * 255.0f + 0.5f);
    }
    auto out = OIIO::ImageOutput::create(path.string());
    if (!out)
        throw FileError(path.string(), "no writer for this file type");
    const OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::UINT8);
    if (!out->open(path.string(), spec) || !out->write_image(OIIO::TypeDesc::UINT8, bytes.data()) ||
        !out->close())
        throw FileError(path.string(), "cannot write: " + out->geterror());
}

} // namespace capriccio
