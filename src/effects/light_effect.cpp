// Light: Lambert lighting of the geometry's normals by the sun or a point light, with shadows
// traced through the z-buffer. The colour is the current colour and `a` the light received, so
// Lighten or Screen paints the lit parts, and the whole image is lit once when it is made.
#include "effect_support.h"

#include <cmath>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "capriccio/core/error.h"
#include "capriccio/core/parallel_for.h"
#include "capriccio/geometry/geometry.h"

namespace capriccio::effects {
namespace {

class LightEffect final : public paint::ColourSource {
public:
    LightEffect(Plane<float> light, Rgb colour) : m_light(std::move(light)), m_colour(colour) {}
    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        const float* a = m_light.row(y).data();
        for (int x = x0; x < x1; ++x)
            out[x - x0] = {m_colour.r, m_colour.g, m_colour.b, a[x]};
    }

private:
    Plane<float> m_light;
    Rgb m_colour;
};

/// Unit world direction towards the sun: azimuth counter-clockwise from +X seen from above,
/// elevation above the ground plane, in degrees.
glm::dvec3 sun_direction(double azimuth_deg, double elevation_deg, char up_axis) {
    const double az = azimuth_deg * std::numbers::pi / 180.0;
    const double el = elevation_deg * std::numbers::pi / 180.0;
    const double h = std::cos(el);
    if (up_axis == 'Y')
        return {h * std::cos(az), std::sin(el), -h * std::sin(az)};
    return {h * std::cos(az), h * std::sin(az), std::sin(el)};
}

/// Marches from a surface point towards the light across the picture and reports whether the
/// z-buffer holds a surface in front of the ray: nearer than the ray by more than the bias,
/// but by less than `thickness` (the z-buffer does not know how deep things are).
class ShadowTracer {
public:
    ShadowTracer(const Camera& camera, const Plane<float>& depth, double bias, double thickness)
        : m_camera(camera), m_depth(depth), m_bias(bias), m_thickness(thickness),
          m_w2c(camera.world_to_camera()), m_rotation(m_w2c) {}

    /// `p` world point, `n` its unit normal, `l` unit direction to the light, `reach` how far
    /// the light is (scene units).
    bool shadowed(const glm::dvec3& p, const glm::dvec3& n, const glm::dvec3& l,
                  double reach) const noexcept {
        const glm::dvec3 pc(m_w2c * glm::dvec4(p, 1.0));
        const glm::dvec3 nc = m_rotation * n, lc = m_rotation * l;
        const double bias = m_bias * pc.z;
        const glm::dvec3 q = pc + nc * bias;
        // The ray stays in front of the camera: at least 2% of the start's depth.
        double t_end = std::min(reach, 1e6 * std::max(q.z, 1.0));
        if (lc.z < 0.0)
            t_end = std::min(t_end, 0.98 * q.z / -lc.z);
        if (!(t_end > 0.0) || !(q.z > 0.0))
            return false;
        const glm::dvec3 e = q + lc * t_end;
        const glm::dvec2 a = screen(q), b = screen(e);
        const double length = glm::length(b - a);
        if (!(length > 1.0))
            return false;
        const bool persp = m_camera.kind() == ProjectionKind::Perspective;
        const int w = m_depth.width(), h = m_depth.height();
        // Pixel steps near the start, then growing by 5% a step up to 3 pixels: far occluders
        // are large, but longer steps would notch the shadows' outlines.
        for (double dist = 1.5; dist < length; dist += std::clamp(0.05 * dist, 1.0, 3.0)) {
            const double s = dist / length;
            const glm::dvec2 uv = a + (b - a) * s;
            const int x = int(std::floor(uv.x)), y = int(std::floor(uv.y));
            if (x < 0 || y < 0 || x >= w || y >= h)
                return false;
            // Depth is linear in the screen for 1/z (perspective) or z (orthographic).
            const double z =
                persp ? 1.0 / (1.0 / q.z + (1.0 / e.z - 1.0 / q.z) * s) : q.z + (e.z - q.z) * s;
            const double occluder = m_depth.at(x, y);
            if (occluder < z - m_bias * z && occluder > z - m_thickness)
                return true;
        }
        return false;
    }

private:
    glm::dvec2 screen(const glm::dvec3& c) const noexcept {
        const Intrinsics& k = m_camera.intrinsics();
        if (m_camera.kind() == ProjectionKind::Perspective)
            return {k.cx + k.fx * c.x / c.z, k.cy - k.fy * c.y / c.z};
        return {k.cx + k.fx * c.x, k.cy - k.fy * c.y};
    }

