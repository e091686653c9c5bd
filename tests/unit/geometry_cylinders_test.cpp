// Round columns of quantised depth take their cylinder's normals (fit_cylinders.cpp), square
// posts keep their planes, and hostile depth on the quantised path gives finite buffers.
#include "capriccio/geometry/geometry.h"
#include "capriccio/samples/sample_scenes.h"
#include "quantised_depth.h"

#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace capriccio;

namespace {

/// An orthographic view of a wall 22 units away with, 20 units away, a round column (radius
/// 0.4, at x = 1.2) and a square post turned 45° (its two faces 90° apart, at x = −1.2), both
/// 3 units tall; with each pixel's true normal (zero on the wall, which is not judged).
struct ColumnAndPost {
    static constexpr double kRadius = 0.4, kPostHalfDiagonal = 0.566;
    EPix epix;
    std::vector<glm::dvec3> truth;
    std::vector<int> kind; ///< 0 wall, 1 column, 2 post

    explicit ColumnAndPost(int bits)
        : epix(Camera::look_at_ortho({0, -20, 1.5}, {0, 0, 1.5}, {0, 0, 1}, 6.0, 320, 200)) {
        const int w = epix.width(), h = epix.height();
        truth.assign(std::size_t(w * h), glm::dvec3(0.0));
        kind.assign(std::size_t(w * h), 0);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const glm::dvec3 p = epix.camera.pixel_centre_world(x, y, 20.0); // world y = 0
                const std::size_t i = std::size_t(y * w + x);
                double depth = 22.0;
                const bool tall = p.z >= 0.0 && p.z <= 3.0;
                const double dc = p.x - 1.2, dp = p.x + 1.2;
                if (tall && std::abs(dc) < kRadius) {
                    const double front = -std::sqrt(kRadius * kRadius - dc * dc);
                    depth = 20.0 + front;
                    truth[i] = glm::normalize(glm::dvec3(dc, front, 0.0));
                    kind[i] = 1;
                } else if (tall && std::abs(dp) < kPostHalfDiagonal) {
                    depth = 20.0 - kPostHalfDiagonal + std::abs(dp);
                    truth[i] = glm::normalize(glm::dvec3(dp < 0 ? -1.0 : 1.0, -1.0, 0.0));
                    kind[i] = 2;
                }
                epix.depth.at(x, y) = float(depth);
                epix.material.at(x, y) = 1;
            }
        epix = test::quantised(std::move(epix), bits);
    }
};

Geometry from_depth(const EPix& e) {
    GeometryOptions o;
    o.normal_source = NormalSource::Depth;
    return derive_geometry(e, o);
}

struct Judged {
    std::size_t pixels = 0, within = 0, in_plane = 0;
};

/// The pixels of `kind` away from outlines (no silhouette, two pixels from another kind):
/// how many, how many within 3° of their true normal, and how many on a plane.
Judged judge(const ColumnAndPost& s, const Geometry& g, int kind) {
    Judged j;
    const int w = s.epix.width(), h = s.epix.height();
    const double c = std::cos(3.0 * M_PI / 180.0);
    for (int y = 2; y + 2 < h; ++y)
        for (int x = 2; x + 2 < w; ++x) {
            bool inner = g.silhouette.at(x, y) < kEdgeThreshold;
            for (int d = -2; d <= 2; ++d)
                inner = inner && s.kind[std::size_t(y * w + x + d)] == kind &&
                        s.kind[std::size_t((y + d) * w + x)] == kind;
            if (!inner)
                continue;
            ++j.pixels;
            j.within +=
                glm::dot(glm::dvec3(g.normal.at(x, y)), s.truth[std::size_t(y * w + x)]) >= c;
            j.in_plane += g.plane_id.at(x, y) != 0;
        }
    return j;
}

} // namespace

