// The sample scenes are exact: every pixel unprojects onto the primitive it shows, with that
// primitive's analytic normal, in every scene and both projections.
#include "capriccio/core/error.h"
#include "capriccio/samples/sample_scenes.h"
#include "samples/sample_scene.h"

#include <cmath>
#include <set>
#include <string>
#include <tuple>
#include <variant>

#include <glm/geometric.hpp>
#include <glm/vec4.hpp>
#include <gtest/gtest.h>

using namespace capriccio;
using samples::Box;
using samples::Cylinder;
using samples::GroundPlane;
using samples::Shape;
using samples::Sphere;

namespace {

constexpr int kWidth = 160;
constexpr int kHeight = 100;

SampleOptions small(bool orthographic, std::uint32_t seed = 1) {
    SampleOptions o;
    o.width = kWidth;
    o.height = kHeight;
    o.orthographic = orthographic;
    o.seed = seed;
    return o;
}

/// Whether `p` lies within `tol` of the surface of `shape` with outward normal `n` there.
/// Checked independently of the renderer's intersection code.
bool on_surface(const Shape& shape, glm::dvec3 p, glm::dvec3 n, double tol) {
    auto same = [](glm::dvec3 a, glm::dvec3 b) { return glm::length(a - b) < 1e-4; };
    auto within = [tol](double v, double lo, double hi) { return v >= lo - tol && v <= hi + tol; };
    if (const auto* g = std::get_if<GroundPlane>(&shape))
        return std::abs(p.z - g->z) <= tol && within(p.x, g->min.x, g->max.x) &&
               within(p.y, g->min.y, g->max.y) && same(n, {0, 0, 1});
    if (const auto* s = std::get_if<Sphere>(&shape))
        return std::abs(glm::length(p - s->centre) - s->radius) <= tol &&
               same(n, glm::normalize(p - s->centre));
    if (const auto* c = std::get_if<Cylinder>(&shape)) {
        const glm::dvec2 r = glm::dvec2(p) - c->centre;
        const bool side = std::abs(glm::length(r) - c->radius) <= tol &&
                          within(p.z, c->z_min, c->z_max) && same(n, {glm::normalize(r), 0.0});
        const bool top = std::abs(p.z - c->z_max) <= tol && glm::length(r) <= c->radius + tol &&
                         same(n, {0, 0, 1});
        const bool bottom = std::abs(p.z - c->z_min) <= tol && glm::length(r) <= c->radius + tol &&
                            same(n, {0, 0, -1});
        return side || top || bottom;
    }
    const auto& b = std::get<Box>(shape);
    for (int a = 0; a < 3; ++a) {
        const int u = (a + 1) % 3, v = (a + 2) % 3;
        if (!within(p[u], b.min[u], b.max[u]) || !within(p[v], b.min[v], b.max[v]))
            continue;
        for (int side = 0; side < 2; ++side) {
            glm::dvec3 face_normal(0.0);
            face_normal[a] = side == 0 ? -1.0 : 1.0;
            const double plane = side == 0 ? b.min[a] : b.max[a];
            if (std::abs(p[a] - plane) <= tol && same(n, face_normal))
                return true;
        }
    }
    return false;
}

class SampleScene : public testing::TestWithParam<std::tuple<std::string, bool>> {
protected:
    const std::string& name() const { return std::get<0>(GetParam()); }
    bool orthographic() const { return std::get<1>(GetParam()); }
    EPix render() const { return render_sample_scene(name(), small(orthographic())); }
};

} // namespace

TEST(SampleScenes, NamesAreStableAndUnique) {
    const std::vector<std::string> names = sample_scene_names();
    EXPECT_EQ(names, (std::vector<std::string>{"boxes", "city", "city_aerial", "courtyard"}));
}

// The walkthrough's view: from above the roofs, so that roofs (facing up, above the street)
// and a band of sky are in the picture, as in the seed paper's London.
TEST(SampleScenes, AerialCitySeesRoofsAndSky) {
    const EPix e = render_sample_scene("city_aerial", {.width = 240, .height = 150});
    const std::uint32_t roof = e.materials.find("Roof");
    ASSERT_NE(roof, 0u);
    std::size_t roofs = 0, sky = 0;
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            roofs += e.material.at(x, y) == roof;
            sky += !std::isfinite(e.depth.at(x, y));
        }
    const double pixels = double(e.width()) * e.height();
    EXPECT_GT(double(roofs) / pixels, 0.05);
    EXPECT_GT(double(sky) / pixels, 0.08);
    EXPECT_GT(e.camera.eye().z, 60.0); // above every block but the towers
}

