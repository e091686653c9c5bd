// The real models of ../shared/data/models render: Sponza (3DS), the Kenney tiles (glTF), the
// city block (OBJ and FBX, which must agree), the COLLADA interior and the DXF meshes.
#include "capriccio/render/model.h"
#include "capriccio/render/render_model.h"
#include "render_test_support.h"
#include "test_support.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

using namespace capriccio;
using namespace capriccio::render;

namespace {

struct DepthStats {
    int surface = 0; ///< pixels with a surface
    float min = std::numeric_limits<float>::infinity(), max = 0;
};

DepthStats depth_stats(const EPix& e) {
    DepthStats s;
    for (float d : e.depth.pixels())
        if (std::isfinite(d)) {
            ++s.surface;
            s.min = std::min(s.min, d);
            s.max = std::max(s.max, d);
        }
    return s;
}

/// Renders `model` framed automatically and checks what any good render of it shows: a good
/// share of the picture covered, depths positive and within the span of the model seen from the
/// eye, every material in the table, and every visible material id valid.
EPix render_framed(const Model& model, int width = 320, int height = 200) {
    RenderSettings s;
    s.camera = frame_model(model, width, height);
    s.lighting.shadows = true;
    s.shadow_map_size = 1024;
    const EPix e = render_model(model, s);
    const DepthStats d = depth_stats(e);
    EXPECT_GT(d.surface, width * height / 20) << "the model covers little of the picture";
    const double diagonal = glm::length(model.bounds_max - model.bounds_min);
    const double to_centre =
        glm::length(0.5 * (model.bounds_min + model.bounds_max) - e.camera.eye());
    EXPECT_GT(d.min, 0.0f);
    EXPECT_GE(d.min, to_centre - diagonal);
    EXPECT_LE(d.max, to_centre + diagonal);
    EXPECT_EQ(e.materials.size(), model.materials.size());
    for (std::uint32_t m : e.material.pixels())
        EXPECT_LE(m, e.materials.size());
    return e;
}

std::size_t texture_warnings(const Model& model) {
    return std::size_t(std::count_if(model.warnings.begin(), model.warnings.end(),
                                     [](const std::string& w) { return w.find("texture") == 0; }));
}

} // namespace

TEST(RenderRealModels, Sponza3ds) {
    CAPRICCIO_REQUIRE_DATA("models/dabrovic-sponza-3ds/sponza.3ds");
    const Model model = load_model(data_root / "models/dabrovic-sponza-3ds/sponza.3ds");
    EXPECT_EQ(model.triangles, 66454u);     // SOURCE.txt and rasterizr's own test
    EXPECT_LE(model.materials.size(), 20u); // 20 in the file, those used by meshes
    EXPECT_GE(model.materials.size(), 15u);
    EXPECT_EQ(texture_warnings(model), 0u); // upper-case 8.3 names found in lower case
    EXPECT_GE(model.textures.size(), 10u);
    EXPECT_EQ(model.cameras.size(), 1u);
    // 35 × 15.6 × 16.6 m high (SOURCE.txt, Y up there): the height is now along Z.
    const glm::dvec3 extent = model.bounds_max - model.bounds_min;
    EXPECT_NEAR(std::max(extent.x, extent.y), 35, 3);
    EXPECT_NEAR(extent.z, 16.6, 0.5);
    CAPRICCIO_REQUIRE_GL();
    render_framed(model);
    // The camera stored in the file renders too, from inside the atrium.
    RenderSettings s;
    s.camera = model_camera(model, model.cameras[0].name, 200, 120);
    const EPix e = render_model(model, s);
    EXPECT_GT(depth_stats(e).surface, 200 * 120 / 2);
}

TEST(RenderRealModels, KenneyGltfTiles) {
    CAPRICCIO_REQUIRE_DATA("models/kenney-city-builder-glb/models/building-small-a.glb");
    for (const char* name : {"building-small-a", "building-garage", "road-intersection",
                             "grass-trees-tall", "pavement-fountain"}) {
        SCOPED_TRACE(name);
        const Model model = load_model(data_root / "models/kenney-city-builder-glb/models" /
                                       (std::string(name) + ".glb"));
        EXPECT_GE(model.materials.size(), 1u);
        EXPECT_LE(model.materials.size(), 2u);  // SOURCE.txt: two materials per tile
        EXPECT_EQ(texture_warnings(model), 0u); // the external Textures/colormap.png
        EXPECT_EQ(model.textures.size(), 1u);
        // One 1 × 1 m grid tile, standing on z = 0.
        const glm::dvec3 extent = model.bounds_max - model.bounds_min;
        EXPECT_NEAR(extent.x, 1.0, 0.08);
        EXPECT_NEAR(extent.y, 1.0, 0.08);
        EXPECT_NEAR(model.bounds_min.z, 0.0, 1e-3);
        if (std::string(name) == "building-small-a") {
            EXPECT_NEAR(extent.z, 0.95, 0.01);
        }
        CAPRICCIO_REQUIRE_GL();
        render_framed(model);
    }
}

