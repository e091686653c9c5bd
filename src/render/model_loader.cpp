// Reading a model through Assimp: node transforms, units and the up axis are baked into
// world-space vertices once, so the renderer knows nothing about file formats.
#include "capriccio/render/model.h"

#include "capriccio/core/error.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <system_error>

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

namespace capriccio::render {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

/// The entry of `folder` whose name equals `name` ignoring case; empty when none.
fs::path find_in_folder(const fs::path& folder, const std::string& name) {
    std::error_code ec;
    if (fs::exists(folder / name, ec))
        return folder / name;
    const std::string wanted = lower(name);
    for (const auto& entry : fs::directory_iterator(folder, ec))
        if (lower(entry.path().filename().string()) == wanted)
            return entry.path();
    return {};
}

bool is_image_extension(const std::string& ext) {
    static const char* const known[] = {".png",  ".jpg", ".jpeg", ".tga", ".bmp", ".tif",
                                        ".tiff", ".exr", ".hdr",  ".gif", ".dds", ".webp"};
    return std::any_of(std::begin(known), std::end(known), [&](const char* k) { return ext == k; });
}

/// Assimp's world is right-handed and Y up for nearly every format (its loaders convert); the
/// EPix world of the project's scenes is Z up. The rotation maps (x, y, z) to (x, −z, y).
glm::dmat4 to_z_up(char file_up) {
    glm::dmat4 m(1.0);
    if (file_up == 'Y') {
        m[1] = {0, 0, 1, 0};  // file +Y becomes world +Z
        m[2] = {0, -1, 0, 0}; // file +Z becomes world −Y
    }
    return m;
}

glm::dmat4 to_glm(const aiMatrix4x4& a) {
    // Assimp matrices are row-major with column vectors; glm is column-major.
    return glm::dmat4(a.a1, a.b1, a.c1, a.d1, a.a2, a.b2, a.c2, a.d2, a.a3, a.b3, a.c3, a.d3, a.a4,
                      a.b4, a.c4, a.d4);
}

/// The file's up axis as Assimp delivers it: formats it does not convert keep their habit.
char default_up_axis(const std::string& ext) {
    return (ext == ".stl" || ext == ".ply") ? 'Z' : 'Y';
}

/// Metres per unit: the file's statement where Assimp leaves it unapplied, else by format.
double file_units(const aiScene& scene, const std::string& ext, std::string& note) {
    if (ext == ".fbx" && scene.mMetaData) {
        double cm = 0;
        float cm_f = 0;
        if (scene.mMetaData->Get("UnitScaleFactor", cm) ||
            (scene.mMetaData->Get("UnitScaleFactor", cm_f) && (cm = cm_f) != 0)) {
            if (cm > 0) {
                note = "FBX UnitScaleFactor " + std::to_string(cm) + " cm per unit";
                return cm / 100.0;
            }
        }
    }
    if (ext == ".dae") {
        note = "COLLADA <unit>, applied by the importer";
        return 1.0;
    }
    if (ext == ".gltf" || ext == ".glb") {
        note = "glTF units are metres";
        return 1.0;
    }
    if (ext == ".ifc") {
        note = "IFC units, applied by the importer";
        return 1.0;
    }
    note = "the file states no unit; metres assumed (--units to change)";
    return 1.0;
}

/// Decodes a texture file (or an embedded compressed one) to 8-bit RGBA.
bool decode_image(const std::string& name, OIIO::Filesystem::IOProxy* proxy, ModelTexture& out) {
    OIIO::ImageSpec config;
    auto in = OIIO::ImageInput::open(name, &config, proxy);
    if (!in) {
        (void)OIIO::geterror();
        return false;
    }
    const OIIO::ImageSpec& spec = in->spec();
    const int channels = spec.nchannels;
    if (spec.width <= 0 || spec.height <= 0 || channels <= 0 ||
        std::int64_t(spec.width) * spec.height > (std::int64_t(1) << 26))
        return false;
    std::vector<std::uint8_t> pixels(std::size_t(spec.width) * spec.height * channels);
    if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, pixels.data())) {
        (void)in->geterror();
        return false;
    }
    out.width = spec.width;
    out.height = spec.height;
    out.rgba.resize(std::size_t(spec.width) * spec.height * 4);
    for (std::size_t i = 0, n = std::size_t(spec.width) * spec.height; i < n; ++i) {
        const std::uint8_t* p = &pixels[i * channels];
        std::uint8_t* q = &out.rgba[i * 4];
        if (channels >= 3) {
            q[0] = p[0];
            q[1] = p[1];
            q[2] = p[2];
        } else {
            q[0] = q[1] = q[2] = p[0];
        }
        q[3] = channels == 4 ? p[3] : channels == 2 ? p[1] : 255;
    }
    return true;
}

