#include "capriccio/model/depth_brush.h"

#include "capriccio/core/error.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <limits>
#include <vector>

namespace capriccio::model {
namespace {

/// The world point of the surface at picture pixel `p`; throws when it is background.
glm::dvec3 surface_point(const ModelView& target, glm::dvec2 p, const char* role) {
    const int x = int(std::floor(p.x)), y = int(std::floor(p.y));
    if (!target.depth.contains(x, y))
        throw ParameterError(
            fmt::format("z-buffer brush: {} {},{} is outside the picture", role, x, y));
    const float d = target.depth.at(x, y);
    if (!(std::isfinite(d) && d > 0))
        throw ParameterError(
            fmt::format("z-buffer brush: {} {},{} has no surface (it is background)", role, x, y));
    return target.camera.pixel_centre_world(x, y, d);
}

/// Squared distance from (px, py) to the segment a–b.
double segment_distance2(double px, double py, const paint::StrokeSample& a,
                         const paint::StrokeSample& b) noexcept {
    const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
    double t = len2 > 0 ? ((px - a.x) * dx + (py - a.y) * dy) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    const double ex = a.x + t * dx - px, ey = a.y + t * dy - py;
    return ex * ex + ey * ey;
}

/// The mean colour of the input's background pixels of each row; rows without any take the
/// nearest row that has some; transparent when the input has no background at all.
std::vector<Rgba> background_colours(const EPix& input) {
    const int w = input.width(), h = input.height();
    std::vector<Rgba> rows(std::size_t(h), Rgba{0, 0, 0, 0});
    std::vector<bool> known(std::size_t(h), false);
    for (int y = 0; y < h; ++y) {
        double s[4] = {0, 0, 0, 0};
        int n = 0;
        for (int x = 0; x < w; ++x)
            if (!input.has_surface(x, y)) {
                const Rgba& c = input.colour.at(x, y);
                s[0] += c.r, s[1] += c.g, s[2] += c.b, s[3] += c.a;
                ++n;
            }
        if (n > 0) {
            rows[std::size_t(y)] = {float(s[0] / n), float(s[1] / n), float(s[2] / n),
                                    float(s[3] / n)};
            known[std::size_t(y)] = true;
        }
    }
    for (int y = 0; y < h; ++y) {
        if (known[std::size_t(y)])
            continue;
        for (int k = 1; k < h; ++k) {
            if (y - k >= 0 && known[std::size_t(y - k)]) {
                rows[std::size_t(y)] = rows[std::size_t(y - k)];
                break;
            }
            if (y + k < h && known[std::size_t(y + k)]) {
                rows[std::size_t(y)] = rows[std::size_t(y + k)];
                break;
            }
        }
    }
    return rows;
}

} // namespace

std::string depth_stroke_material(const DepthStrokeSpec& spec) {
    if (spec.mode == DepthBrushMode::Background)
        return {};
    if (spec.mode == DepthBrushMode::NewPlane && spec.material.empty())
        return "New plane";
    return spec.material;
}

WorldPlane depth_stroke_plane(const ModelView& target, const DepthStrokeSpec& spec,
                              std::span<const paint::StrokeSample> samples) {
    if (spec.mode == DepthBrushMode::ExtendPlane) {
        if (samples.empty())
            throw ParameterError("z-buffer brush: the stroke has no samples");
        return surface_plane(target, int(std::floor(samples.front().x)),
                             int(std::floor(samples.front().y)), "z-buffer brush (extend)");
    }
    if (spec.mode != DepthBrushMode::NewPlane)
        throw ParameterError("z-buffer brush: only extend and new-plane strokes have a plane");
    const std::size_t n = spec.plane_points.size();
    if (n != 2 && n != 3)
        throw ParameterError(fmt::format(
            "z-buffer brush (new plane): needs 3 points, or 2 ground points, not {}", n));
    const glm::dvec3 a = surface_point(target, spec.plane_points[0], "point");
    const glm::dvec3 b = surface_point(target, spec.plane_points[1], "point");
    glm::dvec3 normal;
    if (n == 3) {
        const glm::dvec3 c = surface_point(target, spec.plane_points[2], "point");
        normal = glm::cross(b - a, c - a);
    } else {
        normal = glm::cross(b - a, up_vector(target.units)); // vertical, through both
    }
    const double len = glm::length(normal);
    if (!(len > 1e-9 * (1.0 + glm::length(b - a) * glm::length(b - a))))
        throw ParameterError("z-buffer brush (new plane): the points do not span a plane "
                             "(they coincide or lie on one line)");
    normal /= len;
    // Face the camera, as the geometry's planes do.
    const glm::dvec3 view = target.camera.ray_direction(spec.plane_points[0]);
    if (glm::dot(normal, view) > 0)
        normal = -normal;
    return {normal, glm::dot(normal, a)};
}

DepthStrokeFill resolve_depth_stroke(const ModelTarget& target, const EPix& input,
                                     const DepthStrokeSpec& spec,
                                     std::span<const paint::StrokeSample> samples,
                                     std::uint32_t material_id) {
    if (samples.empty())
        throw ParameterError("z-buffer brush: the stroke has no samples");
    if (!(spec.radius > 0 && std::isfinite(spec.radius)))
        throw ParameterError(
            fmt::format("z-buffer brush: radius must be positive, not {}", spec.radius));
    if (!std::isfinite(samples.front().x) || !std::isfinite(samples.front().y))
        throw ParameterError("z-buffer brush: a stroke sample is not finite");
    DepthStrokeFill fill;
    fill.demolish = spec.mode == DepthBrushMode::Background;
    fill.material = material_id;
    if (!fill.demolish) {
        fill.plane = depth_stroke_plane(target.view(), spec, samples);
        if (fill.material == 0 && spec.mode == DepthBrushMode::ExtendPlane)
            fill.material = target.material.at(int(std::floor(samples.front().x)),
                                               int(std::floor(samples.front().y)));
    }
    if (fill.demolish && spec.exposed == ExposedColour::Background)
        fill.sky = background_colours(input);
    return fill;
}

Rect depth_stroke_piece(ModelTarget& target, const DepthStrokeSpec& spec,
                        const DepthStrokeFill& fill, std::span<const paint::StrokeSample> samples) {
    if (samples.empty())
        throw ParameterError("z-buffer brush: the stroke has no samples");
    for (const paint::StrokeSample& s : samples)
        if (!std::isfinite(s.x) || !std::isfinite(s.y))
            throw ParameterError("z-buffer brush: a stroke sample is not finite");
    const bool demolish = fill.demolish;
    const double r = spec.radius;
    Rect bounds{};
    for (const paint::StrokeSample& s : samples)
        bounds = bounds.united({int(std::floor(s.x - r)), int(std::floor(s.y - r)),
                                int(std::ceil(s.x + r)) + 1, int(std::ceil(s.y + r)) + 1});
    bounds = bounds.intersected(Rect::of_size(target.depth.width(), target.depth.height()));
    const WorldPlane& plane = fill.plane;
    const glm::vec3 normal{float(plane.normal.x), float(plane.normal.y), float(plane.normal.z)};
    const glm::vec3 none{0, 0, 0};
    constexpr float inf = std::numeric_limits<float>::infinity();
    Rect changed{};
    std::vector<float> row_depth(std::size_t(std::max(0, bounds.width())));
    for (int y = bounds.y0; y < bounds.y1; ++y) {
        int first = bounds.x1, last = bounds.x0 - 1;
        for (int x = bounds.x0; x < bounds.x1; ++x) {
            float& z = row_depth[std::size_t(x - bounds.x0)];
            z = std::numeric_limits<float>::quiet_NaN(); // not covered
            const double px = x + 0.5, py = y + 0.5;
            double d2 = segment_distance2(px, py, samples[0], samples[0]);
            for (std::size_t i = 1; i < samples.size() && d2 > r * r; ++i)
                d2 = std::min(d2, segment_distance2(px, py, samples[i - 1], samples[i]));
            if (d2 > r * r)
                continue;
            z = demolish ? inf : float(plane_depth(target.camera, plane, x, y));
            if (!demolish && !std::isfinite(z)) // the plane is not seen there (above a horizon)
                z = std::numeric_limits<float>::quiet_NaN();
            if (!std::isnan(z)) {
                first = std::min(first, x);
                last = x;
            }
        }
        if (first > last)
            continue;
        if (target.observer)
            target.observer->before_write({first, y, last + 1, y + 1});
        for (int x = first; x <= last; ++x) {
            const float z = row_depth[std::size_t(x - bounds.x0)];
            if (std::isnan(z))
                continue;
            target.depth.at(x, y) = z;
            target.material.at(x, y) = demolish ? 0u : fill.material;
            if (target.normal)
                target.normal->at(x, y) = demolish ? none : normal;
            if (!fill.sky.empty())
                target.canvas.at(x, y) = fill.sky[std::size_t(y)];
        }
        changed = changed.united({first, y, last + 1, y + 1});
    }
    return changed;
}

Rect depth_stroke(ModelTarget& target, const EPix& input, const DepthStrokeSpec& spec,
                  std::span<const paint::StrokeSample> samples, std::uint32_t material_id) {
    const DepthStrokeFill fill = resolve_depth_stroke(target, input, spec, samples, material_id);
    return depth_stroke_piece(target, spec, fill, samples);
}

} // namespace capriccio::model
