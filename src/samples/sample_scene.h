#pragma once
// A sample scene before rendering: its primitives, materials, lights and camera. Internal to the
// samples module; the tests use it to check each pixel against the primitive it shows.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "capriccio/core/camera.h"
#include "capriccio/core/colour.h"
#include "capriccio/core/epix.h"
#include "capriccio/core/id_table.h"
#include "capriccio/samples/sample_scenes.h"
#include "samples/scene_primitives.h"

namespace capriccio::samples {

/// A rectangle of the ground (x, y in metres) with its own material, e.g. a street.
struct Zone {
    glm::dvec2 min{0.0};
    glm::dvec2 max{0.0};
    std::uint32_t material = 0;
};

/// How a primitive picks the material id of a hit point.
struct MaterialRule {
    std::uint32_t base = 0;    ///< everywhere not overridden below
    std::uint32_t top = 0;     ///< upward-facing flat faces (roofs, copings, water); 0 = base
    std::uint32_t glass = 0;   ///< window panes on the vertical faces of a box; 0 = none
    double floor_height = 3.5; ///< window rhythm: storey height in metres
    double bay_width = 3.0;    ///< window rhythm: target bay width in metres
    std::vector<Zone> zones;   ///< upward faces: the first zone containing the point wins
};

/// One primitive; its object id is its index in `Scene::primitives` plus one.
struct Primitive {
    Shape shape;
    MaterialRule material;
};

/// How a material looks under the scene's lights.
struct Look {
    Rgb albedo;             ///< scene-linear diffuse reflectance
    float reflection = 0.f; ///< fraction of the sky mirrored (glass, water)
};

/// The fixed lighting of every sample scene; colours are scene-linear.
struct Lighting {
    glm::dvec3 sun_direction{0.0, 0.0, 1.0}; ///< unit world vector towards the sun
    Rgb sun;                                 ///< irradiance of a surface facing the sun
    Rgb ambient;                             ///< sky irradiance of an upward surface
    Rgb sky_zenith;
    Rgb sky_horizon;
    double haze_distance = kInf; ///< metres over which perspective views fade to the horizon
};

struct Scene {
    std::string name;
    Camera camera;
    IdTable materials;
    std::vector<Look> looks; ///< by material id; [0] (none) is unused
    IdTable objects;         ///< object i + 1 names primitives[i]
    std::vector<Primitive> primitives;
    Lighting lighting;
};

/// Builds the named scene for `options` (its size, projection and seed) without rendering it.
/// Throws ParameterError for an unknown name or a non-positive size.
Scene build_sample_scene(const std::string& name, const SampleOptions& options);

/// Ray casts every pixel centre of `scene.camera` on `threads` threads (0 = all cores); the
/// result does not depend on the thread count. Sets every plane but `source`.
EPix render_scene(const Scene& scene, int threads);

} // namespace capriccio::samples
