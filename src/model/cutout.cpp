#include "capriccio/model/cutout.h"

#include "capriccio/core/error.h"
#include "capriccio/io/load.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <limits>
#include <vector>

namespace capriccio::model {
namespace {

/// Rotates `v` about the unit axis `k` by `deg` degrees (Rodrigues).
glm::dvec3 rotated(glm::dvec3 v, glm::dvec3 k, double deg) noexcept {
    const double a = deg * 3.14159265358979323846 / 180.0, c = std::cos(a), s = std::sin(a);
    return v * c + glm::cross(k, v) * s + k * glm::dot(k, v) * (1 - c);
}

/// Direction from the surface point `p` towards the viewer.
glm::dvec3 towards_viewer(const Camera& camera, glm::dvec3 p) noexcept {
    if (camera.kind() == ProjectionKind::Perspective)
        return glm::normalize(camera.eye() - p);
    return -camera.ray_direction({camera.width() * 0.5, camera.height() * 0.5});
}

/// The camera's up direction (+Y of camera space) in world space.
glm::dvec3 camera_up(const Camera& camera) noexcept {
    return glm::normalize(glm::dvec3(camera.camera_to_world() * glm::dvec4(0, 1, 0, 0)));
}

/// Halved copies of the picture (box filtered, premultiplied), so a cut-out seen small does not
/// alias: level k has 2^k picture pixels per texel.
std::vector<Plane<Rgba>> mip_chain(const Plane<Rgba>& image) {
    std::vector<Plane<Rgba>> levels;
    levels.push_back(image);
    while (levels.back().width() > 1 && levels.back().height() > 1 && levels.size() < 12) {
        const Plane<Rgba>& src = levels.back();
        Plane<Rgba> half((src.width() + 1) / 2, (src.height() + 1) / 2);
        for (int y = 0; y < half.height(); ++y)
            for (int x = 0; x < half.width(); ++x) {
                Rgba s{0, 0, 0, 0};
                for (int j = 0; j < 2; ++j)
                    for (int i = 0; i < 2; ++i) {
                        const int sx = std::min(2 * x + i, src.width() - 1);
                        const int sy = std::min(2 * y + j, src.height() - 1);
                        const Rgba& p = src.at(sx, sy);
                        s = {s.r + p.r, s.g + p.g, s.b + p.b, s.a + p.a};
                    }
                half.at(x, y) = {s.r * 0.25f, s.g * 0.25f, s.b * 0.25f, s.a * 0.25f};
            }
        levels.push_back(std::move(half));
    }
    return levels;
}

/// Bilinear sample at picture coordinates (u, v) of level 0; transparent outside the picture.
Rgba sample(const Plane<Rgba>& level, double scale, double u, double v) noexcept {
    const double fu = u / scale - 0.5, fv = v / scale - 0.5;
    const double x0 = std::floor(fu), y0 = std::floor(fv);
    const float ax = float(fu - x0), ay = float(fv - y0);
    Rgba out{0, 0, 0, 0};
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
            const double xd = x0 + i, yd = y0 + j;
            if (xd < 0 || yd < 0 || xd >= level.width() || yd >= level.height())
                continue;
            const float w = (i ? ax : 1 - ax) * (j ? ay : 1 - ay);
            const Rgba& p = level.at(int(xd), int(yd));
            out = {out.r + w * p.r, out.g + w * p.g, out.b + w * p.b, out.a + w * p.a};
        }
    return out;
}

/// One picture row of a cut-out: for pixels [x0, x1) the sample seen there (alpha 0 where none)
/// and its planar depth.
struct RowSamples {
    std::vector<Rgba> colour;
    std::vector<float> depth;
};

/// Samples row `y` of `frame` over [x0, x1): the ray through each pixel centre meets the
/// cut-out's plane; its (u, v) there picks the texel at the level of the pixel's footprint.
void sample_row(const Camera& camera, const CutoutFrame& f, const std::vector<Plane<Rgba>>& mips,
                int y, int x0, int x1, RowSamples& row) {
    const double plane_d = glm::dot(f.normal, f.anchor);
    const double focal = camera.intrinsics().fx;
    for (int x = x0; x < x1; ++x) {
        const std::size_t i = std::size_t(x - x0);
        row.colour[i] = {0, 0, 0, 0};
        row.depth[i] = std::numeric_limits<float>::infinity();
        const glm::dvec2 pixel{x + 0.5, y + 0.5};
        const glm::dvec3 o = camera.ray_origin(pixel), r = camera.ray_direction(pixel);
        const double along = glm::dot(f.normal, r);
        if (std::abs(along) < 1e-9)
            continue;
        const double t = (plane_d - glm::dot(f.normal, o)) / along;
        if (!(t > 0))
            continue;
        const glm::dvec3 q = o + t * r - f.anchor;
        const double u = f.origin_u + glm::dot(q, f.right) / f.units_per_pixel;
        const double v = f.origin_v - glm::dot(q, f.up) / f.units_per_pixel;
        const double z = camera.project(f.anchor + q).z;
        // Picture pixels per image pixel: the footprint of one image pixel on the plane.
        const double world_pixel =
            camera.kind() == ProjectionKind::Perspective ? z / focal : 1.0 / focal;
        const double footprint = world_pixel / std::max(0.25, std::abs(along)) / f.units_per_pixel;
        const int level = std::clamp(int(std::floor(std::log2(std::max(1.0, footprint)))), 0,
                                     int(mips.size()) - 1);
        row.colour[i] = sample(mips[std::size_t(level)], double(1 << level), u, v);
        row.depth[i] = float(z);
    }
}

/// Calls `fn(y, x0, x1, row)` for every row of `clip` ∩ the frame's bounds, `row` holding the
/// cut-out's samples (alpha 0 where it is hidden by the depth already there).
template <class Fn>
void for_each_row(const ModelView& target, const CutoutFrame& frame, const Cutout& cutout,
                  Rect clip, bool depth_test, Fn&& fn) {
    const Rect r = frame.bounds.intersected(clip);
    if (r.empty())
        return;
    const std::vector<Plane<Rgba>> mips = mip_chain(cutout.image);
    RowSamples row;
    row.colour.resize(std::size_t(r.width()));
    row.depth.resize(std::size_t(r.width()));
    for (int y = r.y0; y < r.y1; ++y) {
        sample_row(target.camera, frame, mips, y, r.x0, r.x1, row);
        const float* depth = target.depth.row(y).data();
        for (int x = r.x0; x < r.x1; ++x) {
            const std::size_t i = std::size_t(x - r.x0);
            // Hidden where the model is as near or nearer.
            if (depth_test && !(row.depth[i] < depth[x]))
                row.colour[i] = {0, 0, 0, 0};
        }
        fn(y, r.x0, r.x1, row);
    }
}

Rgba painted(const Rgba& s, CutoutColour mode, Rgb tint) noexcept {
    if (mode != CutoutColour::Tinted)
        return s;
    const float lum = 0.2126f * s.r + 0.7152f * s.g + 0.0722f * s.b;
    return {lum * tint.r, lum * tint.g, lum * tint.b, s.a};
}

Rgba over(const Rgba& top, const Rgba& under) noexcept {
    const float k = 1 - top.a;
    return {top.r + k * under.r, top.g + k * under.g, top.b + k * under.b, top.a + k * under.a};
}

/// Opaque enough to own the pixel's depth and material (the z-buffer is not fractional).
constexpr float kSolidAlpha = 0.5f;
constexpr float kVisibleAlpha = 1.0f / 512.0f;

/// Darkens the ground where the cut-out's shadow falls: each surface pixel near the cut-out is
/// traced towards the light onto the cut-out's plane.
Rect cast_shadow(ModelTarget& target, const CutoutFrame& f, const Cutout& cutout,
                 const CutoutPlacement& placement) {
    const glm::dvec3 light = glm::normalize(*placement.shadow_light);
    const double along = glm::dot(f.normal, light);
    if (std::abs(along) < 1e-6)
        return {};
    // The shadow's region: the ground under the cut-out, stretched away from the light.
    const double h = cutout.image.height() * f.units_per_pixel;
    const glm::dvec3 up = up_vector(target.units);
    const double elevation = std::max(0.1, glm::dot(light, up));
    const double reach = h / elevation;
    const glm::dvec3 away = -(light - up * glm::dot(light, up));
    Rect bounds{};
    const double w = cutout.image.width() * f.units_per_pixel;
    for (double s : {-1.0, 1.0})
        for (double k : {0.0, 1.0}) {
            const glm::dvec3 p = f.anchor + f.right * (s * w) + away * (k * reach);
            const glm::dvec3 q = target.camera.project(p);
            if (!(q.z > 0))
                return {};
            const Rect one{int(std::floor(q.x)) - 2, int(std::floor(q.y)) - 2,
                           int(std::ceil(q.x)) + 2, int(std::ceil(q.y)) + 2};
            bounds = bounds.united(one);
        }
    bounds = bounds.united(f.bounds).intersected(
        Rect::of_size(target.depth.width(), target.depth.height()));
    if (bounds.empty())
        return {};
    const std::vector<Plane<Rgba>> mips = mip_chain(cutout.image);
    const double plane_d = glm::dot(f.normal, f.anchor);
    const float k = std::clamp(placement.shadow_strength, 0.0f, 1.0f);
    Rect changed{};
    for (int y = bounds.y0; y < bounds.y1; ++y) {
        bool touched = false;
        for (int x = bounds.x0; x < bounds.x1; ++x) {
            const float d = target.depth.at(x, y);
            if (!std::isfinite(d))
                continue;
            const glm::dvec3 p = target.camera.pixel_centre_world(x, y, d);
            const double t = (plane_d - glm::dot(f.normal, p)) / along;
            if (!(t > 1e-3 * d)) // the plane lies behind the point as seen from the light
                continue;
            const glm::dvec3 q = p + t * light - f.anchor;
            const double u = f.origin_u + glm::dot(q, f.right) / f.units_per_pixel;
            const double v = f.origin_v - glm::dot(q, f.up) / f.units_per_pixel;
            const float a = sample(mips[0], 1.0, u, v).a;
            if (a <= kVisibleAlpha)
                continue;
            if (!touched && target.observer)
                target.observer->before_write({bounds.x0, y, bounds.x1, y + 1});
            touched = true;
            Rgba& c = target.canvas.at(x, y);
            const float m = 1 - k * a;
            c = {c.r * m, c.g * m, c.b * m, c.a};
            changed = changed.united({x, y, x + 1, y + 1});
        }
    }
    return changed;
}

} // namespace

