// `capriccio render`'s depth is the analytic planar depth: a ground plane seen at an angle and a
// box face at a known distance, in perspective and orthographic, within 1e-4 relative.
#include "capriccio/render/model.h"
#include "capriccio/render/render_model.h"
#include "render_test_support.h"
#include "test_support.h"

#include <cmath>
#include <glm/geometric.hpp>

using namespace capriccio;
using namespace capriccio::render;

namespace {

/// A 100 m square at height 0 (OBJ is Y up: the file's y is the world's z).
const char* kPlaneObj = "o ground\nusemtl Ground\n"
                        "v -50 0 50\nv 50 0 50\nv 50 0 -50\nv -50 0 -50\nf 1 2 3 4\n";

/// A 2 m cube from world (−1, 10, −1) to (1, 12, 1): its front face is the plane y = 10.
/// In OBJ axes (x, z, −y): x −1..1, height −1..1, OBJ z −12..−10.
const char* kBoxObj = "o box\nusemtl Stone\n"
                      "v -1 -1 -10\nv 1 -1 -10\nv 1 1 -10\nv -1 1 -10\n"
                      "v -1 -1 -12\nv 1 -1 -12\nv 1 1 -12\nv -1 1 -12\n"
                      "f 1 2 3 4\nf 6 5 8 7\nf 5 1 4 8\nf 2 6 7 3\nf 4 3 7 8\nf 5 6 2 1\n";

Model model_from(const std::string& name, const std::string& obj, ModelOptions options = {}) {
    const auto dir = test::scratch_dir("render-depth-" + name);
    test::write_text(dir / (name + ".obj"), obj);
    return load_model(dir / (name + ".obj"), options);
}

EPix render_view(const Model& model, const Camera& camera) {
    RenderSettings s;
    s.camera = camera;
    s.colour_samples = 1;
    return render_model(model, s);
}

/// Checks every pixel against the ray's analytic hit on the plane z = 0 (|x|, |y| < 50).
void expect_plane_depth(const EPix& e, int& compared) {
    const Camera& cam = e.camera;
    compared = 0;
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            const glm::dvec2 px{x + 0.5, y + 0.5};
            const glm::dvec3 o = cam.ray_origin(px), d = cam.ray_direction(px);
            const double t = d.z < 0 ? -o.z / d.z : -1;
            const glm::dvec3 p = o + t * d;
            const float got = e.depth.at(x, y);
            if (t > 0 && std::abs(p.x) < 49 && std::abs(p.y) < 49) {
                const double want = (cam.world_to_camera() * glm::dvec4(p, 1.0)).z;
                ASSERT_NEAR(got, want, 1e-4 * want) << "pixel " << x << "," << y;
                ASSERT_NEAR(e.normal->at(x, y).z, 1.0f, 1e-5f);
                ++compared;
            } else if (t < 0 || std::abs(p.x) > 51 || std::abs(p.y) > 51) {
                ASSERT_TRUE(std::isinf(got)) << "pixel " << x << "," << y << " = " << got;
                ASSERT_EQ(e.material.at(x, y), 0u);
            }
        }
}

} // namespace

TEST(RenderDepth, PlaneInPerspectiveIsAnalytic) {
    CAPRICCIO_REQUIRE_GL();
    const Model model = model_from("plane", kPlaneObj);
    const EPix e =
        render_view(model, Camera::look_at({3, -30, 6}, {0, 0, 0}, {0, 0, 1}, 60, 160, 100));
    int compared = 0;
    expect_plane_depth(e, compared);
    EXPECT_GT(compared, 160 * 100 / 3); // the ground fills a good part of the picture
}

TEST(RenderDepth, PlaneInOrthographicIsAnalytic) {
    CAPRICCIO_REQUIRE_GL();
    const Model model = model_from("plane-ortho", kPlaneObj);
    const EPix e =
        render_view(model, Camera::look_at_ortho({10, -60, 40}, {0, 0, 0}, {0, 0, 1}, 80, 120, 90));
    int compared = 0;
    expect_plane_depth(e, compared);
    EXPECT_GT(compared, 120 * 90 / 3);
}

