// Geometry of Blender's renders of a courtyard (../shared/data/blender): normals from the depth
// against Blender's Normal pass, and planes against the object ids; also after quantising the
// depth to 16 and to 8 bits between its near and far values, as RGB-D cameras and architectural
// renderers deliver it.
#include "capriccio/geometry/geometry.h"
#include "capriccio/io/load.h"
#include "quantised_depth.h"
#include "test_support.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include <glm/geometric.hpp>

using namespace capriccio;
using capriccio::test::quantised;

namespace {

struct NormalAgreement {
    std::size_t compared = 0, within = 0;
    double fraction() const { return compared ? double(within) / double(compared) : 0.0; }
};

NormalAgreement compare_normals(const EPix& e, const Geometry& g, double tol_deg) {
    NormalAgreement a;
    const double c = std::cos(tol_deg * M_PI / 180.0);
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            const glm::vec3 n = g.normal.at(x, y), ref = e.normal->at(x, y);
            if (n == glm::vec3(0.0f) || glm::dot(ref, ref) < 0.25f ||
                g.silhouette.at(x, y) >= kEdgeThreshold || g.crease.at(x, y) >= 77)
                continue;
            ++a.compared;
            a.within += glm::dot(glm::dvec3(n), glm::normalize(glm::dvec3(ref))) >= c;
        }
    return a;
}

/// Each face (object id and Blender normal) of at least `min_px` pixels has one plane id on
/// `share` of its pixels, and two faces of one object never share it; with `min_interior`, only
/// faces with that many pixels whose four neighbours are of the face are checked. Returns the
/// faces checked.
std::size_t expect_faces_are_planes(const EPix& e, const Geometry& g, std::size_t min_px,
                                    double share, std::size_t min_interior = 0) {
    using Face = std::tuple<std::uint32_t, int, int, int>;
    // Blender's pass averages the samples of a pixel: on an outline pixel the normal is a
    // blend of two faces or is shortened by the background, and belongs to no face.
    auto face_of = [&](int x, int y) -> std::optional<Face> {
        const std::uint32_t o = e.object->at(x, y);
        const glm::vec3 n = e.normal->at(x, y);
        if (o == 0 || !e.has_surface(x, y) || std::abs(glm::dot(n, n) - 1.0f) > 0.02f)
            return std::nullopt;
        return Face{o, int(std::lround(n.x * 20)), int(std::lround(n.y * 20)),
                    int(std::lround(n.z * 20))};
    };
    std::map<Face, std::map<std::uint32_t, std::size_t>> faces;
    std::map<Face, std::size_t> interior; // pixels whose four neighbours are of their face
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            const auto key = face_of(x, y);
            if (!key)
                continue;
            ++faces[*key][g.plane_id.at(x, y)];
            interior[*key] += x > 0 && y > 0 && x + 1 < e.width() && y + 1 < e.height() &&
                              face_of(x - 1, y) == key && face_of(x + 1, y) == key &&
                              face_of(x, y - 1) == key && face_of(x, y + 1) == key;
        }
    std::map<std::uint32_t, std::set<std::uint32_t>> planes_of_object;
    std::size_t checked = 0;
    for (const auto& [key, ids] : faces) {
        std::size_t total = 0;
        for (const auto& [id, n] : ids)
            total += n;
        if (total < min_px || interior[key] < min_interior)
            continue;
        const auto best = std::max_element(ids.begin(), ids.end(),
                                           [](auto& a, auto& b) { return a.second < b.second; });
        SCOPED_TRACE(e.objects.entry(std::get<0>(key)).name + " normal " +
                     std::to_string(std::get<1>(key)) + "," + std::to_string(std::get<2>(key)) +
                     "," + std::to_string(std::get<3>(key)));
        ++checked;
        EXPECT_NE(best->first, 0u);
        EXPECT_GE(double(best->second), share * double(total)) << best->second << " of " << total;
        EXPECT_TRUE(planes_of_object[std::get<0>(key)].insert(best->first).second)
            << "two faces of one object share plane " << best->first;
    }
    return checked;
}

