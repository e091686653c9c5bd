#include "capriccio/samples/sample_scenes.h"

#include "capriccio/core/error.h"
#include "capriccio/core/random.h"
#include "samples/sample_scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string_view>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

namespace capriccio {
namespace samples {
namespace {

struct CatalogueEntry {
    std::string_view name;
    Look look;
    Rgb display; ///< the colour a material mask shows it in, chosen to tell materials apart
};

// Albedos are plausible scene-linear reflectances; display colours are distinct hues.
constexpr std::array kCatalogue{
    CatalogueEntry{"Ground", {{0.16f, 0.20f, 0.09f}}, {0.20f, 0.55f, 0.15f}},
    CatalogueEntry{"Street", {{0.09f, 0.09f, 0.10f}}, {0.25f, 0.25f, 0.32f}},
    CatalogueEntry{"Pavement", {{0.36f, 0.34f, 0.31f}}, {0.45f, 0.30f, 0.10f}},
    CatalogueEntry{"Paving", {{0.42f, 0.38f, 0.33f}}, {0.85f, 0.55f, 0.30f}},
    CatalogueEntry{"Brick", {{0.40f, 0.15f, 0.08f}}, {0.80f, 0.18f, 0.10f}},
    CatalogueEntry{"Stone", {{0.52f, 0.47f, 0.38f}}, {0.90f, 0.85f, 0.55f}},
    CatalogueEntry{"Render", {{0.68f, 0.64f, 0.56f}}, {0.95f, 0.95f, 0.90f}},
    CatalogueEntry{"Concrete", {{0.42f, 0.42f, 0.41f}}, {0.50f, 0.50f, 0.58f}},
    CatalogueEntry{"Glass", {{0.04f, 0.06f, 0.08f}, 0.12f}, {0.15f, 0.60f, 0.95f}},
    CatalogueEntry{"Roof", {{0.18f, 0.15f, 0.14f}}, {0.50f, 0.20f, 0.50f}},
    CatalogueEntry{"Marble", {{0.78f, 0.76f, 0.72f}}, {1.00f, 0.70f, 0.85f}},
    CatalogueEntry{"Lead", {{0.22f, 0.25f, 0.27f}}, {0.30f, 0.50f, 0.55f}},
    CatalogueEntry{"Water", {{0.03f, 0.08f, 0.10f}, 0.30f}, {0.05f, 0.25f, 0.90f}},
};

/// Collects primitives, dense material ids (in order of first use) and one object per primitive.
class Builder {
public:
    explicit Builder(std::string name) {
        m_scene.name = std::move(name);
        m_scene.looks.push_back({}); // id 0: none
        m_scene.lighting = {
            .sun_direction = glm::normalize(glm::dvec3(-0.45, -0.6, 0.75)),
            .sun = {1.30f, 1.20f, 1.05f},
            .ambient = {0.28f, 0.32f, 0.40f},
            .sky_zenith = {0.22f, 0.38f, 0.75f},
            .sky_horizon = {0.68f, 0.76f, 0.86f},
            .haze_distance = kInf,
        };
    }

    /// The id of a catalogue material, added on first use.
    std::uint32_t material(std::string_view name) {
        const std::string key(name);
        if (const std::uint32_t id = m_scene.materials.find(key); id != 0)
            return id;
        for (const CatalogueEntry& e : kCatalogue)
            if (e.name == name) {
                m_scene.looks.push_back(e.look);
                return m_scene.materials.add(key, e.display);
            }
        // Only a misspelt name in this file gets here; every scene is rendered by the tests.
        throw std::logic_error("sample scene: no material called '" + key + "'");
    }

    /// A rule for `base` with an optional top material and window glass.
    MaterialRule rule(std::string_view base, std::string_view top = {},
                      std::string_view glass = {}) {
        MaterialRule r;
        r.base = material(base);
        r.top = top.empty() ? 0 : material(top);
        r.glass = glass.empty() ? 0 : material(glass);
        return r;
    }

    void add(std::string object, Shape shape, MaterialRule rule) {
        m_scene.primitives.push_back({shape, std::move(rule)});
        m_scene.objects.add(std::move(object));
    }

    /// The ground plane z = 0: unbounded in perspective, the site rectangle in orthographic so
    /// the sky shows around it.
    void ground(const SampleOptions& options, glm::dvec2 site_min, glm::dvec2 site_max,
                MaterialRule rule) {
        GroundPlane g;
        if (options.orthographic) {
            g.min = site_min;
            g.max = site_max;
        }
        add("Ground", g, std::move(rule));
    }