TEST(RenderRealModels, CityBlockObjAndFbxAgree) {
    CAPRICCIO_REQUIRE_DATA("models/3dcitybb-squareblock/SquareBlock.FBX");
    const auto dir = data_root / "models/3dcitybb-squareblock";
    const Model obj = load_model(dir / "SquareBlock.obj");
    const Model fbx = load_model(dir / "SquareBlock.FBX");
    EXPECT_EQ(obj.triangles, 100u);
    EXPECT_EQ(fbx.triangles, 100u);
    EXPECT_EQ(obj.materials.size(), 5u); // Assimp's unused DefaultMaterial is left out
    EXPECT_EQ(fbx.materials.size(), 5u);
    EXPECT_EQ(texture_warnings(obj), 0u);
    // The FBX's Windows paths to Facade*.png find the .jpg files here; its PaintedWall.jpg is
    // not shipped (the OBJ uses Paint_LightBrown.jpg instead), so that one material keeps its
    // colour, with a warning.
    EXPECT_EQ(texture_warnings(fbx), 1u);
    EXPECT_EQ(fbx.textures.size(), 4u);
    // The same 91 × 91 × 81 m block once the FBX node transforms and units are applied.
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(obj.bounds_min[a], fbx.bounds_min[a], 0.05) << "axis " << a;
        EXPECT_NEAR(obj.bounds_max[a], fbx.bounds_max[a], 0.05) << "axis " << a;
    }
    EXPECT_NEAR(obj.bounds_max.z - obj.bounds_min.z, 81, 1);
    CAPRICCIO_REQUIRE_GL();
    const EPix a = render_framed(obj);
    RenderSettings s;
    s.camera = a.camera;
    const EPix b = render_model(fbx, s);
    int both = 0, close = 0, differ = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const float da = a.depth.at(x, y), db = b.depth.at(x, y);
            if (std::isfinite(da) != std::isfinite(db)) {
                ++differ;
            } else if (std::isfinite(da)) {
                ++both;
                close += std::abs(da - db) <= 1e-3f * da;
            }
        }
    EXPECT_GT(both, a.width() * a.height() / 5);
    // Silhouette pixels may fall either way by float rounding; the surfaces agree.
    EXPECT_LE(differ, a.width() * a.height() / 200);
    EXPECT_GE(close, both * 99 / 100);
}

TEST(RenderRealModels, ColladaInteriorWallsInMetres) {
    CAPRICCIO_REQUIRE_DATA("models/aws-small-house-interior");
    const auto dir = data_root / "models/aws-small-house-interior";
    const Model walls = load_model(
        dir / "aws_robomaker_residential_HouseWallB_01/meshes/aws_HouseWallB_01_visual.DAE");
    EXPECT_EQ(walls.triangles, 241u);
    // The file declares three materials; its one mesh uses one of them.
    EXPECT_EQ(walls.materials.size(), 1u);
    const glm::dvec3 extent = walls.bounds_max - walls.bounds_min;
    // 19 × 11.4 × 3 m (SOURCE.txt): centimetres and Z_UP converted.
    EXPECT_NEAR(std::max(extent.x, extent.y), 19, 0.1);
    EXPECT_NEAR(std::min(extent.x, extent.y), 11.4, 0.1);
    EXPECT_NEAR(extent.z, 3, 0.05);
    const Model sofa =
        load_model(dir / "aws_robomaker_residential_SofaB_01/meshes/aws_SofaB_01_visual.DAE");
    EXPECT_NEAR(sofa.bounds_max.z - sofa.bounds_min.z, 0.90, 0.02); // vertices in centimetres
    EXPECT_EQ(texture_warnings(sofa), 0u);                          // ../materials/textures/
    CAPRICCIO_REQUIRE_GL();
    render_framed(walls);
    render_framed(sofa);
}

TEST(RenderRealModels, DxfMeshes) {
    CAPRICCIO_REQUIRE_DATA("models/assimp-dxf-samples/wuson.dxf");
    const auto dir = data_root / "models/assimp-dxf-samples";
    const Model wuson = load_model(dir / "wuson.dxf");
    EXPECT_EQ(wuson.triangles, 3732u);
    EXPECT_EQ(wuson.materials.size(), 1u);
    const Model mixed = load_model(dir / "issue_2229.dxf");
    EXPECT_EQ(mixed.triangles, 1362u); // its lines and points have no surface
    EXPECT_EQ(mixed.materials.size(), 1u);
    CAPRICCIO_REQUIRE_GL();
    render_framed(wuson);
    render_framed(mixed);
}
