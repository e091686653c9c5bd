// The camera projects and unprojects every pixel centre, in both projections.
#include "capriccio/core/camera.h"
#include "capriccio/core/error.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace capriccio;

namespace {

void expect_near(glm::dvec3 a, glm::dvec3 b, double tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

} // namespace

TEST(Camera, PerspectiveProjectUnprojectRoundTrip) {
    const Camera cam = Camera::look_at({3, -10, 2}, {0, 0, 1}, {0, 0, 1}, 40.0, 320, 200);
    for (int y = 0; y < 200; y += 13)
        for (int x = 0; x < 320; x += 17) {
            const glm::dvec3 w = cam.pixel_centre_world(x, y, 7.5);
            const glm::dvec3 p = cam.project(w);
            expect_near(p, {x + 0.5, y + 0.5, 7.5}, 1e-9);
        }
}

TEST(Camera, PerspectiveCentreLooksAtTarget) {
    const Camera cam = Camera::look_at({0, -10, 0}, {0, 0, 0}, {0, 0, 1}, 60.0, 100, 100);
    const double d = 10.0;
    expect_near(cam.world_point({50, 50}, d), {0, 0, 0}, 1e-12);
    // y down in pixels is −z in this world; the top edge at depth d is d·tan(30°) up.
    expect_near(cam.world_point({50, 0}, d), {0, 0, d * std::tan(M_PI / 6)}, 1e-9);
    EXPECT_NEAR(cam.fov_y_deg(), 60.0, 1e-9);
}

TEST(Camera, OrthographicRaysAreParallel) {
    const Camera cam = Camera::look_at_ortho({0, -50, 5}, {0, 0, 5}, {0, 0, 1}, 20.0, 200, 100);
    expect_near(cam.ray_direction({0.5, 0.5}), cam.ray_direction({199.5, 99.5}), 1e-12);
    expect_near(cam.world_point({200, 50}, 50), {10, 0, 5}, 1e-9);
    expect_near(cam.project({-10, 0, 0}), {0, 100, 50}, 1e-9);
}

TEST(Camera, NdcMatricesRoundTripBothKinds) {
    for (const Camera& cam :
         {Camera::look_at({1, 2, 3}, {4, 8, 1}, {0, 0, 1}, 35.0, 640, 400),
          Camera::look_at_ortho({1, 2, 3}, {4, 8, 1}, {0, 0, 1}, 12.0, 640, 400)}) {
        const Camera back =
            Camera::from_ndc_matrices(cam.world_to_camera(), cam.world_to_ndc(), 640, 400, "t");
        EXPECT_EQ(back.kind(), cam.kind());
        EXPECT_NEAR(back.intrinsics().fx, cam.intrinsics().fx, 1e-6);
        EXPECT_NEAR(back.intrinsics().cy, cam.intrinsics().cy, 1e-6);
        expect_near(back.pixel_centre_world(10, 20, 5), cam.pixel_centre_world(10, 20, 5), 1e-9);
    }
}

TEST(Camera, ScreenStyleAndMinusZNdcAreConverted) {
    const Camera cam = Camera::look_at({0, -10, 1}, {0, 0, 1}, {0, 0, 1}, 45.0, 200, 100);
    // Screen-style: x, y in [-1, 1] with y up.
    const glm::dmat4 to_screen(2, 0, 0, 0, 0, -2, 0, 0, 0, 0, 1, 0, -1, 1, 0, 1);
    const Camera s = Camera::from_ndc_matrices(cam.world_to_camera(),
                                               to_screen * cam.world_to_ndc(), 200, 100, "screen");
    expect_near(s.pixel_centre_world(3, 7, 4), cam.pixel_centre_world(3, 7, 4), 1e-9);
    // −Z forward camera space (Houdini): flip z in both matrices.
    const glm::dmat4 flip(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1);
    const Camera m = Camera::from_ndc_matrices(flip * cam.world_to_camera(), cam.world_to_ndc(),
                                               200, 100, "minus-z");
    expect_near(m.pixel_centre_world(3, 7, 4), cam.pixel_centre_world(3, 7, 4), 1e-9);
}

TEST(Camera, RejectsDegenerateInput) {
    EXPECT_THROW(Camera(glm::dmat4(0.0), ProjectionKind::Perspective, {}, 10, 10), ParameterError);
    EXPECT_THROW(Camera::look_at({0, 0, 0}, {0, 0, 1}, {0, 0, 1}, 40, 10, 10), ParameterError);
    const glm::dmat4 identity(1.0);
    EXPECT_THROW(Camera::from_ndc_matrices(identity, identity, 10, 10, "f.exr"), FormatError);
}