class Converter {
public:
    Converter(const aiScene& scene, const fs::path& path, glm::dmat4 root, Model& model)
        : m_scene(scene), m_folder(path.parent_path()), m_root(root), m_model(model) {}

    void run() {
        visit(*m_scene.mRootNode, m_root);
        cameras();
    }

private:
    void visit(const aiNode& node, const glm::dmat4& parent) {
        const glm::dmat4 world = parent * to_glm(node.mTransformation);
        m_node_world[&node] = world;
        if (node.mNumMeshes > 0) {
            std::string name = node.mName.C_Str();
            if (name.empty())
                name = "object " + std::to_string(m_model.objects.size() + 1);
            const auto object = std::uint32_t(m_model.objects.size());
            m_model.objects.push_back(name);
            for (unsigned i = 0; i < node.mNumMeshes; ++i)
                add_mesh(*m_scene.mMeshes[node.mMeshes[i]], world, object);
        }
        for (unsigned i = 0; i < node.mNumChildren; ++i)
            visit(*node.mChildren[i], world);
    }

    void add_mesh(const aiMesh& mesh, const glm::dmat4& world, std::uint32_t object) {
        if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) {
            m_skipped_primitives += mesh.mNumFaces;
            return;
        }
        ModelMesh out;
        out.material = material(mesh.mMaterialIndex);
        out.object = object;
        const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(glm::dmat3(world)));
        out.positions.reserve(mesh.mNumVertices);
        for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
            const aiVector3D& p = mesh.mVertices[v];
            out.positions.emplace_back(world * glm::dvec4(p.x, p.y, p.z, 1.0));
            glm::dvec3 n(0.0, 0.0, 1.0);
            if (mesh.mNormals) {
                n = normal_matrix *
                    glm::dvec3(mesh.mNormals[v].x, mesh.mNormals[v].y, mesh.mNormals[v].z);
                const double len = glm::length(n);
                n = len > 0 && std::isfinite(len) ? n / len : glm::dvec3(0.0, 0.0, 1.0);
            }
            out.normals.emplace_back(n);
            out.uvs.emplace_back(mesh.mTextureCoords[0] ? glm::vec2(mesh.mTextureCoords[0][v].x,
                                                                    mesh.mTextureCoords[0][v].y)
                                                        : glm::vec2(0.0f));
        }
        for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
            const aiFace& face = mesh.mFaces[f];
            if (face.mNumIndices != 3) {
                ++m_skipped_primitives; // lines and points of mixed meshes have no surface
                continue;
            }
            out.indices.insert(out.indices.end(), face.mIndices, face.mIndices + 3);
        }
        if (out.indices.empty())
            return;
        m_model.triangles += out.indices.size() / 3;
        for (const glm::vec3& p : out.positions) {
            m_model.bounds_min = glm::min(m_model.bounds_min, glm::dvec3(p));
            m_model.bounds_max = glm::max(m_model.bounds_max, glm::dvec3(p));
        }
        m_model.meshes.push_back(std::move(out));
    }

    /// The dense index of Assimp material `index`, made on first use so unused ones are left out.
    std::uint32_t material(unsigned index) {
        if (auto it = m_materials.find(index); it != m_materials.end())
            return it->second;
        const aiMaterial& m = *m_scene.mMaterials[index];
        ModelMaterial out;
        aiString name;
        out.name = m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS && name.length > 0
                       ? name.C_Str()
                       : "material " + std::to_string(index);
        aiColor4D colour;
        if (m.Get(AI_MATKEY_BASE_COLOR, colour) == AI_SUCCESS ||
            m.Get(AI_MATKEY_COLOR_DIFFUSE, colour) == AI_SUCCESS)
            out.base_colour = {colour.r, colour.g, colour.b};
        aiString texture;
        if (m.GetTexture(aiTextureType_BASE_COLOR, 0, &texture) == AI_SUCCESS ||
            m.GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS) {
            out.texture = this->texture(texture.C_Str());
        }
        const auto id = std::uint32_t(m_model.materials.size());
        m_model.materials.push_back(std::move(out));
        m_materials[index] = id;
        return id;
    }

    int texture(const std::string& reference) {
        if (auto it = m_textures.find(reference); it != m_textures.end())
            return it->second;
        ModelTexture tex;
        bool ok = false;
        if (const aiTexture* embedded = m_scene.GetEmbeddedTexture(reference.c_str())) {
            tex.name = "embedded " + reference;
            if (embedded->mHeight == 0) {
                std::string hint = embedded->achFormatHint;
                OIIO::Filesystem::IOMemReader proxy(embedded->pcData, embedded->mWidth);
                ok = decode_image("embedded." + (hint.empty() ? std::string("png") : hint), &proxy,
                                  tex);
            } else {
                tex.width = int(embedded->mWidth);
                tex.height = int(embedded->mHeight);
                tex.rgba.resize(std::size_t(tex.width) * tex.height * 4);
                for (std::size_t i = 0; i < std::size_t(tex.width) * tex.height; ++i) {
                    const aiTexel& t = embedded->pcData[i];
                    tex.rgba[i * 4 + 0] = t.r;
                    tex.rgba[i * 4 + 1] = t.g;
                    tex.rgba[i * 4 + 2] = t.b;
                    tex.rgba[i * 4 + 3] = t.a;
                }
                ok = true;
            }
        } else if (const fs::path file = find_texture(m_folder, reference); !file.empty()) {
            tex.name = file.filename().string();
            ok = decode_image(file.string(), nullptr, tex);
            if (!ok)
                m_model.warnings.push_back("texture " + file.string() + " cannot be read");
        } else {
            m_model.warnings.push_back("texture " + reference + " not found beside the model");
        }
        int index = -1;
        if (ok) {
            index = int(m_model.textures.size());
            m_model.textures.push_back(std::move(tex));
        }
        m_textures[reference] = index;
        return index;
    }

    void cameras() {
        for (unsigned i = 0; i < m_scene.mNumCameras; ++i) {
            const aiCamera& c = *m_scene.mCameras[i];
            const aiNode* node = m_scene.mRootNode->FindNode(c.mName);
            const glm::dmat4 world =
                node && m_node_world.count(node) ? m_node_world.at(node) : m_root;
            ModelCamera out;
            out.name = c.mName.C_Str();
            out.eye = world * glm::dvec4(c.mPosition.x, c.mPosition.y, c.mPosition.z, 1.0);
            out.target =
                world * glm::dvec4(c.mPosition.x + c.mLookAt.x, c.mPosition.y + c.mLookAt.y,
                                   c.mPosition.z + c.mLookAt.z, 1.0);
            out.up = glm::normalize(glm::dvec3(world * glm::dvec4(c.mUp.x, c.mUp.y, c.mUp.z, 0.0)));
            // Assimp documents mHorizontalFOV as half the angle, but its loaders store the full
            // one (3DS, COLLADA, glTF, FBX); the full angle is what they mean.
            out.fov_x_deg = c.mHorizontalFOV > 0 ? double(c.mHorizontalFOV) * 180.0 / M_PI : 45.0;
            out.aspect = c.mAspect;
            m_model.cameras.push_back(out);
        }
    }

