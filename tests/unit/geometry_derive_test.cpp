// Geometry derived from the analytic sample scenes against their exact normals and object ids:
// one plane id per visible face, normals within 0.5°, a sphere's curvature, silhouettes where the
// depth jumps and no crease on a flat face.
#include "capriccio/geometry/geometry.h"
#include "capriccio/samples/sample_scenes.h"
#include "quantised_depth.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <tuple>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace capriccio;

namespace {

EPix render(const std::string& name, bool ortho, int w = 480, int h = 300) {
    SampleOptions o;
    o.width = w;
    o.height = h;
    o.orthographic = ortho;
    return render_sample_scene(name, o);
}

/// The geometry from the depth alone: the samples carry an exact normal pass, which Auto would
/// import, and the tests judge what the z-buffer gives.
Geometry from_depth(const EPix& e) {
    GeometryOptions o;
    o.normal_source = NormalSource::Depth;
    return derive_geometry(e, o);
}

double angle_deg(glm::dvec3 a, glm::dvec3 b) {
    return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)) *
           180.0 / M_PI;
}

/// The exact face of a pixel: object id × 8 + axis of its normal, for axis-aligned normals of
/// planar objects; −1 for curved surfaces and the sky.
long face_of(const EPix& e, int x, int y) {
    const std::uint32_t o = e.object->at(x, y);
    if (o == 0)
        return -1;
    const glm::vec3 n = e.normal->at(x, y);
    const std::string& name = e.objects.entry(o).name;
    const bool curved_object =
        name.find("Sphere") != std::string::npos || name.find("Finial") != std::string::npos ||
        name.find("Cylinder") != std::string::npos || name.find("Column") != std::string::npos ||
        name.find("Dome") != std::string::npos;
    for (int a = 0; a < 3; ++a)
        if (std::abs(n[a]) > 0.99999f) {
            if (curved_object && !(a == 2 && n[a] > 0))
                return -1; // only the flat top of a cylinder is planar
            return long(o) * 8 + a * 2 + (n[a] > 0);
        }
    return -1;
}

/// Whether the surface at (x, y) faces the camera at more than a grazing angle (< 80°): at
/// grazing angles a face a pixel or two wide is, in the image, a depth discontinuity.
bool facing(const EPix& e, int x, int y) {
    const glm::dvec3 to_eye = -e.camera.ray_direction({x + 0.5, y + 0.5});
    return glm::dot(glm::dvec3(e.normal->at(x, y)), to_eye) > std::cos(80.0 * M_PI / 180.0);
}

/// True when every pixel within `r` of (x, y) is inside the image and satisfies `same`.
template <class F>
bool window_all(const EPix& e, int x, int y, int r, F same) {
    for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
            const int qx = x + dx, qy = y + dy;
            if (!e.depth.contains(qx, qy) || !same(qx, qy))
                return false;
        }
    return true;
}

class GeometryOnSample : public testing::TestWithParam<std::tuple<std::string, bool>> {
protected:
    void SetUp() override {
        e = render(std::get<0>(GetParam()), std::get<1>(GetParam()));
        g = from_depth(e);
    }
    EPix e;
    Geometry g;
};

} // namespace

TEST_P(GeometryOnSample, NormalsWithinHalfADegreeAwayFromEdges) {
    std::size_t checked = 0;
    double worst = 0;
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            const std::uint32_t o = e.object->at(x, y);
            const glm::vec3 n = e.normal->at(x, y);
            if (o == 0)
                continue;
            // Away from edges: the 5×5 window is one object with normals within 3° (a face, or
            // a smooth patch of a curved one).
            if (!window_all(e, x, y, 2, [&](int qx, int qy) {
                    return e.object->at(qx, qy) == o &&
                           glm::dot(e.normal->at(qx, qy), n) > std::cos(3.0 * M_PI / 180.0);
                }))
                continue;
            ++checked;
            const double a = angle_deg(g.normal.at(x, y), n);
            worst = std::max(worst, a);
            ASSERT_LT(a, 0.5) << "pixel " << x << "," << y;
        }
    EXPECT_GT(checked, std::size_t(e.width()) * std::size_t(e.height()) / 8);
    RecordProperty("worst_deg", std::to_string(worst));
}