/// Faces of 200 pixels or more that each view shows: the orthographic view looks straight at
/// the court's front, so it sees no side faces.
std::size_t visible_faces(const std::string& file) {
    return file == "court_ortho.exr" ? 9 : 14;
}

/// The faces of visible_faces that are wider than a pixel or two (100 interior pixels): the
/// perspective view's roof edge fascia (332 pixels, 52 interior) is not.
std::size_t visible_wide_faces(const std::string& file) {
    return file == "court_ortho.exr" ? 9 : 13;
}

/// The court file `file`, its depth quantised to `bits` bits (0: as Blender rendered it).
EPix court(const std::string& file, int bits = 0) {
    EPix e = load_epix(test::shared_data() / "blender" / file);
    return bits > 0 ? quantised(std::move(e), bits) : e;
}

/// The geometry from the depth alone: the files carry Blender's Normal pass, which Auto would
/// import.
Geometry from_depth(const EPix& e) {
    GeometryOptions o;
    o.normal_source = NormalSource::Depth;
    return derive_geometry(e, o);
}

class BlenderGeometry : public testing::TestWithParam<std::string> {};

} // namespace

TEST_P(BlenderGeometry, NormalsFromDepthAgreeWithTheNormalPass) {
    CAPRICCIO_REQUIRE_DATA("blender/" + GetParam());
    const EPix e = court(GetParam());
    const Geometry g = from_depth(e);
    const NormalAgreement a = compare_normals(e, g, 3.0);
    EXPECT_GT(a.compared, std::size_t(e.width()) * std::size_t(e.height()) / 4);
    EXPECT_GE(a.fraction(), 0.95) << a.within << " of " << a.compared;
    // With the pass imported, the disagreement is reported and small.
    const Geometry imported = derive_geometry(e);
    EXPECT_TRUE(imported.normal_check.imported);
    EXPECT_GT(imported.normal_check.compared, a.compared / 2);
    EXPECT_LT(imported.normal_check.percent(), 5.0);
}

TEST_P(BlenderGeometry, WallsStepsAndColumnFacesAreTheirOwnPlanes) {
    CAPRICCIO_REQUIRE_DATA("blender/" + GetParam());
    const EPix e = court(GetParam());
    EXPECT_EQ(expect_faces_are_planes(e, from_depth(e), 200, 0.9), visible_faces(GetParam()));
}

namespace {

/// Where quantised depth gives a plane, its pixels carry the plane's normal fitted to their
/// depth: within 3° of Blender's on `share` of them. Measured: 16-bit 100.0 % (perspective) and
/// 99.90 % (orthographic); 8-bit 99.3 % and 99.8 % (the columns are no longer planes).
void expect_plane_pixels_agree(const EPix& e, const Geometry& g, double share) {
    std::size_t compared = 0, within = 0, surface = 0;
    std::vector<std::size_t> count(g.planes.size(), 0);
    const double c = std::cos(3.0 * M_PI / 180.0);
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            const glm::vec3 ref = e.normal->at(x, y);
            surface += e.has_surface(x, y);
            if (g.plane_id.at(x, y) == 0 || std::abs(glm::dot(ref, ref) - 1.0f) > 0.02f)
                continue;
            ++compared;
            ++count[g.plane_id.at(x, y)];
            within += glm::dot(glm::dvec3(g.normal.at(x, y)), glm::dvec3(ref)) >= c;
            // The pixel lies on its plane, to within the quantisation.
            const GeometryPlane& p = g.planes[g.plane_id.at(x, y)];
            const glm::dvec3 w = e.camera.pixel_centre_world(x, y, e.depth.at(x, y));
            ASSERT_LE(std::abs(glm::dot(p.normal, w) - p.distance), g.options.depth_quantum)
                << x << "," << y;
        }
    EXPECT_GT(compared, surface * 3 / 4) << "the planes cover " << compared << " of " << surface;
    // Every plane of the table has kMinPlanePixels at least (outline pixels Blender blends are
    // not counted here).
    for (std::size_t i = 1; i < g.planes.size(); ++i) {
        EXPECT_GE(g.planes[i].pixels, kMinPlanePixels) << "plane " << i;
        EXPECT_LE(count[i], g.planes[i].pixels) << "plane " << i;
    }
    EXPECT_GE(double(within), share * double(compared)) << within << " of " << compared;
}

} // namespace