Cutout load_cutout(const std::filesystem::path& path, const std::string& name, double height_m,
                   glm::dvec2 origin, float key_tolerance) {
    if (!std::filesystem::exists(path))
        throw FileError(path.string(), "no such cut-out file");
    EPix e = load_epix(path, {.strict = false});
    Cutout c{.name = name.empty() ? path.stem().string() : name,
             .source = path.string(),
             .image = std::move(e.colour),
             .origin = origin,
             .height_m = height_m};
    bool has_alpha = false;
    for (const Rgba& p : c.image.pixels())
        has_alpha = has_alpha || p.a < 0.999f;
    if (!has_alpha && !c.image.empty()) {
        const Rgba key = c.image.at(0, 0);
        for (Rgba& p : c.image.pixels())
            if (std::abs(p.r - key.r) <= key_tolerance && std::abs(p.g - key.g) <= key_tolerance &&
                std::abs(p.b - key.b) <= key_tolerance)
                p = {0, 0, 0, 0};
    }
    check_cutout(c, {});
    return c;
}

void check_cutout(const Cutout& cutout, const CutoutPlacement& placement) {
    const std::string what = fmt::format("cut-out '{}'", cutout.name);
    if (cutout.image.empty())
        throw ParameterError(what + ": the picture is empty");
    if (!(cutout.height_m > 0 && std::isfinite(cutout.height_m)))
        throw ParameterError(fmt::format("{}: height must be a positive number of metres, not {}",
                                         what, cutout.height_m));
    if (!(cutout.origin.x >= 0 && cutout.origin.x <= 1 && cutout.origin.y >= 0 &&
          cutout.origin.y <= 1))
        throw ParameterError(what + ": origin must be fractions of the picture in [0, 1]");
    if (!(placement.scale > 0 && std::isfinite(placement.scale)))
        throw ParameterError(what + ": scale must be positive");
    if (!std::isfinite(placement.rotation_deg) || !std::isfinite(placement.slide_m) ||
        !std::isfinite(placement.lift_m))
        throw ParameterError(what + ": rotation, slide and lift must be finite");
    if (!(placement.shadow_strength >= 0 && placement.shadow_strength <= 1))
        throw ParameterError(what + ": shadow strength must be in [0, 1]");
    if (placement.shadow_light) {
        const glm::dvec3 l = *placement.shadow_light;
        if (!(glm::dot(l, l) > 1e-12) || !std::isfinite(glm::dot(l, l)))
            throw ParameterError(what + ": the light direction must be a non-zero vector");
    }
    bool any = false;
    for (const Rgba& p : cutout.image.pixels())
        any = any || p.a > kVisibleAlpha;
    if (!any)
        throw ParameterError(what + ": the picture is wholly transparent");
}