TEST(RenderDepth, BoxFaceAtKnownDistance) {
    CAPRICCIO_REQUIRE_GL();
    const Model model = model_from("box", kBoxObj);
    const Camera cam = Camera::look_at({0, 0, 0}, {0, 1, 0}, {0, 0, 1}, 40, 200, 200);
    const EPix e = render_view(model, cam);
    // The front face spans tan = 1/10 either side of the axis; stay 1.5 px inside its edges.
    const double fx = cam.intrinsics().fx, inner = 0.1 - 1.5 / fx, outer = 0.1 + 1.5 / fx;
    int inside = 0;
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            const double u = (x + 0.5 - cam.intrinsics().cx) / fx;
            const double v = (y + 0.5 - cam.intrinsics().cy) / fx;
            if (std::abs(u) < inner && std::abs(v) < inner) {
                ASSERT_NEAR(e.depth.at(x, y), 10.0, 1e-3) << x << "," << y;
                const glm::vec3 n = e.normal->at(x, y);
                ASSERT_NEAR(n.y, -1.0f, 1e-5f);
                ++inside;
            } else if (std::abs(u) > outer || std::abs(v) > outer) {
                ASSERT_TRUE(std::isinf(e.depth.at(x, y))) << x << "," << y;
            }
        }
    EXPECT_GT(inside, 50 * 50);
    EXPECT_EQ(e.camera.kind(), ProjectionKind::Perspective);
    EXPECT_EQ(e.camera.world_to_camera(), cam.world_to_camera());
}

TEST(RenderDepth, OrthographicBoxFaceAtKnownDistance) {
    CAPRICCIO_REQUIRE_GL();
    const Model model = model_from("box-ortho", kBoxObj);
    const EPix e =
        render_view(model, Camera::look_at_ortho({0, 0, 0}, {0, 1, 0}, {0, 0, 1}, 4, 100, 100));
    // 25 px per metre: the face covers pixels 25..74 in both directions.
    for (int y = 27; y < 73; ++y)
        for (int x = 27; x < 73; ++x)
            ASSERT_NEAR(e.depth.at(x, y), 10.0, 1e-3) << x << "," << y;
    EXPECT_TRUE(std::isinf(e.depth.at(10, 50)));
    EXPECT_TRUE(std::isinf(e.depth.at(50, 90)));
}

TEST(RenderDepth, UnitsScaleTheModel) {
    CAPRICCIO_REQUIRE_GL();
    // The same box in half-metre units stands at 5 m.
    const Model model = model_from("box-units", kBoxObj, {.metres_per_unit = 0.5});
    EXPECT_NEAR(model.bounds_min.y, 5.0, 1e-6);
    EXPECT_NEAR(model.bounds_max.z, 0.5, 1e-6);
    const EPix e = render_view(model, Camera::look_at({0, 0, 0}, {0, 1, 0}, {0, 0, 1}, 40, 64, 64));
    EXPECT_NEAR(e.depth.at(32, 32), 5.0, 5e-4);
    EXPECT_EQ(e.units.metres_per_unit, 1.0);
    EXPECT_EQ(e.units.up_axis, 'Z');
}

TEST(RenderModel, YUpFileBecomesZUp) {
    // No display needed: loading alone converts axes. The file's +Y (height) is the world's +Z.
    const Model model = model_from("axes", kBoxObj);
    EXPECT_NEAR(model.bounds_min.z, -1.0, 1e-6);
    EXPECT_NEAR(model.bounds_min.y, 10.0, 1e-6);
    EXPECT_NEAR(model.bounds_max.y, 12.0, 1e-6);
    // Told that the same file is Z up, the box lies along the file's z instead.
    const Model z_up = model_from("axes-z", kBoxObj, {.up_axis = 'Z'});
    EXPECT_NEAR(z_up.bounds_min.z, -12.0, 1e-6);
    EXPECT_NEAR(z_up.bounds_max.z, -10.0, 1e-6);
}