TEST_P(BlenderGeometry, QuantisedTo16BitsPlanesHaveTheirFittedNormal) {
    CAPRICCIO_REQUIRE_DATA("blender/" + GetParam());
    const EPix e = court(GetParam(), 16);
    expect_plane_pixels_agree(e, from_depth(e), 0.99);
}

TEST_P(BlenderGeometry, QuantisedTo8BitsPlanesHaveTheirFittedNormal) {
    CAPRICCIO_REQUIRE_DATA("blender/" + GetParam());
    const EPix e = court(GetParam(), 8);
    expect_plane_pixels_agree(e, from_depth(e), 0.95);
}

TEST_P(BlenderGeometry, QuantisedTo16BitsNormalsAgreeWithTheNormalPass) {
    CAPRICCIO_REQUIRE_DATA("blender/" + GetParam());
    const EPix e = court(GetParam(), 16);
    const Geometry g = from_depth(e);
    const NormalAgreement a = compare_normals(e, g, 3.0);
    EXPECT_GT(a.compared, std::size_t(e.width()) * std::size_t(e.height()) / 4);
    EXPECT_GE(a.fraction(), 0.95) << a.within << " of " << a.compared;
}

TEST_P(BlenderGeometry, QuantisedTo16BitsFacesAreTheirOwnPlanes) {
    CAPRICCIO_REQUIRE_DATA("blender/" + GetParam());
    const EPix e = court(GetParam(), 16);
    EXPECT_EQ(expect_faces_are_planes(e, from_depth(e), 200, 0.9), visible_faces(GetParam()));
}

// At the thresholds. From 8-bit depth the normals agree within 3° on 96.6 %
// (perspective) and 99.0 % (orthographic): 86.9 % and 88.5 % before the faces beside each other
// were found in one region, the round columns were fitted as cylinders and the planes took
// the orientation of larger parallel ones.
TEST_P(BlenderGeometry, QuantisedTo8BitsNormalsAgreeWithTheNormalPass) {
    CAPRICCIO_REQUIRE_DATA("blender/" + GetParam());
    const EPix e = court(GetParam(), 8);
    const Geometry g = from_depth(e);
    const NormalAgreement a = compare_normals(e, g, 3.0);
    EXPECT_GT(a.compared, std::size_t(e.width()) * std::size_t(e.height()) / 4);
    EXPECT_GE(a.fraction(), 0.95) << a.within << " of " << a.compared;
}

// From 8-bit depth a face one or two pixels wide has no plane of its own: across it, its
// depth is one level, and along it the pixels are a line (the roof's edge fascia: 117 of its
// 332 pixels on one plane). Every wider face is its own plane.
TEST_P(BlenderGeometry, QuantisedTo8BitsFacesAreTheirOwnPlanes) {
    CAPRICCIO_REQUIRE_DATA("blender/" + GetParam());
    const EPix e = court(GetParam(), 8);
    EXPECT_EQ(expect_faces_are_planes(e, from_depth(e), 200, 0.9, 100),
              visible_wide_faces(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(Court, BlenderGeometry,
                         testing::Values("court_persp.exr", "court_ortho.exr"),
                         [](const auto& param_info) {
                             return param_info.param == "court_persp.exr" ? "persp" : "ortho";
                         });