CutoutFrame cutout_frame(const ModelView& target, const Cutout& cutout,
                         const CutoutPlacement& placement) {
    check_cutout(cutout, placement);
    const std::string what = fmt::format("cut-out '{}'", cutout.name);
    const Camera& camera = target.camera;
    const int x = int(std::floor(placement.x)), y = int(std::floor(placement.y));
    if (!target.depth.contains(x, y))
        throw ParameterError(fmt::format("{}: pixel {},{} is outside the picture", what, x, y));
    const float d = target.depth.at(x, y);
    if (!(std::isfinite(d) && d > 0))
        throw ParameterError(
            fmt::format("{}: nothing to stand on at pixel {},{} (it is background)", what, x, y));
    const double mpu = target.units.metres_per_unit > 0 ? target.units.metres_per_unit : 1.0;
    const glm::dvec3 up = up_vector(target.units);
    const glm::dvec3 p = camera.pixel_centre_world(x, y, d);
    const glm::dvec3 view = towards_viewer(camera, p);
    // Flat and wall cut-outs sit a hair off their surface so the depth test lets them show.
    const double lift = placement.lift_m / mpu + 1e-3 * double(d);

    CutoutFrame f;
    f.units_per_pixel = cutout.height_m * placement.scale / mpu / cutout.image.height();
    f.origin_u = cutout.origin.x * cutout.image.width();
    f.origin_v = cutout.origin.y * cutout.image.height();
    switch (placement.stance) {
    case CutoutStance::Upright: {
        glm::dvec3 n = view - up * glm::dot(view, up);
        if (glm::dot(n, n) < 1e-8)
            throw ParameterError(what + ": an upright cut-out cannot face a camera that looks "
                                        "straight along the vertical");
        f.normal = rotated(glm::normalize(n), up, placement.rotation_deg);
        f.up = up;
        f.right = glm::cross(up, f.normal);
        f.anchor = p;
        break;
    }
    case CutoutStance::Flat: {
        WorldPlane s = surface_plane(target, x, y, what.c_str());
        glm::dvec3 n = glm::dot(s.normal, view) < 0 ? -s.normal : s.normal;
        glm::dvec3 card_up = up - n * glm::dot(up, n);
        if (glm::dot(card_up, card_up) < 0.04) { // a floor or roof: up is up the picture
            const glm::dvec3 cu = camera_up(camera);
            card_up = cu - n * glm::dot(cu, n);
            if (glm::dot(card_up, card_up) < 1e-8)
                card_up = glm::cross(n, glm::dvec3(camera.camera_to_world()[0]));
        }
        card_up = rotated(glm::normalize(card_up), n, placement.rotation_deg);
        f.normal = n;
        f.up = card_up;
        f.right = glm::cross(card_up, n);
        // The click's ray meets the fitted plane: the anchor lies exactly on it.
        const double z = plane_depth(camera, {s.normal, s.distance}, x, y);
        const glm::dvec3 on = std::isfinite(z) ? camera.pixel_centre_world(x, y, z) : p;
        f.anchor = on + n * lift;
        break;
    }
    case CutoutStance::Wall: {
        WorldPlane s = surface_plane(target, x, y, what.c_str());
        glm::dvec3 n = s.normal - up * glm::dot(s.normal, up);
        if (glm::dot(n, n) < 0.01)
            throw ParameterError(what + ": a wall cut-out needs a wall under the click, not a "
                                        "floor or a roof");
        n = glm::normalize(n);
        if (glm::dot(n, view) < 0)
            n = -n;
        const glm::dvec3 along_wall = glm::cross(up, n);
        const double z = plane_depth(camera, {s.normal, s.distance}, x, y);
        const glm::dvec3 on = std::isfinite(z) ? camera.pixel_centre_world(x, y, z) : p;
        f.anchor = on + along_wall * (placement.slide_m / mpu) + n * lift;
        f.normal = rotated(n, up, placement.rotation_deg);
        f.up = up;
        f.right = glm::cross(up, f.normal);
        break;
    }
    }

    // The picture rectangle: the projected corners' bounds (the whole image when a corner lies
    // behind the camera).
    const Rect image = Rect::of_size(target.depth.width(), target.depth.height());
    Rect bounds{};
    bool behind = false;
    const double w = cutout.image.width(), h = cutout.image.height();
    for (double u : {0.0, w})
        for (double v : {0.0, h}) {
            const glm::dvec3 corner = f.anchor + f.right * ((u - f.origin_u) * f.units_per_pixel) +
                                      f.up * ((f.origin_v - v) * f.units_per_pixel);
            const glm::dvec3 q = camera.project(corner);
            if (!(q.z > 0) || !std::isfinite(q.x) || !std::isfinite(q.y)) {
                behind = true;
                continue;
            }
            const double lim = 1e6;
            const Rect one{int(std::floor(std::clamp(q.x, -lim, lim))) - 1,
                           int(std::floor(std::clamp(q.y, -lim, lim))) - 1,
                           int(std::ceil(std::clamp(q.x, -lim, lim))) + 1,
                           int(std::ceil(std::clamp(q.y, -lim, lim))) + 1};
            bounds = bounds.united(one);
        }
    f.bounds = behind ? image : bounds.intersected(image);
    return f;
}