public:
    std::size_t m_skipped_primitives = 0;

private:
    const aiScene& m_scene;
    fs::path m_folder;
    glm::dmat4 m_root;
    Model& m_model;
    std::map<unsigned, std::uint32_t> m_materials;
    std::map<std::string, int> m_textures;
    std::map<const aiNode*, glm::dmat4> m_node_world;
};

} // namespace

fs::path find_texture(const fs::path& folder, const std::string& reference) {
    std::string ref = reference;
    std::replace(ref.begin(), ref.end(), '\\', '/');
    if (ref.empty())
        return {};
    std::error_code ec;
    const fs::path rel(ref);
    if (rel.is_relative() && fs::is_regular_file(folder / rel, ec))
        return folder / rel;
    // Follow the relative path one component at a time, ignoring case (3DS stores names in
    // upper case; files on disk are often lower case).
    fs::path at = folder;
    bool followed = rel.is_relative();
    for (const auto& part : rel) {
        if (!followed)
            break;
        const std::string p = part.string();
        if (p == ".")
            continue;
        if (p == "..") {
            at = at.parent_path();
            continue;
        }
        at = find_in_folder(at, p);
        followed = !at.empty();
    }
    if (followed && fs::is_regular_file(at, ec))
        return at;
    const std::string name = rel.filename().string();
    if (fs::path f = find_in_folder(folder, name); !f.empty() && fs::is_regular_file(f, ec))
        return f;
    // Exporters keep the path of the artist's machine, sometimes of a .png later saved as .jpg:
    // the same stem beside the model, any image extension.
    const std::string stem = lower(rel.stem().string());
    for (const auto& entry : fs::directory_iterator(folder, ec)) {
        const fs::path& p = entry.path();
        if (lower(p.stem().string()) == stem && is_image_extension(lower(p.extension().string())))
            return p;
    }
    return {};
}