TEST(SampleScenes, UnknownNameThrowsAndListsTheKnownNames) {
    try {
        render_sample_scene("atlantis", small(false));
        FAIL() << "expected ParameterError";
    } catch (const ParameterError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("atlantis"), std::string::npos);
        for (const std::string& n : sample_scene_names())
            EXPECT_NE(message.find(n), std::string::npos) << message;
    }
}

TEST(SampleScenes, NonPositiveSizeThrows) {
    SampleOptions o = small(false);
    o.width = 0;
    EXPECT_THROW(render_sample_scene("boxes", o), ParameterError);
}

TEST_P(SampleScene, ValidatesWithSkyAndGround) {
    const EPix e = render();
    EXPECT_NO_THROW(e.validate("test"));
    EXPECT_EQ(e.width(), kWidth);
    EXPECT_EQ(e.height(), kHeight);
    EXPECT_EQ(e.camera.kind(),
              orthographic() ? ProjectionKind::Orthographic : ProjectionKind::Perspective);
    EXPECT_EQ(e.units, (SceneUnits{1.0, 'Z'}));
    EXPECT_EQ(e.source.rfind("capriccio sample " + name() + " 160x100 " +
                                 (orthographic() ? "orthographic" : "perspective"),
                             0),
              0u)
        << e.source;
    ASSERT_TRUE(e.object && e.normal);
    const std::uint32_t ground = e.objects.find("Ground");
    ASSERT_NE(ground, 0u);
    int sky = 0, on_ground = 0;
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            const bool is_sky = !e.has_surface(x, y);
            // Sky has no material, object or normal; everything else has all three.
            EXPECT_EQ(is_sky, e.material.at(x, y) == 0);
            EXPECT_EQ(is_sky, e.object->at(x, y) == 0);
            EXPECT_EQ(is_sky, e.normal->at(x, y) == glm::vec3(0.0f));
            sky += is_sky;
            on_ground += e.object->at(x, y) == ground;
        }
    EXPECT_GT(sky, 0);
    EXPECT_GT(on_ground, 0);
}

TEST_P(SampleScene, TablesAreDenseAndNamed) {
    const EPix e = render();
    ASSERT_FALSE(e.materials.empty());
    std::set<std::string> names;
    for (const IdEntry& m : e.materials.entries()) {
        EXPECT_FALSE(m.name.empty());
        EXPECT_TRUE(m.display_colour.has_value()) << m.name;
        names.insert(m.name);
    }
    EXPECT_EQ(names.size(), e.materials.size()) << "material names repeat";
    std::set<std::string> objects;
    for (const IdEntry& o : e.objects.entries())
        objects.insert(o.name);
    EXPECT_EQ(objects.size(), e.objects.size()) << "object names repeat";
}

TEST_P(SampleScene, ColourIsOpaqueFiniteAndNonNegative) {
    const EPix e = render();
    for (const Rgba& c : e.colour.pixels()) {
        ASSERT_EQ(c.a, 1.0f);
        ASSERT_TRUE(std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b));
        ASSERT_TRUE(c.r >= 0 && c.g >= 0 && c.b >= 0);
    }
}

TEST_P(SampleScene, GroundPixelsUnprojectOntoZeroPlane) {
    const EPix e = render();
    const std::uint32_t ground = e.objects.find("Ground");
    std::set<std::string> ground_materials;
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            if (e.object->at(x, y) != ground)
                continue;
            const double depth = e.depth.at(x, y);
            const glm::dvec3 p = e.camera.pixel_centre_world(x, y, depth);
            ASSERT_LE(std::abs(p.z), 1e-5 * depth) << "pixel " << x << "," << y;
            ground_materials.insert(e.materials.name_or_placeholder(e.material.at(x, y)));
        }
    for (const std::string& m : ground_materials)
        EXPECT_TRUE(m == "Ground" || m == "Street" || m == "Paving") << m;
}