Rect place_cutout(ModelTarget& target, const Cutout& cutout, const CutoutPlacement& placement,
                  std::uint32_t material_id, Rgb tint) {
    const CutoutFrame frame = cutout_frame(target.view(), cutout, placement);
    const bool transparent = placement.colour == CutoutColour::Transparent;
    const glm::dvec3 n = frame.normal;
    const glm::vec3 normal{float(n.x), float(n.y), float(n.z)};
    Rect changed{};
    // The shadow first, on the model as it was: the cut-out then stands over it.
    if (placement.shadow_light && !transparent)
        changed = changed.united(cast_shadow(target, frame, cutout, placement));
    for_each_row(target.view(), frame, cutout,
                 Rect::of_size(target.depth.width(), target.depth.height()), true,
                 [&](int y, int x0, int x1, const RowSamples& row) {
                     int first = x1, last = x0 - 1;
                     for (int x = x0; x < x1; ++x)
                         if (row.colour[std::size_t(x - x0)].a > kVisibleAlpha) {
                             first = std::min(first, x);
                             last = x;
                         }
                     if (first > last)
                         return;
                     if (target.observer)
                         target.observer->before_write({first, y, last + 1, y + 1});
                     for (int x = first; x <= last; ++x) {
                         const std::size_t i = std::size_t(x - x0);
                         const Rgba& s = row.colour[i];
                         if (s.a <= kVisibleAlpha)
                             continue;
                         if (!transparent)
                             target.canvas.at(x, y) =
                                 over(painted(s, placement.colour, tint), target.canvas.at(x, y));
                         if (s.a >= kSolidAlpha) {
                             target.material.at(x, y) = material_id;
                             if (!transparent) {
                                 target.depth.at(x, y) = row.depth[i];
                                 if (target.normal)
                                     target.normal->at(x, y) = normal;
                             }
                         }
                     }
                     changed = changed.united({first, y, last + 1, y + 1});
                 });
    return changed;
}

