#pragma once
/// A 3D model read through Assimp and flattened into world-space triangle meshes, in metres with
/// +Z up, ready for the renderer (render/render_model.h).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "capriccio/core/colour.h"
#include "capriccio/core/epix.h"

namespace capriccio::render {

/// A decoded texture: 8-bit sRGB-encoded RGBA, rows top-down.
struct ModelTexture {
    std::string name; ///< the file found (or "embedded #k")
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
};

/// A material as the modeler named it: base colour (scene-linear) times an optional texture.
struct ModelMaterial {
    std::string name;
    Rgb base_colour{0.8f, 0.8f, 0.8f};
    int texture = -1; ///< index into Model::textures, −1 for none
};

/// One placed mesh: triangles in world space (metres, Z up) of one material and one object.
struct ModelMesh {
    std::uint32_t material = 0; ///< index into Model::materials
    std::uint32_t object = 0;   ///< index into Model::objects
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;     ///< unit, world space
    std::vector<glm::vec2> uvs;         ///< texture coordinates, v up (OpenGL)
    std::vector<std::uint32_t> indices; ///< three per triangle
};

/// A camera stored in the model file, in the model's world space (metres, Z up).
struct ModelCamera {
    std::string name;
    glm::dvec3 eye{0.0}, target{0.0, 1.0, 0.0}, up{0.0, 0.0, 1.0};
    double fov_x_deg = 45; ///< horizontal field of view
    double aspect = 0;     ///< width / height the camera was made for; 0 when unknown
};

struct Model {
    std::vector<ModelMesh> meshes;
    std::vector<ModelMaterial> materials; ///< only those some mesh uses, in file order
    std::vector<std::string> objects;     ///< node names of the placed meshes
    std::vector<ModelTexture> textures;
    std::vector<ModelCamera> cameras;
    /// Always metres and Z up once loaded; `units_note` says what the file stated or was assumed.
    SceneUnits units{1.0, 'Z'};
    std::string units_note;
    glm::dvec3 bounds_min{0.0}, bounds_max{0.0};
    std::size_t triangles = 0;
    std::vector<std::string> warnings; ///< textures not found, primitives skipped
};

/// What the file does not say, or says wrongly.
struct ModelOptions {
    /// Metres per file unit; unset: the file's own statement, else an assumption by format.
    std::optional<double> metres_per_unit;
    /// The up axis of the file's data ('Y' or 'Z'); unset: by format.
    std::optional<char> up_axis;
};

/// Reads OBJ, glTF 2.0/GLB, 3DS, DXF, COLLADA, FBX, PLY, STL, IFC and the other formats Assimp
/// knows; bakes node transforms, units and the up axis into the vertices. Textures are looked up
/// beside the model, case-insensitively and by stem when the extension differs. Throws FileError
/// for a missing or unreadable file and FormatError for a file with no triangles.
Model load_model(const std::filesystem::path& path, const ModelOptions& options = {});

/// The file in `folder` named like `reference` (a path as a model wrote it, any slashes):
/// exact relative path, then the file name in any case, then the stem with any image extension.
/// Empty when none exists.
std::filesystem::path find_texture(const std::filesystem::path& folder,
                                   const std::string& reference);

} // namespace capriccio::render