// Depth is the planar camera z: read as the ray parameter instead, perspective pixels would
// land off their surfaces away from the image centre.
TEST_P(SampleScene, EveryPixelUnprojectsOntoItsPrimitive) {
    const EPix e = render();
    const samples::Scene scene = samples::build_sample_scene(name(), small(orthographic()));
    ASSERT_EQ(scene.primitives.size(), e.objects.size());
    std::set<std::size_t> kinds_seen;
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            const std::uint32_t object = e.object->at(x, y);
            if (object == 0)
                continue;
            const Shape& shape = scene.primitives[object - 1].shape;
            const double depth = e.depth.at(x, y);
            const glm::dvec3 p = e.camera.pixel_centre_world(x, y, depth);
            const glm::dvec3 n(e.normal->at(x, y));
            ASSERT_TRUE(on_surface(shape, p, n, 1e-5 * depth))
                << "pixel " << x << "," << y << " (" << e.objects.name_or_placeholder(object)
                << ") at depth " << depth << " is off its surface or has the wrong normal";
            kinds_seen.insert(shape.index());
        }
    if (name() == "boxes") { // the scene that shows every kind of primitive
        EXPECT_EQ(kinds_seen.size(), std::variant_size_v<Shape>);
    }
}

// The acceleration structure only culls: testing every primitive finds the same surfaces.
TEST_P(SampleScene, NearestHitsMatchBruteForce) {
    const EPix e = render();
    const samples::Scene scene = samples::build_sample_scene(name(), small(orthographic()));
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            const glm::dvec2 pixel{x + 0.5, y + 0.5};
            const samples::Ray ray{e.camera.ray_origin(pixel), e.camera.ray_direction(pixel)};
            samples::Hit hit;
            std::uint32_t object = 0;
            for (std::size_t i = 0; i < scene.primitives.size(); ++i)
                if (samples::intersect(scene.primitives[i].shape, ray, 0.0, hit))
                    object = std::uint32_t(i + 1);
            ASSERT_EQ(e.object->at(x, y), object) << "pixel " << x << "," << y;
            if (object != 0) {
                const float depth =
                    float((e.camera.world_to_camera() * glm::dvec4(hit.point, 1.0)).z);
                ASSERT_EQ(e.depth.at(x, y), depth) << "pixel " << x << "," << y;
            }
        }
}

TEST_P(SampleScene, NormalsAreUnitAndFaceTheCamera) {
    const EPix e = render();
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            if (!e.has_surface(x, y))
                continue;
            const glm::dvec3 n(e.normal->at(x, y));
            ASSERT_NEAR(glm::length(n), 1.0, 1e-6);
            ASSERT_LT(glm::dot(n, e.camera.ray_direction({x + 0.5, y + 0.5})), 0.0)
                << "pixel " << x << "," << y;
        }
}

TEST_P(SampleScene, SameOptionsGiveIdenticalImagesOnAnyThreadCount) {
    SampleOptions one = small(orthographic()), three = small(orthographic());
    one.threads = 1;
    three.threads = 3;
    EXPECT_TRUE(render_sample_scene(name(), one) == render_sample_scene(name(), three));
    EXPECT_TRUE(render() == render());
}

namespace {

std::string case_name(const testing::TestParamInfo<SampleScene::ParamType>& param_info) {
    const auto& [scene, ortho] = param_info.param;
    return scene + (ortho ? "Orthographic" : "Perspective");
}

} // namespace

INSTANTIATE_TEST_SUITE_P(AllScenes, SampleScene,
                         testing::Combine(testing::ValuesIn(sample_scene_names()), testing::Bool()),
                         case_name);

TEST(SampleCity, SeedChangesTheCity) {
    const EPix a = render_sample_scene("city", small(false, 1));
    const EPix b = render_sample_scene("city", small(false, 2));
    EXPECT_FALSE(a.depth == b.depth);
    EXPECT_EQ(a.camera, b.camera);
}

TEST(SampleCity, LooksDownAStreetPastATallForegroundBuilding) {
    const EPix e = render_sample_scene("city", small(false));
    int blocks = 0;
    for (const IdEntry& o : e.objects.entries())
        blocks += o.name.rfind("Block ", 0) == 0;
    EXPECT_GE(blocks, 60);
    // The street runs away from the viewer: the bottom centre and the vanishing point are street
    // or beyond, and the foreground tower fills the top right.
    EXPECT_EQ(e.materials.name_or_placeholder(e.material.at(kWidth / 2, kHeight - 1)), "Street");
    EXPECT_EQ(e.objects.name_or_placeholder(e.object->at(kWidth - 1, 0)), "Tower");
    double far = 0;
    for (int y = 0; y < kHeight; ++y)
        if (e.has_surface(kWidth / 2, y))
            far = std::max(far, double(e.depth.at(kWidth / 2, y)));
    EXPECT_GT(far, 300.0) << "the view down the avenue should reach far";
}