TEST_P(GeometryOnSample, SkyIsItsOwnClass) {
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            if (e.has_surface(x, y))
                continue;
            ASSERT_EQ(g.plane_id.at(x, y), 0u);
            ASSERT_EQ(g.orientation_at(x, y), 0u);
            ASSERT_EQ(g.normal.at(x, y), glm::vec3(0.0f));
            ASSERT_EQ(g.silhouette.at(x, y), 0);
        }
    EXPECT_EQ(g.planes.size() > 1, true);
    EXPECT_EQ(g.planes[0].pixels, 0u);
}

TEST_P(GeometryOnSample, SilhouettesExactlyWhereTheDepthJumps) {
    const Camera& cam = e.camera;
    const auto& k = cam.intrinsics();
    auto footprint = [&](float z) {
        return cam.kind() == ProjectionKind::Perspective ? double(z) / k.fx : 1.0 / k.fx;
    };
    std::size_t jumps = 0;
    for (int y = 0; y + 1 < e.height(); ++y)
        for (int x = 0; x + 1 < e.width(); ++x)
            for (auto [qx, qy] : {std::pair{x + 1, y}, std::pair{x, y + 1}}) {
                const bool p_hit = e.has_surface(x, y), q_hit = e.has_surface(qx, qy);
                if (!p_hit && !q_hit)
                    continue;
                bool jump = p_hit != q_hit;
                if (p_hit && q_hit) {
                    const double gap =
                        glm::length(cam.pixel_centre_world(x, y, e.depth.at(x, y)) -
                                    cam.pixel_centre_world(qx, qy, e.depth.at(qx, qy)));
                    // A jump: the two points are far apart for neighbours, on different objects.
                    jump = e.object->at(x, y) != e.object->at(qx, qy) &&
                           gap > 60.0 * footprint(std::min(e.depth.at(x, y), e.depth.at(qx, qy)));
                }
                if (!jump)
                    continue;
                ++jumps;
                if (p_hit) {
                    ASSERT_GE(g.silhouette.at(x, y), kEdgeThreshold) << x << "," << y;
                }
                if (q_hit) {
                    ASSERT_GE(g.silhouette.at(qx, qy), kEdgeThreshold) << qx << "," << qy;
                }
            }
    EXPECT_GT(jumps, 100u);
    // Inside one object (a 3×3 window of it) there is no silhouette: boxes, spheres and
    // cylinders do not occlude themselves, and the ground reaching the horizon is no edge.
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            const std::uint32_t o = e.object->at(x, y);
            if (o != 0 && window_all(e, x, y, 1, [&](int qx, int qy) {
                    return e.object->at(qx, qy) == o && facing(e, qx, qy);
                })) {
                ASSERT_LT(g.silhouette.at(x, y), kEdgeThreshold)
                    << x << "," << y << " depth " << e.depth.at(x, y) << " "
                    << e.objects.entry(o).name;
            }
        }
}