// Measured: the column's inner pixels within 3° on 100 % from 7-bit and from 5-bit depth, none
// on a plane (23.7 % and 15.8 %, nearly all on facets, without the cylinders); the post's on
// 100 % and 98.0 %, all on its two planes.
TEST(GeometryCylinders, ARoundColumnTakesItsCylinderAndASquarePostKeepsItsPlanes) {
    for (const int bits : {7, 5}) {
        SCOPED_TRACE(std::to_string(bits) + " bits");
        const ColumnAndPost scene(bits);
        const Geometry g = from_depth(scene.epix);
        ASSERT_GT(g.options.smoothing_radius, 0); // the depth is found to be quantised
        const Judged column = judge(scene, g, 1), post = judge(scene, g, 2);
        ASSERT_GT(column.pixels, 500u);
        ASSERT_GT(post.pixels, 500u);
        EXPECT_GE(double(column.within), 0.95 * double(column.pixels))
            << column.within << " of " << column.pixels;
        EXPECT_LE(double(column.in_plane), 0.02 * double(column.pixels));
        EXPECT_GE(double(post.within), 0.95 * double(post.pixels))
            << post.within << " of " << post.pixels;
        EXPECT_GE(double(post.in_plane), 0.98 * double(post.pixels));
    }
}

// A round column of quantised depth is found as a few planar facets side by side, each off the
// column's normals by up to half its angle; fit_cylinders fits the cylinder it lies on (here
// from the strip it makes in front of farther surfaces). Measured on the side of the boxes'
// cylinder from 12-bit orthographic depth: 99.9 % of its pixels within 3° and 0.1 % on a
// plane, against 61.7 % and 38 % with the facets' normals.
TEST(GeometryCylinders, TheBoxesCylinderFromQuantisedDepthTakesItsNormals) {
    const EPix e = test::quantised(
        render_sample_scene("boxes", {.width = 640, .height = 400, .orthographic = true}), 12);
    const Geometry g = from_depth(e);
    ASSERT_GT(g.options.smoothing_radius, 0); // the depth is found to be quantised
    const std::uint32_t cylinder = e.objects.find("Cylinder");
    const double c = std::cos(3.0 * M_PI / 180.0);
    std::size_t side = 0, within = 0, in_plane = 0;
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            const glm::dvec3 n(e.normal->at(x, y));
            // The curved side, away from its outline.
            if (e.object->at(x, y) != cylinder || std::abs(n.z) > 0.5 ||
                g.silhouette.at(x, y) >= kEdgeThreshold)
                continue;
            ++side;
            within += glm::dot(glm::dvec3(g.normal.at(x, y)), n) >= c;
            in_plane += g.plane_id.at(x, y) != 0;
        }
    ASSERT_GT(side, 2000u);
    EXPECT_GE(double(within), 0.95 * double(side)) << within << " of " << side;
    EXPECT_LE(double(in_plane), 0.02 * double(side)) << in_plane << " of " << side;
}

// The quantised path (plane extraction, cylinders) on depth near the float range's ends, NaN,
// infinity and negative orthographic depth: finite normals and curvature, and every pixel's
// plane in the table.
TEST(GeometryCylinders, HostileQuantisedDepthGivesFiniteBuffers) {
    for (const bool ortho : {false, true}) {
        SCOPED_TRACE(ortho ? "ortho" : "persp");
        ColumnAndPost scene(6);
        EPix& e = scene.epix;
        for (int y = 30; y < 90; ++y)
            for (int x = 20; x < 300; ++x) {
                const int k = (x + 3 * y) % 7;
                float& d = e.depth.at(x, y);
                d = k == 0   ? 1e-38f
                    : k == 1 ? 3e38f
                    : k == 2 ? std::numeric_limits<float>::quiet_NaN()
                    : k == 3 ? std::numeric_limits<float>::infinity()
                    : k == 4 ? (ortho ? -d : d)
                             : d;
            }
        if (!ortho) { // the same depth seen by a pinhole camera
            EPix persp(Camera::look_at({0, -20, 1.5}, {0, 0, 1.5}, {0, 0, 1}, 30.0, 320, 200));
            persp.depth = e.depth;
            persp.material = e.material;
            e = std::move(persp);
        }
        GeometryOptions o;
        o.normal_source = NormalSource::Depth;
        o.depth_quantum = 0.05; // the quantised path, whatever the estimate would say
        const Geometry g = derive_geometry(e, o);
        for (const glm::vec3& n : g.normal.pixels())
            ASSERT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z));
        for (const float c : g.curvature.pixels())
            ASSERT_TRUE(std::isfinite(c));
        for (const std::uint32_t id : g.plane_id.pixels())
            ASSERT_LT(id, g.planes.size());
    }
}