void render_cutout_preview(const ModelView& target, const Cutout& cutout,
                           const CutoutPlacement& placement, Rgb tint, Plane<Rgba>& out,
                           Rect rect) {
    if (out.width() != target.canvas.width() || out.height() != target.canvas.height())
        throw ParameterError("cut-out preview: the buffer does not have the image's size");
    rect = rect.intersected(Rect::of_size(out.width(), out.height()));
    for (int y = rect.y0; y < rect.y1; ++y)
        std::copy_n(target.canvas.row(y).data() + rect.x0, rect.width(),
                    out.row(y).data() + rect.x0);
    const CutoutFrame frame = cutout_frame(target, cutout, placement);
    const bool transparent = placement.colour == CutoutColour::Transparent;
    for_each_row(target, frame, cutout, rect, true,
                 [&](int y, int x0, int x1, const RowSamples& row) {
                     for (int x = x0; x < x1; ++x) {
                         const Rgba& s = row.colour[std::size_t(x - x0)];
                         if (s.a <= kVisibleAlpha)
                             continue;
                         Rgba& o = out.at(x, y);
                         if (!transparent) {
                             o = over(painted(s, placement.colour, tint), o);
                         } else if (s.a >= kSolidAlpha && ((x + y) & 1) == 0) {
                             o = over({tint.r * 0.5f, tint.g * 0.5f, tint.b * 0.5f, 0.5f}, o);
                         }
                     }
                 });
}

} // namespace capriccio::model