TEST_P(GeometryOnSample, NoCreaseOnAFlatFaceAndCreasesAtBoxEdges) {
    std::size_t corners = 0, found = 0, drawn = 0;
    for (int y = 1; y + 1 < e.height(); ++y)
        for (int x = 1; x + 1 < e.width(); ++x) {
            const long f = face_of(e, x, y);
            if (f < 0)
                continue;
            // Away from the face's outline: a pixel on the outline lies on both faces, so its
            // depth cannot tell which normal the normal pass gives it, and its neighbours'
            // creases may see it either way.
            if (window_all(e, x, y, 2, [&](int qx, int qy) { return face_of(e, qx, qy) == f; })) {
                ASSERT_EQ(g.crease.at(x, y), 0) << x << "," << y;
                // Float depth's rounding leaves the differences a trace of curvature: a radius
                // of curvature above 100 scene units is flat.
                ASSERT_LT(std::abs(g.curvature.at(x, y)), 0.01f) << x << "," << y;
            }
            // A right neighbour on another face of the same box, at the same depth: a crease.
            const long r = face_of(e, x + 1, y);
            if (r >= 0 && r != f && r / 8 == f / 8 && facing(e, x, y) && facing(e, x + 1, y)) {
                ++corners;
                found +=
                    g.crease.at(x, y) >= kEdgeThreshold && g.crease.at(x + 1, y) >= kEdgeThreshold;
                // The line is drawn: one pixel of the pair at least (an outline pixel's depth
                // may give it the other face's normal, and then only its far side is a crease).
                drawn +=
                    g.crease.at(x, y) >= kEdgeThreshold || g.crease.at(x + 1, y) >= kEdgeThreshold;
            }
        }
    // The normals come from the depth: faces one or two pixels wide (the city's far blocks in
    // the orthographic view) have no difference that stays on the face.
    EXPECT_GE(found, corners * 90 / 100) << found << " of " << corners;
    EXPECT_GE(drawn, corners * 95 / 100) << drawn << " of " << corners;
}

TEST_P(GeometryOnSample, MaterialBoundaries) {
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x + 1 < e.width(); ++x)
            if (e.material.at(x, y) != e.material.at(x + 1, y)) {
                ASSERT_EQ(g.material_edge.at(x, y), 255);
                ASSERT_EQ(g.material_edge.at(x + 1, y), 255);
            }
}

TEST_P(GeometryOnSample, SameResultForAnyThreadCount) {
    GeometryOptions o;
    o.normal_source = NormalSource::Depth;
    o.threads = 1;
    const Geometry one = derive_geometry(e, o);
    o.threads = 5;
    Geometry five = derive_geometry(e, o);
    five.options.threads = 1;
    EXPECT_TRUE(one == five);
}

INSTANTIATE_TEST_SUITE_P(Scenes, GeometryOnSample,
                         testing::Combine(testing::Values("boxes", "city", "courtyard"),
                                          testing::Bool()),
                         [](const auto& param_info) {
                             return std::get<0>(param_info.param) +
                                    (std::get<1>(param_info.param) ? "_ortho" : "_persp");
                         });

namespace {

/// Checks that every face of a box is one plane id and the plane count is the face count.
void expect_one_plane_per_face(const EPix& e, const Geometry& g) {
    std::map<long, std::map<std::uint32_t, std::size_t>> ids_of_face;
    std::map<long, std::size_t> pixels_of_face;
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            const long f = face_of(e, x, y);
            if (f < 0)
                continue;
            ++pixels_of_face[f];
            // Judge each face on pixels away from its outline (those are shared by two faces).
            if (window_all(e, x, y, 1, [&](int qx, int qy) { return face_of(e, qx, qy) == f; }))
                ++ids_of_face[f][g.plane_id.at(x, y)];
        }
    std::set<std::uint32_t> used;
    for (const auto& [face, ids] : ids_of_face) {
        std::size_t total = 0;
        for (const auto& [id, n] : ids)
            total += n;
        const auto best = std::max_element(ids.begin(), ids.end(),
                                           [](auto& a, auto& b) { return a.second < b.second; });
        SCOPED_TRACE("face " + e.objects.entry(std::uint32_t(face / 8)).name + " axis " +
                     std::to_string(face % 8));
        EXPECT_NE(best->first, 0u);
        EXPECT_EQ(best->second, total);
        EXPECT_TRUE(used.insert(best->first).second) << "two faces share plane " << best->first;
    }
    EXPECT_EQ(g.planes.size() - 1, ids_of_face.size());
    // Every pixel of a plane lies on it.
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x)
            if (const std::uint32_t id = g.plane_id.at(x, y); id != 0) {
                const glm::dvec3 p = e.camera.pixel_centre_world(x, y, e.depth.at(x, y));
                ASSERT_NEAR(glm::dot(g.planes[id].normal, p), g.planes[id].distance, 1e-3);
            }
}

} // namespace