    Scene& scene() noexcept { return m_scene; }

private:
    Scene m_scene;
};

Zone zone(Builder& b, glm::dvec2 min, glm::dvec2 max, std::string_view material) {
    return {min, max, b.material(material)};
}

/// The perspective view, or an orthographic view from direction `ortho_from` (towards the
/// camera) framing every primitive with a small margin.
Camera make_camera(const SampleOptions& o, const std::vector<Primitive>& primitives, glm::dvec3 eye,
                   glm::dvec3 target, double fov_y_deg, glm::dvec3 ortho_from) {
    const glm::dvec3 up{0, 0, 1};
    if (!o.orthographic)
        return Camera::look_at(eye, target, up, fov_y_deg, o.width, o.height);
    Aabb all;
    for (const Primitive& p : primitives) {
        const Aabb b = bounds(p.shape);
        all = {glm::min(all.min, b.min), glm::max(all.max, b.max)};
    }
    const glm::dvec3 centre = 0.5 * (all.min + all.max);
    // Far enough back that the whole scene has positive depth.
    const glm::dvec3 back = 2.0 * glm::length(all.max - all.min) * glm::normalize(ortho_from);
    const Camera probe = Camera::look_at_ortho(centre + back, centre, up, 1.0, o.width, o.height);
    glm::dvec2 lo(kInf), hi(-kInf);
    for (int corner = 0; corner < 8; ++corner) {
        const glm::dvec3 p{(corner & 1 ? all.max : all.min).x, (corner & 2 ? all.max : all.min).y,
                           (corner & 4 ? all.max : all.min).z};
        const glm::dvec2 c(probe.world_to_camera() * glm::dvec4(p, 1.0));
        lo = glm::min(lo, c);
        hi = glm::max(hi, c);
    }
    const glm::dvec2 mid = 0.5 * (lo + hi);
    const glm::dvec3 shift = mid.x * glm::dvec3(probe.camera_to_world()[0]) +
                             mid.y * glm::dvec3(probe.camera_to_world()[1]);
    const double aspect = double(o.width) / o.height;
    const double view_width = 1.04 * std::max(hi.x - lo.x, (hi.y - lo.y) * aspect);
    return Camera::look_at_ortho(centre + shift + back, centre + shift, up, view_width, o.width,
                                 o.height);
}

Scene boxes(const SampleOptions& o) {
    Builder b("boxes");
    MaterialRule ground = b.rule("Ground");
    ground.zones.push_back(zone(b, {-6, -4}, {6, 7.5}, "Paving"));
    b.ground(o, {-8, -6}, {8, 9.5}, ground);
    b.add("Plinth", Box{{0.5, -2.5, 0}, {4.5, 1.5, 1.2}}, b.rule("Stone"));
    b.add("Sphere", Sphere{{2.5, -0.5, 2.3}, 1.1}, b.rule("Marble"));
    b.add("Block", Box{{-4.5, -1.5, 0}, {-1, 2, 3.2}}, b.rule("Brick", "Roof"));
    MaterialRule tall = b.rule("Render", "Roof", "Glass");
    tall.floor_height = 2.0;
    tall.bay_width = 1.25;
    b.add("Tall box", Box{{-2, 3.5, 0}, {0.5, 6, 6.2}}, tall);
    b.add("Cylinder", Cylinder{{3.2, 4.5}, 0.9, 0, 4}, b.rule("Concrete", "Lead"));
    Scene s = std::move(b.scene());
    s.camera = make_camera(o, s.primitives, {7, -13, 5.5}, {0, 1.5, 1.5}, 42, {1, -1.2, 1.1});
    s.lighting.haze_distance = 2000;
    return s;
}

Scene courtyard(const SampleOptions& o) {
    Builder b("courtyard");
    MaterialRule ground = b.rule("Ground");
    ground.zones.push_back(zone(b, {-14, -9}, {14, 9}, "Paving"));
    ground.zones.push_back(zone(b, {-2, -11.5}, {2, -9}, "Paving")); // the path to the gate
    b.ground(o, {-22, -18}, {22, 18}, ground);
    // Four walls of different heights; the south wall has a gate, the west wall an opening.
    b.add("North wall", Box{{-15, 9, 0}, {15, 10, 8}}, b.rule("Brick", "Stone"));
    b.add("South wall 1", Box{{-15, -10, 0}, {-2.6, -9, 2.5}}, b.rule("Stone"));
    b.add("South wall 2", Box{{2.6, -10, 0}, {15, -9, 2.5}}, b.rule("Stone"));
    b.add("West wall 1", Box{{-15, -9, 0}, {-14, 2, 5}}, b.rule("Render", "Stone"));
    b.add("West wall 2", Box{{-15, 4.5, 0}, {-14, 9, 5}}, b.rule("Render", "Stone"));
    b.add("East wall", Box{{14, -9, 0}, {15, 9, 6.5}}, b.rule("Brick", "Stone"));
    for (int i = 0; i < 2; ++i) {
        const double x = i == 0 ? -2.6 : 2.0;
        const std::string n = std::to_string(i + 1);
        b.add("Gate pier " + n, Box{{x, -10.2, 0}, {x + 0.6, -8.8, 3.2}}, b.rule("Stone"));
        b.add("Finial " + n, Sphere{{x + 0.3, -9.5, 3.55}, 0.35}, b.rule("Marble"));
    }
    // A colonnade before the north wall carrying a lintel.
    for (int i = 0; i < 6; ++i)
        b.add("Column " + std::to_string(i + 1), Cylinder{{-10 + 4 * i, 6.5}, 0.35, 0, 4.5},
              b.rule("Marble"));
    b.add("Lintel", Box{{-10.6, 6.0, 4.5}, {10.6, 7.0, 5.2}}, b.rule("Stone"));
    b.add("Basin", Box{{-2.5, -3.5, 0}, {2.5, -0.5, 0.6}}, b.rule("Stone", "Water"));
    Scene s = std::move(b.scene());
    s.camera = make_camera(o, s.primitives, {5, -27, 7}, {0, 2, 1.5}, 50, {-0.75, -1, 0.95});
    s.lighting.haze_distance = 3000;
    return s;
}

/// A London-like street: a grid of blocks either side of an avenue that runs away from the
/// camera to a domed building, with a tall building in the right foreground.
Scene city(const SampleOptions& o) {
    Builder b("city");
    SplitMix64 rng(0x5eed'0000'0000ull ^ o.seed);
    constexpr double avenue = 8;   // half width of the avenue's roadway
    constexpr double street = 12;  // roadway of the other streets
    constexpr double block_x = 40; // block footprints, pavement included
    constexpr double block_y = 30;
    constexpr double pavement = 3; // pavement width around each block
    constexpr double kerb = 0.15;  // pavement height
    constexpr int columns = 3;     // blocks each side of the avenue
    constexpr int rows = 11;
    constexpr double first_row = -30;
    const double last_row_end = first_row + rows * (block_y + street) - street;
    const double plaza_y = last_row_end + street; // the domed building's site starts here
    const double city_x = avenue + columns * (block_x + street);

    MaterialRule ground = b.rule("Ground");
    ground.zones.push_back(zone(b, {-city_x, first_row - 60}, {city_x, plaza_y + 80}, "Street"));
    b.ground(o, {-city_x - 10, first_row - 20}, {city_x + 10, plaza_y + 70}, ground);

    const std::array<std::string_view, 4> walls{"Brick", "Stone", "Render", "Concrete"};
    int block = 0;
    for (int r = 0; r < rows; ++r) {
        for (int side = -1; side <= 1; side += 2) {
            for (int c = 0; c < columns; ++c) {
                const double inner = avenue + c * (block_x + street);
                const double x0 = side > 0 ? inner : -inner - block_x;
                const double y0 = first_row + r * (block_y + street);
                const glm::dvec2 lo{x0, y0}, hi{x0 + block_x, y0 + block_y};
                const std::string n = std::to_string(++block);
                b.add("Pavement " + n, Box{{lo, 0}, {hi, kerb}}, b.rule("Pavement"));
                const glm::dvec2 plot_lo = lo + pavement, plot_hi = hi - pavement;
                if (r == 0 && side > 0 && c == 0) {
                    // The foreground building: a stone podium and a glass tower.
                    MaterialRule podium = b.rule("Stone", "Roof", "Glass");
                    podium.floor_height = 4.5;
                    b.add("Tower podium", Box{{plot_lo, kerb}, {plot_hi, 9.0}}, podium);
                    b.add("Tower", Box{{plot_lo + 3.0, 9.0}, {plot_hi - 3.0, 78.0}},
                          b.rule("Glass", "Roof"));
                    continue;
                }
                // One building, or two side by side split along x or y.
                const double split = rng.uniform();
                const int axis = split < 0.45 ? 0 : split < 0.7 ? 1 : -1;
                const double at = rng.uniform(0.35, 0.65);
                for (int part = 0; part < (axis < 0 ? 1 : 2); ++part) {
                    glm::dvec2 p_lo = plot_lo, p_hi = plot_hi;
                    if (axis >= 0) {
                        const double cut = plot_lo[axis] + at * (plot_hi[axis] - plot_lo[axis]);
                        (part == 0 ? p_hi : p_lo)[axis] = cut;
                    }
                    const bool tower = rng.uniform() < 0.08;
                    const int storeys = tower ? rng.integer(14, 24) : rng.integer(3, 10);
                    MaterialRule rule =
                        b.rule(walls[std::size_t(rng.integer(0, 3))], "Roof", "Glass");
                    rule.floor_height = rng.uniform(3.2, 4.0);
                    rule.bay_width = rng.uniform(2.5, 4.0);
                    const double height = kerb + storeys * rule.floor_height + 1.0;
                    const std::string name = "Block " + n + (axis < 0 ? "" : part == 0 ? "a" : "b");
                    b.add(name, Box{{p_lo, kerb}, {p_hi, height}}, rule);
                }
            }
        }
    }
    // The domed building closing the avenue's view.
    const double dome_y = plaza_y + 33;
    b.add("Plaza pavement", Box{{-34, plaza_y, 0}, {34, plaza_y + 66, kerb}}, b.rule("Pavement"));
    MaterialRule base = b.rule("Stone", "Roof", "Glass");
    base.floor_height = 5;
    b.add("Rotunda", Box{{-30, plaza_y + 6, kerb}, {30, plaza_y + 60, 20}}, base);
    b.add("Drum", Cylinder{{0, dome_y}, 14, 20, 38}, b.rule("Stone"));
    b.add("Dome", Sphere{{0, dome_y, 38}, 14.5}, b.rule("Lead"));
    b.add("Lantern", Cylinder{{0, dome_y}, 2, 51, 58}, b.rule("Stone", "Lead"));

    Scene s = std::move(b.scene());
    s.camera = make_camera(o, s.primitives, {-2.5, first_row - 12, 9}, {0, 150, 6}, 50,
                           {-1.3, -0.75, 1.05});
    s.lighting.haze_distance = 1800;
    return s;
}

struct SceneEntry {
    std::string_view name;
    Scene (*build)(const SampleOptions&);
};

/// The same city seen from above the roofs, as the seed paper's London is (the walkthrough's
/// scene): roofs catch the light, the tower stands in the right foreground, the avenue runs
/// away to the dome.
Scene city_aerial(const SampleOptions& o) {
    Scene s = city(o);
    s.camera = make_camera(o, s.primitives, {-12, -150, 95}, {4, 160, 40}, 36, {-1.3, -0.75, 1.05});
    return s;
}

constexpr std::array kScenes{SceneEntry{"boxes", boxes}, SceneEntry{"city", city},
                             SceneEntry{"city_aerial", city_aerial},
                             SceneEntry{"courtyard", courtyard}};

} // namespace

Scene build_sample_scene(const std::string& name, const SampleOptions& options) {
    if (options.width <= 0 || options.height <= 0)
        throw ParameterError("sample scene: image size must be positive (got " +
                             std::to_string(options.width) + "x" + std::to_string(options.height) +
                             ")");
    for (const SceneEntry& e : kScenes)
        if (e.name == name)
            return e.build(options);
    std::string known;
    for (const SceneEntry& e : kScenes)
        known += (known.empty() ? "" : ", ") + std::string(e.name);
    throw ParameterError("sample scene: unknown name '" + name + "' (known: " + known + ")");
}

} // namespace samples

std::vector<std::string> sample_scene_names() {
    std::vector<std::string> names;
    for (const samples::SceneEntry& e : samples::kScenes)
        names.emplace_back(e.name);
    return names;
}

EPix render_sample_scene(const std::string& name, const SampleOptions& options) {
    const samples::Scene scene = samples::build_sample_scene(name, options);
    EPix epix = samples::render_scene(scene, options.threads);
    epix.source = "capriccio sample " + name + " " + std::to_string(options.width) + "x" +
                  std::to_string(options.height) + " " +
                  (options.orthographic ? "orthographic" : "perspective") + " seed " +
                  std::to_string(options.seed);
    epix.validate("sample " + name);
    return epix;
}

} // namespace capriccio