Model load_model(const fs::path& path, const ModelOptions& options) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        throw FileError(path.string(), fs::exists(path, ec) ? "not a file" : "no such file");
    const std::string ext = lower(path.extension().string());

    Assimp::Importer importer;
    // Lines and points are removed: only surfaces make depth.
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                                aiPrimitiveType_LINE | aiPrimitiveType_POINT);
    const unsigned flags = aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_GenNormals |
                           aiProcess_JoinIdenticalVertices | aiProcess_TransformUVCoords |
                           aiProcess_FindInvalidData | aiProcess_ValidateDataStructure;
    const aiScene* scene = importer.ReadFile(path.string(), flags);
    if (!scene || !scene->mRootNode) {
        const std::string why = importer.GetErrorString();
        // Assimp refuses a scene whose meshes were all lines or points, or that had none.
        if (why.find("No meshes") != std::string::npos ||
            why.find("no meshes") != std::string::npos)
            throw FormatError(path.string(), "the model has no triangles to render");
        throw FormatError(path.string(), "cannot read the model: " +
                                             (why.empty() ? "not a model Assimp can read" : why));
    }

    Model model;
    std::string note;
    double metres = file_units(*scene, ext, note);
    if (options.metres_per_unit) {
        metres = *options.metres_per_unit;
        note = "--units " + std::to_string(metres) + " metres per unit";
    }
    const char up = options.up_axis.value_or(default_up_axis(ext));
    model.units_note = note + "; file up axis " + std::string(1, up) + ", written Z up";
    model.bounds_min = glm::dvec3(std::numeric_limits<double>::infinity());
    model.bounds_max = -model.bounds_min;
    const glm::dmat4 root = glm::dmat4(glm::dmat3(metres)) * to_z_up(up);

    Converter converter(*scene, path, root, model);
    converter.run();
    if (converter.m_skipped_primitives > 0)
        model.warnings.push_back(std::to_string(converter.m_skipped_primitives) +
                                 " lines and points skipped (no surface)");
    if (model.triangles == 0)
        throw FormatError(path.string(), "the model has no triangles to render");
    return model;
}

} // namespace capriccio::render