TEST(GeometryBuffers, EveryByteIsWrittenWhateverTheRecycledMemoryHeld) {
    // The buffers take freed blocks as they are (Plane::for_overwrite): a geometry derived into
    // another image's freed buffers must equal one derived before them, byte for byte. At
    // 1536 × 1400 even the byte planes are blocks of 2 MiB, which are recycled; in perspective
    // from the depth, and orthographic with the imported normals (and their check).
    for (const bool ortho : {false, true}) {
        const EPix yard = render("courtyard", ortho, 1536, 1400);
        const EPix city = render("city", ortho, 1536, 1400);
        auto derive = [&](const EPix& e) {
            GeometryOptions o;
            o.normal_source = ortho ? NormalSource::Auto : NormalSource::Depth;
            return derive_geometry(e, o);
        };
        const Geometry first = derive(yard);
        EXPECT_EQ(first.normal_check.imported, ortho);
        { const Geometry other = derive(city); }
        const Geometry again = derive(yard);
        EXPECT_TRUE(again == first) << (ortho ? "orthographic" : "perspective");
    }
}

TEST(GeometryPlanes, EachVisibleBoxFaceIsOnePlane) {
    for (bool ortho : {false, true}) {
        SCOPED_TRACE(ortho ? "ortho" : "persp");
        const EPix e = render("boxes", ortho);
        expect_one_plane_per_face(e, from_depth(e));
    }
}

TEST(GeometryPlanes, CurvedSurfacesHaveNoPlaneAndPlaneTableIsConsistent) {
    const EPix e = render("boxes", false);
    const Geometry g = from_depth(e);
    const std::uint32_t sphere = e.objects.find("Sphere");
    std::size_t sphere_px = 0, in_plane = 0;
    std::vector<std::size_t> count(g.planes.size(), 0);
    std::vector<Rect> bounds(g.planes.size());
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            const std::uint32_t id = g.plane_id.at(x, y);
            ++count[id];
            bounds[id] = bounds[id].united(Rect{x, y, x + 1, y + 1});
            if (e.object->at(x, y) == sphere) {
                ++sphere_px;
                in_plane += id != 0;
            }
        }
    EXPECT_GT(sphere_px, 1000u);
    EXPECT_EQ(in_plane, 0u);
    for (std::size_t i = 1; i < g.planes.size(); ++i) {
        EXPECT_EQ(g.planes[i].pixels, count[i]);
        EXPECT_EQ(g.planes[i].bounds, bounds[i]);
        EXPECT_NEAR(glm::length(g.planes[i].normal), 1.0, 1e-9);
        if (i > 1) {
            EXPECT_LE(g.planes[i].pixels, g.planes[i - 1].pixels);
        }
    }
}

TEST(GeometryPlanes, OrientationsGroupPlanesFacingTheSameWay) {
    const EPix e = render("city", false);
    const Geometry g = from_depth(e);
    ASSERT_GT(g.orientations.size(), 3u);
    for (std::size_t i = 1; i < g.planes.size(); ++i) {
        const auto& p = g.planes[i];
        ASSERT_NE(p.orientation, 0);
        EXPECT_LT(angle_deg(p.normal, g.orientations[p.orientation].normal),
                  kOrientationToleranceDeg + 1e-9);
    }
    // The city's many roofs and pavements face up: all one orientation.
    std::set<std::uint16_t> up;
    for (std::size_t i = 1; i < g.planes.size(); ++i)
        if (g.planes[i].normal.z > 0.9999)
            up.insert(g.planes[i].orientation);
    EXPECT_EQ(up.size(), 1u);
    for (std::size_t a = 1; a < g.orientations.size(); ++a)
        for (std::size_t b = a + 1; b < g.orientations.size(); ++b)
            EXPECT_GT(angle_deg(g.orientations[a].normal, g.orientations[b].normal),
                      kOrientationToleranceDeg);
}

