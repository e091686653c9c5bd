#include "view_mode.h"

#include "capriccio/core/error.h"
#include "capriccio/geometry/inspection.h"

#include <algorithm>
#include <cmath>

namespace capriccio::app {
namespace {

/// A distinct display colour for material ids that have none: golden-ratio hues.
Rgb id_colour(std::uint32_t id) noexcept {
    const float h = std::fmod(float(id) * 0.618034f, 1.0f) * 6.0f;
    const float f = h - std::floor(h);
    const float v = 0.9f, p = 0.25f, q = v - (v - p) * f, t = p + (v - p) * f;
    switch (int(h)) {
    case 0:
        return {v, t, p};
    case 1:
        return {q, v, p};
    case 2:
        return {p, v, t};
    case 3:
        return {p, q, v};
    case 4:
        return {t, p, v};
    default:
        return {v, p, q};
    }
}

Plane<Rgba> depth_image(const Plane<float>& depth) {
    float lo = INFINITY, hi = 0;
    for (float d : depth.pixels())
        if (std::isfinite(d) && d > 0) {
            lo = std::min(lo, d);
            hi = std::max(hi, d);
        }
    // Logarithmic, because near detail matters more than the distance to the horizon.
    const float span = hi > lo ? std::log(hi / lo) : 1.0f;
    Plane<Rgba> out(depth.width(), depth.height(), Rgba{0, 0, 0, 1});
    for (int y = 0; y < depth.height(); ++y)
        for (int x = 0; x < depth.width(); ++x) {
            const float d = depth.at(x, y);
            if (!(std::isfinite(d) && d > 0))
                continue;
            const Rgb c = depth_false_colour(std::log(d / lo) / span);
            out.at(x, y) = {c.r, c.g, c.b, 1};
        }
    return out;
}

Plane<Rgba> material_image(const EPix& epix, const Plane<std::uint32_t>& material) {
    Plane<Rgba> out(material.width(), material.height(), Rgba{0, 0, 0, 1});
    std::vector<Rgb> colours(epix.materials.size() + 1, Rgb{0, 0, 0});
    for (std::uint32_t id = 1; id <= epix.materials.size(); ++id)
        colours[id] = epix.materials.entry(id).display_colour.value_or(id_colour(id));
    for (std::size_t i = 0; i < material.size(); ++i) {
        const std::uint32_t id = material.pixels()[i];
        const Rgb c = id < colours.size() ? colours[id] : id_colour(id);
        out.pixels()[i] = {c.r, c.g, c.b, 1};
    }
    return out;
}

} // namespace

std::string_view view_mode_label(ViewMode mode) noexcept {
    switch (mode) {
    case ViewMode::Colour:
        return "Colour";
    case ViewMode::Depth:
        return "Depth";
    case ViewMode::Materials:
        return "Materials";
    case ViewMode::Normals:
        return "Normals";
    case ViewMode::Planes:
        return "Planes";
    case ViewMode::Orientations:
        return "Orientations";
    case ViewMode::Edges:
        return "Edges";
    }
    return "?";
}

std::string_view view_mode_legend(ViewMode mode) noexcept {
    switch (mode) {
    case ViewMode::Colour:
        return "The canvas, scene-linear, shown through sRGB.";
    case ViewMode::Depth:
        return "Near yellow, far deep blue (logarithmic); no surface black.";
    case ViewMode::Materials:
        return "Each material in its display colour; none black.";
    case ViewMode::Normals:
        return "World normal (n + 1) / 2 as RGB; background black.";
    case ViewMode::Planes:
        return "A hue per plane; curved grey; background black.";
    case ViewMode::Orientations:
        return "A hue per facing direction; none grey.";
    case ViewMode::Edges:
        return "Silhouette red, crease green, material boundary blue.";
    }
    return "";
}

bool needs_geometry(ViewMode mode) noexcept {
    return mode == ViewMode::Normals || mode == ViewMode::Planes ||
           mode == ViewMode::Orientations || mode == ViewMode::Edges;
}

Rgb depth_false_colour(float t) noexcept {
    // sRGB stops from warm and light (near) to cold and dark (far).
    static constexpr Rgb stops[] = {{0.99f, 0.91f, 0.15f},
                                    {0.98f, 0.52f, 0.10f},
                                    {0.82f, 0.22f, 0.36f},
                                    {0.42f, 0.10f, 0.56f},
                                    {0.05f, 0.04f, 0.28f}};
    constexpr int n = int(std::size(stops)) - 1;
    const float s = std::clamp(t, 0.0f, 1.0f) * float(n);
    const int i = std::min(int(s), n - 1);
    const float f = s - float(i);
    const Rgb a = stops[i], b = stops[i + 1];
    return {a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f};
}

Plane<Rgba> view_mode_image(ViewMode mode, const EPix& epix, const Plane<float>& depth,
                            const Plane<std::uint32_t>& material, const Geometry* geometry) {
    switch (mode) {
    case ViewMode::Colour:
        return {};
    case ViewMode::Depth:
        return depth_image(depth);
    case ViewMode::Materials:
        return material_image(epix, material);
    case ViewMode::Normals:
    case ViewMode::Planes:
    case ViewMode::Orientations:
    case ViewMode::Edges:
        break;
    }
    if (!geometry)
        throw Error(std::string(view_mode_label(mode)) + " needs the derived geometry");
    const InspectionView view = mode == ViewMode::Normals        ? InspectionView::Normals
                                : mode == ViewMode::Planes       ? InspectionView::Planes
                                : mode == ViewMode::Orientations ? InspectionView::Orientations
                                                                 : InspectionView::Edges;
    return inspection_image(epix, *geometry, view);
}

} // namespace capriccio::app
