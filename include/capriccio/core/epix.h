#pragma once
/// The enriched-pixel image: colour, depth, material and the camera that made them.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "capriccio/core/camera.h"
#include "capriccio/core/colour.h"
#include "capriccio/core/id_table.h"
#include "capriccio/core/plane.h"

namespace capriccio {

/// Per-pixel ranked id coverage, as Cryptomatte delivers it: rank 0 has the largest coverage.
/// Ids are the dense ids of the matching IdTable (0 = none); coverage is in [0, 1].
struct IdCoverage {
    std::vector<Plane<std::uint32_t>> ids;
    std::vector<Plane<float>> coverage;
    int ranks() const noexcept { return int(ids.size()); }
    /// Coverage of `id` at pixel (x, y): the sum over the ranks that hold it.
    float coverage_of(std::uint32_t id, int x, int y) const noexcept;
    bool operator==(const IdCoverage&) const = default;
};

/// The scene's units and axes, as the modeler stated them.
struct SceneUnits {
    double metres_per_unit = 1.0;
    char up_axis = 'Z'; ///< 'Z' (architecture, Blender) or 'Y' (glTF, photographs)
    bool operator==(const SceneUnits&) const = default;
};

/// An EPix. Every plane present has the camera's size; `validate()` checks it.
struct EPix {
    /// Scene-linear Rec.709 RGBA, premultiplied; alpha is geometry coverage (0 = background).
    Plane<Rgba> colour;
    /// Planar distance along the view axis in scene units; +inf where no surface was hit.
    Plane<float> depth;
    /// Dense material ids into `materials`; 0 = none.
    Plane<std::uint32_t> material;
    IdTable materials;
    /// Optional dense object ids into `objects`; 0 = none.
    std::optional<Plane<std::uint32_t>> object;
    IdTable objects;
    /// Optional unit normals in world space.
    std::optional<Plane<glm::vec3>> normal;
    /// Optional anti-aliased coverage of materials / objects (from Cryptomatte).
    std::optional<IdCoverage> material_coverage;
    std::optional<IdCoverage> object_coverage;
    Camera camera;
    SceneUnits units;
    /// Provenance: which importer made this EPix from what, with its parameters.
    std::string source;

    EPix() = default;
    /// Allocates colour (transparent black), depth (+inf) and material (0) planes for `camera`.
    explicit EPix(const Camera& camera);

    int width() const noexcept { return colour.width(); }
    int height() const noexcept { return colour.height(); }
    /// True where a surface was hit.
    bool has_surface(int x, int y) const noexcept;
    /// Throws FormatError (context `what`) when a plane's size differs from the camera's, or an
    /// id exceeds its table.
    void validate(const std::string& what) const;

    bool operator==(const EPix&) const = default;
};

} // namespace capriccio