TEST(GeometryCurvature, SphereWithinTenPercentOfOneOverR) {
    for (bool ortho : {false, true}) {
        SCOPED_TRACE(ortho ? "ortho" : "persp");
        const EPix e = render("boxes", ortho, 960, 600);
        const Geometry g = from_depth(e);
        const std::uint32_t sphere = e.objects.find("Sphere");
        const double r = 1.1;
        std::size_t n = 0, within = 0;
        for (int y = 0; y < e.height(); ++y)
            for (int x = 0; x < e.width(); ++x) {
                if (!window_all(e, x, y, 2,
                                [&](int qx, int qy) { return e.object->at(qx, qy) == sphere; }))
                    continue;
                ++n;
                within += std::abs(g.curvature.at(x, y) * r - 1.0) < 0.1;
            }
        ASSERT_GT(n, 500u);
        EXPECT_GE(double(within), 0.99 * double(n)) << within << " of " << n;
    }
}

namespace {

/// The share of the faces' pixels (away from their outlines, faces of 200 such pixels or more)
/// that lie in the plane holding most of their face, when no other face of its object has that
/// plane.
double face_coverage(const EPix& e, const Geometry& g) {
    std::map<long, std::map<std::uint32_t, std::size_t>> ids_of_face;
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            const long f = face_of(e, x, y);
            if (f >= 0 &&
                window_all(e, x, y, 1, [&](int qx, int qy) { return face_of(e, qx, qy) == f; }))
                ++ids_of_face[f][g.plane_id.at(x, y)];
        }
    struct Best {
        std::size_t pixels = 0, on_best = 0;
        std::uint32_t id = 0;
    };
    std::map<long, Best> best_of_face;
    std::map<std::pair<long, std::uint32_t>, int> faces_of_plane; // (object, plane)
    for (const auto& [face, ids] : ids_of_face) {
        Best b;
        for (const auto& [id, n] : ids) {
            b.pixels += n;
            if (id != 0 && n > b.on_best) {
                b.on_best = n;
                b.id = id;
            }
        }
        if (b.pixels >= 200) {
            best_of_face[face] = b;
            ++faces_of_plane[{face / 8, b.id}];
        }
    }
    std::size_t total = 0, covered = 0;
    for (const auto& [face, b] : best_of_face) {
        total += b.pixels;
        covered += faces_of_plane[{face / 8, b.id}] == 1 ? b.on_best : 0;
    }
    return total ? double(covered) / double(total) : 0.0;
}

} // namespace

// Coarsely quantised depth makes the smoothed normals so noisy that whole buildings join one
// region of them: each face is found in it by its own fit to the depth (extract_planes).
// Measured: orthographic 8-bit boxes 97.5 %, city 80.2 %, courtyard 91.5 % (its lintel's two
// faces share a plane), and perspective 10-bit city 96.3 %; before, when a region that did
// not lie on one plane gave none: 69 %, 33 %, 80 % and 68 % at most.
TEST(GeometryPlanes, FacesOfCoarselyQuantisedDepthFindTheirPlanes) {
    struct Case {
        const char* scene;
        bool ortho;
        int bits;
        double coverage;
    };
    for (const Case c : {Case{"boxes", true, 8, 0.95}, Case{"city", true, 8, 0.75},
                         Case{"courtyard", true, 8, 0.89}, Case{"city", false, 10, 0.92}}) {
        SCOPED_TRACE(std::string(c.scene) + (c.ortho ? " ortho " : " persp ") +
                     std::to_string(c.bits) + " bits");
        const EPix e = test::quantised(render(c.scene, c.ortho, 640, 400), c.bits);
        const Geometry g = from_depth(e);
        ASSERT_GT(g.options.smoothing_radius, 0); // the depth is found to be quantised
        EXPECT_GE(face_coverage(e, g), c.coverage);
    }
}