    const Camera& m_camera;
    const Plane<float>& m_depth;
    double m_bias, m_thickness;
    glm::dmat4 m_w2c;
    glm::dmat3 m_rotation; ///< of directions
};

std::unique_ptr<paint::ColourSource> make(const EffectContext& context,
                                          const EffectParams& params) {
    if (!context.geometry)
        throw ParameterError("light: needs the geometry's normals");
    const Geometry& g = *context.geometry;
    const Camera& camera = context.input.camera;
    const bool point = params.text("kind") == "point";
    const glm::dvec3 sun = sun_direction(params.number("azimuth"), params.number("elevation"),
                                         context.input.units.up_axis);
    const glm::dvec3 position = params.point("position");
    const double range = params.number("range");
    const double intensity = params.number("intensity");
    const double ambient = params.number("ambient");
    const bool shadows = params.toggle("shadows");
    const ShadowTracer tracer(camera, context.depth, params.number("shadow_bias"),
                              params.number("thickness"));
    Plane<float> light(g.width(), g.height(), 0.0f);
    parallel_for(
        0, g.height(),
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y)
                for (int x = 0; x < g.width(); ++x) {
                    const glm::dvec3 n(g.normal.at(x, y));
                    const double d = context.depth.at(x, y);
                    if (n == glm::dvec3(0.0) || !std::isfinite(d))
                        continue; // background: no surface to light
                    const glm::dvec3 p = camera.pixel_centre_world(x, y, d);
                    glm::dvec3 l = sun;
                    double reach = INFINITY, falloff = 1.0;
                    if (point) {
                        const glm::dvec3 to = position - p;
                        reach = glm::length(to);
                        l = reach > 0.0 ? to / reach : n;
                        const double r = std::min(1.0, reach / range);
                        falloff = (1.0 - r * r) * (1.0 - r * r); // smooth to 0 at the range
                    }
                    double lit = std::max(0.0, glm::dot(n, l)) * falloff;
                    if (lit > 0.0 && shadows && tracer.shadowed(p, n, l, reach))
                        lit = 0.0;
                    light.at(x, y) =
                        float(std::clamp(intensity * (ambient + (1.0 - ambient) * lit), 0.0, 1.0));
                }
        },
        context.threads, 4);
    return std::make_unique<LightEffect>(std::move(light), context.colour);
}

} // namespace

const EffectInfo& light_effect() {
    static const EffectInfo info{
        .name = "light",
        .label = "Light",
        .category = "Light",
        .help = "Lights the surfaces from their normals: the sun or a point light, Lambert's "
                "cosine, shadows traced through the z-buffer. The effect is the light received, "
                "so Lighten or Screen paints the light and Multiply or Darken the shade.",
        .params = {{.key = "kind",
                    .label = "Light",
                    .type = ParamType::Choice,
                    .default_value = std::string("sun"),
                    .help = "sun: parallel light from azimuth and elevation; point: a lamp at "
                            "`position`",
                    .choices = {"sun", "point"}},
                   {.key = "azimuth",
                    .label = "Azimuth",
                    .min = -360,
                    .max = 360,
                    .ui_min = 0,
                    .ui_max = 360,
                    .unit = "deg",
                    .default_value = 210.0,
                    .help = "sun: direction of the sun, counter-clockwise from +X seen from above"},
                   {.key = "elevation",
                    .label = "Elevation",
                    .min = -90,
                    .max = 90,
                    .ui_min = 0,
                    .ui_max = 90,
                    .unit = "deg",
                    .default_value = 35.0,
                    .help = "sun: height of the sun above the horizon"},
                   {.key = "position",
                    .label = "Position",
                    .type = ParamType::Point,
                    .default_value = glm::dvec3(0.0, 0.0, 10.0),
                    .help = "point: where the lamp is"},
                   {.key = "range",
                    .label = "Range",
                    .min = 1e-6,
                    .max = 1e7,
                    .ui_min = 1,
                    .ui_max = 500,
                    .unit = "scene",
                    .default_value = 50.0,
                    .help = "point: distance at which the lamp's light has faded to nothing",
                    .logarithmic = true},
                   {.key = "intensity",
                    .label = "Intensity",
                    .min = 0,
                    .max = 10,
                    .ui_min = 0,
                    .ui_max = 2,
                    .default_value = 1.0,
                    .help = "scales the light received"},
                   {.key = "ambient",
                    .label = "Ambient",
                    .min = 0,
                    .max = 1,
                    .ui_min = 0,
                    .ui_max = 1,
                    .default_value = 0.0,
                    .help = "light received everywhere, even in shadow"},
                   {.key = "shadows",
                    .label = "Shadows",
                    .type = ParamType::Toggle,
                    .default_value = true,
                    .help = "traces shadows through the z-buffer"},
                   {.key = "shadow_bias",
                    .label = "Shadow bias",
                    .min = 0,
                    .max = 0.5,
                    .ui_min = 0.001,
                    .ui_max = 0.1,
                    .default_value = 0.01,
                    .help = "how much nearer than the ray an occluder must be, as a fraction of "
                            "the distance: larger removes speckles, smaller keeps thin shadows",
                    .logarithmic = true},
                   {.key = "thickness",
                    .label = "Occluder depth",
                    .min = 0,
                    .max = 1e7,
                    .ui_min = 0.1,
                    .ui_max = 100,
                    .unit = "scene",
                    .default_value = 20.0,
                    .help = "how deep things are assumed behind their visible surface",
                    .logarithmic = true}},
        .create = make,
        .needs_geometry = true,
        .example = {"--colour", "0.8,0.62,0.38", "--mode", "screen"},
    };
    return info;
}

} // namespace capriccio::effects
