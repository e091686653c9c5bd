// Blender's multilayer EXRs with their camera sidecars: unprojected depth lands on Blender's own
// Position pass, names match the sidecar, and a missing or contradicting sidecar is handled.
#include "capriccio/core/error.h"
#include "capriccio/io/load.h"
#include "io/exr_reader.h"
#include "test_support.h"

#include <fstream>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>
#include <set>

using namespace capriccio;

namespace {

/// Largest distance between our unprojection and Blender's Position pass, over surface pixels
/// fully covered by one object (Position is not anti-aliased, but Combined edges are).
double worst_position_error(const std::filesystem::path& exr_path, const EPix& e,
                            double& scene_size) {
    io::ExrReader exr(exr_path);
    auto p = exr.read_floats({*exr.find("ViewLayer.Position.X"), *exr.find("ViewLayer.Position.Y"),
                              *exr.find("ViewLayer.Position.Z")},
                             0.0f);
    double worst = 0;
    glm::dvec3 lo(INFINITY), hi(-INFINITY);
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x) {
            if (!e.has_surface(x, y))
                continue;
            const glm::dvec3 blender(p[0].at(x, y), p[1].at(x, y), p[2].at(x, y));
            lo = glm::min(lo, blender);
            hi = glm::max(hi, blender);
            worst = std::max(
                worst, glm::length(e.camera.pixel_centre_world(x, y, e.depth.at(x, y)) - blender));
        }
    scene_size = glm::length(hi - lo);
    return worst;
}

} // namespace

TEST(BlenderImport, UnprojectionMatchesBlendersPositionPass) {
    CAPRICCIO_REQUIRE_DATA("blender/court_persp.exr");
    for (const char* name : {"court_persp.exr", "court_ortho.exr"}) {
        const auto path = data_root / "blender" / name;
        const LoadResult r = load(path);
        EXPECT_EQ(r.report.format, "blender-multilayer");
        EXPECT_TRUE(r.report.has_camera);
        double scene_size = 0;
        const double worst = worst_position_error(path, r.epix, scene_size);
        EXPECT_GT(scene_size, 10.0);
        EXPECT_LT(worst, 1e-3 * scene_size) << name << ": worst " << worst;
    }
}

TEST(BlenderImport, ProjectionKindsAndCameraComeFromTheSidecar) {
    CAPRICCIO_REQUIRE_DATA("blender/court_persp.exr");
    const EPix persp = load_epix(data_root / "blender/court_persp.exr");
    const EPix ortho = load_epix(data_root / "blender/court_ortho.exr");
    EXPECT_EQ(persp.camera.kind(), ProjectionKind::Perspective);
    EXPECT_EQ(ortho.camera.kind(), ProjectionKind::Orthographic);
    // 24 mm lens on a 36 mm sensor across 640 px: fx = 640 · 24 / 36.
    EXPECT_NEAR(persp.camera.intrinsics().fx, 640.0 * 24.0 / 36.0, 1e-3);
    EXPECT_NEAR(persp.camera.eye().x, 8.0, 1e-5);
    EXPECT_NEAR(persp.camera.eye().y, -22.0, 1e-5);
    // ortho_scale 30 across 640 px.
    EXPECT_NEAR(ortho.camera.intrinsics().fx, 640.0 / 30.0, 1e-4);
    EXPECT_NEAR(persp.camera.near_clip(), 0.1, 1e-6);
}

TEST(BlenderImport, MaterialAndObjectNamesMatchTheSidecar) {
    CAPRICCIO_REQUIRE_DATA("blender/court_persp.camera.json");
    std::ifstream f(data_root / "blender/court_persp.camera.json");
    const auto sidecar = nlohmann::json::parse(f);
    const LoadResult r = load(data_root / "blender/court_persp.exr");
    const EPix& e = r.epix;
    std::vector<std::size_t> counts(e.materials.size() + 1, 0);
    for (auto id : e.material.pixels())
        ++counts[id];
    std::set<std::string> painted, expected;
    for (std::uint32_t id = 1; id <= e.materials.size(); ++id)
        if (counts[id] > 0)
            painted.insert(e.materials.entry(id).name);
    for (const auto& [name, index] : sidecar["materials"].items())
        expected.insert(name);
    EXPECT_EQ(painted, expected);
    ASSERT_TRUE(e.object.has_value());
    for (const auto& [name, index] : sidecar["objects"].items())
        EXPECT_NE(e.objects.find(name), 0u) << name;
    EXPECT_TRUE(e.normal.has_value());
    EXPECT_TRUE(e.material_coverage.has_value());
    EXPECT_TRUE(r.report.warnings.empty()) << r.report.warnings.front();
}

TEST(BlenderImport, BackgroundBecomesInfiniteDepth) {
    CAPRICCIO_REQUIRE_DATA("blender/court_persp.exr");
    const EPix e = load_epix(data_root / "blender/court_persp.exr");
    std::size_t background = 0;
    for (int y = 0; y < e.height(); ++y)
        for (int x = 0; x < e.width(); ++x)
            if (!e.has_surface(x, y)) {
                ++background;
                // A material on a sky pixel is an anti-aliased edge: partly covered only.
                const std::uint32_t m = e.material.at(x, y);
                if (m != 0) {
                    EXPECT_LT(e.material_coverage->coverage_of(m, x, y), 1.0f) << x << "," << y;
                }
            }
    EXPECT_GT(background, 1000u);
}

TEST(BlenderImport, WithoutSidecarNeedsAFieldOfView) {
    CAPRICCIO_REQUIRE_DATA("blender/court_persp.exr");
    const auto dir = test::scratch_dir("blender-nosidecar");
    std::filesystem::copy_file(data_root / "blender/court_persp.exr", dir / "court.exr");
    EXPECT_THROW(load(dir / "court.exr"), FormatError);
    LoadOptions o;
    o.fov_deg = 73.74;
    const LoadResult r = load(dir / "court.exr", o);
    EXPECT_EQ(r.report.camera_source, "--fov");
    EXPECT_NEAR(r.epix.camera.intrinsics().fx, 640.0 * 24.0 / 36.0, 0.2);
}

TEST(BlenderImport, ContradictingSidecarIsRefused) {
    CAPRICCIO_REQUIRE_DATA("blender/court_persp.exr");
    const auto dir = test::scratch_dir("blender-badsidecar");
    std::filesystem::copy_file(data_root / "blender/court_persp.exr", dir / "court.exr");
    std::ifstream f(data_root / "blender/court_persp.camera.json");
    auto sidecar = nlohmann::json::parse(f);
    sidecar["resolution"] = {320, 200};
    std::ofstream(dir / "court.camera.json") << sidecar.dump();
    try {
        load(dir / "court.exr");
        FAIL() << "a sidecar for another size was accepted";
    } catch (const FormatError& e) {
        EXPECT_NE(std::string(e.what()).find("320x200"), std::string::npos) << e.what();
    }
    std::ofstream(dir / "court.camera.json") << "{ not json";
    EXPECT_THROW(load(dir / "court.exr"), FormatError);
}
