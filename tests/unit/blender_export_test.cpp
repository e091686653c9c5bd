// The Blender add-on (src/blender/capriccio_epix) end to end, with the Blender that is installed:
// tests/blender/make_test_scene.py builds a tiny scene and exports it through the add-on's
// operator (as one .epix.exr); src/blender/export_epix.py exports it again for two cameras and two
// frames (EXR + sidecar). Capriccio then opens every file with no flags: the unprojected depth
// lands on Blender's own Position pass, and the names are the scene's. Skipped without Blender.
#include "capriccio/geometry/positions.h"
#include "capriccio/io/load.h"
#include "cli_test_support.h"
#include "io/exr_reader.h"
#include "test_support.h"

#include <chrono>
#include <cstdlib>
#include <fcntl.h>
#include <fstream>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <sys/file.h>
#include <thread>
#include <unistd.h>

using namespace capriccio;
namespace fs = std::filesystem;

namespace {

const fs::path source_dir = CAPRICCIO_SOURCE_DIR;

/// $CAPRICCIO_BLENDER, else the blender CMake found, else `blender` on PATH; empty when none.
fs::path blender_executable() {
    if (const char* env = std::getenv("CAPRICCIO_BLENDER"))
        return env[0] && fs::exists(env) ? fs::path(env) : fs::path{};
    const fs::path configured = CAPRICCIO_BLENDER_EXECUTABLE;
    if (!configured.empty() && fs::exists(configured))
        return configured;
    if (const char* path = std::getenv("PATH")) {
        std::stringstream dirs(path);
        for (std::string dir; std::getline(dirs, dir, ':');)
            if (!dir.empty() && fs::exists(fs::path(dir) / "blender"))
                return fs::path(dir) / "blender";
    }
    return {};
}

#define CAPRICCIO_REQUIRE_BLENDER()                                                                \
    const fs::path blender = blender_executable();                                                 \
    if (blender.empty())                                                                           \
        GTEST_SKIP() << "Blender is not installed (or $CAPRICCIO_BLENDER names none): skipping "   \
                        "the add-on's export tests";

/// Runs a shell command, returning its exit status and its output (stdout and stderr).
test::CliResult run_shell(const std::string& command) {
    test::CliResult r;
    FILE* pipe = popen((command + " 2>&1").c_str(), "r");
    if (!pipe)
        return r;
    char buf[4096];
    std::size_t n;
    while ((n = fread(buf, 1, sizeof buf, pipe)) > 0)
        r.out.append(buf, n);
    const int status = pclose(pipe);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return r;
}

std::string file_text(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

/// The export is slow (two Blender starts, five renders), and ctest runs each test in its own
/// process: it is made once per version of its inputs, in a folder named by their hash, under a
/// lock so that tests running at once share it.
struct Export {
    fs::path dir;
    nlohmann::json scene; ///< scene.json: the names the scene script gave, what export changed
    std::string error;    ///< non-empty when Blender failed; the test reports it
};

const Export& shared_export(const fs::path& blender) {
    static const Export result = [&] {
        std::uint64_t hash = 1469598103934665603ull; // FNV-1a over every input of the export
        const auto mix = [&](const std::string& s) {
            for (unsigned char c : s)
                hash = (hash ^ c) * 1099511628211ull;
        };
        for (const char* rel :
             {"src/blender/capriccio_epix/__init__.py", "src/blender/capriccio_epix/export.py",
              "src/blender/export_epix.py", "tests/blender/make_test_scene.py"})
            mix(file_text(source_dir / rel));
        mix(blender.string() + source_dir.string() + CAPRICCIO_CLI);
        mix(std::to_string(fs::last_write_time(CAPRICCIO_CLI).time_since_epoch().count()));
        Export e;
        const fs::path tmp = fs::temp_directory_path();
        std::ostringstream name;
        name << "capriccio-blender-export-" << std::hex << hash;
        e.dir = tmp / name.str();
        const int lock =
            ::open((tmp / "capriccio-blender-export.lock").c_str(), O_CREAT | O_RDWR, 0666);
        if (lock >= 0)
            ::flock(lock, LOCK_EX);
        if (!fs::exists(e.dir / "done")) {
            fs::remove_all(e.dir);
            fs::create_directories(e.dir);
            const std::string b = test::quoted(blender.string());
            const auto scene =
                run_shell("CAPRICCIO=" + test::quoted(CAPRICCIO_CLI) + " " + b +
                          " -b --factory-startup --python " +
                          test::quoted((source_dir / "tests/blender/make_test_scene.py").string()) +
                          " -- " + test::quoted(e.dir.string()));
            if (scene.exit_code != 0)
                e.error = "make_test_scene.py failed:\n" + scene.out;
            else {
                const auto batch =
                    run_shell(b + " -b --factory-startup " +
                              test::quoted((e.dir / "scene.blend").string()) + " --python " +
                              test::quoted((source_dir / "src/blender/export_epix.py").string()) +
                              " -- --camera Persp --camera Ortho --frames 1-2 --size 160,120 "
                              "--samples 4 -o " +
                              test::quoted((e.dir / "batch.exr").string()));
                if (batch.exit_code != 0)
                    e.error = "export_epix.py failed:\n" + batch.out;
                else
                    std::ofstream(e.dir / "done") << "ok\n";
            }
        }
        if (lock >= 0)
            ::close(lock);
        if (e.error.empty()) {
            std::ifstream f(e.dir / "scene.json");
            e.scene = nlohmann::json::parse(f);
        }
        return e;
    }();
    return result;
}

#define CAPRICCIO_EXPORT(var)                                                                      \
    CAPRICCIO_REQUIRE_BLENDER();                                                                   \
    const Export& var = shared_export(blender);                                                    \
    ASSERT_TRUE(var.error.empty()) << var.error;

const char* const batch_files[] = {"batch_Persp_0001.exr", "batch_Persp_0002.exr",
                                   "batch_Ortho_0001.exr", "batch_Ortho_0002.exr"};

std::set<std::string> json_names(const nlohmann::json& list) {
    std::set<std::string> names;
    for (const auto& n : list)
        names.insert(n.get<std::string>());
    return names;
}

/// Names of the ids that cover at least one pixel.
std::set<std::string> painted_names(const Plane<std::uint32_t>& ids, const IdTable& table) {
    std::set<std::string> names;
    for (auto id : ids.pixels())
        if (id != 0)
            names.insert(table.entry(id).name);
    return names;
}

} // namespace

TEST(BlenderExport, UnprojectedDepthLandsOnBlendersPositionPass) {
    CAPRICCIO_EXPORT(x);
    for (const char* name : batch_files) {
        SCOPED_TRACE(name);
        const LoadResult r = load(x.dir / name);
        ASSERT_EQ(r.report.format, "blender-multilayer");
        ASSERT_TRUE(r.report.has_camera);
        const EPix& e = r.epix;
        ASSERT_EQ(e.width(), 160);
        ASSERT_EQ(e.height(), 120);
        io::ExrReader exr(x.dir / name);
        const auto p =
            exr.read_floats({*exr.find("ViewLayer.Position.X"), *exr.find("ViewLayer.Position.Y"),
                             *exr.find("ViewLayer.Position.Z")},
                            0.0f);
        // Cycles takes the data passes (Depth, Position) from the first sample of each pixel,
        // which goes through the pixel's centre; Capriccio unprojects the centre. A half-pixel
        // slip in either convention would miss by half a pixel's footprint on its depth plane;
        // what is left is float rounding.
        const bool ortho = e.camera.kind() == ProjectionKind::Orthographic;
        const double fx = e.camera.intrinsics().fx;
        std::size_t surface = 0;
        double worst_in_pixels = 0;
        for (int y = 0; y < e.height(); ++y)
            for (int xx = 0; xx < e.width(); ++xx) {
                if (!e.has_surface(xx, y))
                    continue;
                ++surface;
                const double d = e.depth.at(xx, y);
                const glm::dvec3 blender_p(p[0].at(xx, y), p[1].at(xx, y), p[2].at(xx, y));
                const double footprint = ortho ? 1.0 / fx : d / fx;
                const double miss = glm::length(world_position(e.camera, xx, y, d) - blender_p);
                worst_in_pixels = std::max(worst_in_pixels, miss / footprint);
            }
        EXPECT_LE(worst_in_pixels, 0.01);
        // Most of the frame is the scene; the perspective views also see the sky.
        EXPECT_GT(surface, std::size_t(e.width() * e.height() / 3));
        if (!ortho) {
            EXPECT_LT(surface, std::size_t(e.width() * e.height()));
        }
        std::cout << name << ": worst miss " << worst_in_pixels << " px\n";
    }
}

TEST(BlenderExport, CamerasKeepTheirKindAndFollowTheAnimation) {
    CAPRICCIO_EXPORT(x);
    const EPix p1 = load_epix(x.dir / "batch_Persp_0001.exr");
    const EPix p2 = load_epix(x.dir / "batch_Persp_0002.exr");
    const EPix o1 = load_epix(x.dir / "batch_Ortho_0001.exr");
    const EPix o2 = load_epix(x.dir / "batch_Ortho_0002.exr");
    EXPECT_EQ(p1.camera.kind(), ProjectionKind::Perspective);
    EXPECT_EQ(o1.camera.kind(), ProjectionKind::Orthographic);
    // 30 mm lens on a 36 mm sensor across 160 px; shift_x 0.05 of the width moves the principal
    // point 8 px left of the centre. Orthographic: 12 scene units across 160 px.
    EXPECT_NEAR(p1.camera.intrinsics().fx, 160.0 * 30.0 / 36.0, 1e-3);
    EXPECT_NEAR(p1.camera.intrinsics().cx, 80.0 - 8.0, 1e-3);
    EXPECT_NEAR(p1.camera.intrinsics().cy, 60.0, 1e-3);
    EXPECT_NEAR(o1.camera.intrinsics().fx, 160.0 / 12.0, 1e-4);
    // The scene script keys the perspective camera at (9, -8, 5) on frame 1, (7, -10, 4) on 2.
    EXPECT_LT(glm::length(p1.camera.eye() - glm::dvec3(9, -8, 5)), 1e-4);
    EXPECT_LT(glm::length(p2.camera.eye() - glm::dvec3(7, -10, 4)), 1e-4);
    EXPECT_EQ(o1.camera, o2.camera);
    // Depth is planar and positive; the view direction looks at the scene's middle.
    const glm::dvec3 to_target = glm::normalize(glm::dvec3(0, 0, 1) - p1.camera.eye());
    EXPECT_GT(glm::dot(p1.camera.ray_direction({72.0, 60.0}), to_target), 0.9999);
}

TEST(BlenderExport, MaterialAndObjectNamesAreTheScenes) {
    CAPRICCIO_EXPORT(x);
    const auto materials = json_names(x.scene["materials"]);
    const auto objects = json_names(x.scene["objects"]);
    for (const char* name : batch_files) {
        SCOPED_TRACE(name);
        const LoadResult r = load(x.dir / name);
        const EPix& e = r.epix;
        EXPECT_TRUE(r.report.warnings.empty()) << r.report.warnings.front();
        EXPECT_EQ(painted_names(e.material, e.materials), materials);
        ASSERT_TRUE(e.object.has_value());
        EXPECT_EQ(painted_names(*e.object, e.objects), objects);
        ASSERT_TRUE(e.normal.has_value());
        ASSERT_TRUE(e.material_coverage.has_value());

        // The sidecar's tables name what the index passes hold: wherever a material or object
        // covers a whole pixel, its Cryptomatte name is the sidecar's name of the pixel's index.
        std::ifstream f(fs::path(x.dir / name).replace_extension(".camera.json"));
        const auto sidecar = nlohmann::json::parse(f);
        for (const auto& h : x.scene["hidden_objects"])
            EXPECT_FALSE(sidecar["objects"].contains(h)) << h;
        for (const auto& u : x.scene["unused_materials"])
            EXPECT_FALSE(sidecar["materials"].contains(u)) << u;
        for (const auto& [kind, preset] : x.scene["preset_pass_indices"].items())
            for (const auto& [n, index] : preset.items())
                EXPECT_EQ(sidecar[kind][n], index) << kind << " " << n << " keeps its pass index";
        std::map<int, std::string> material_of, object_of;
        for (const auto& [n, index] : sidecar["materials"].items())
            material_of[index.get<int>()] = n;
        for (const auto& [n, index] : sidecar["objects"].items())
            object_of[index.get<int>()] = n;
        io::ExrReader exr(x.dir / name);
        const auto ma = exr.read_float(*exr.find("ViewLayer.IndexMA.X"), 0.0f);
        const auto ob = exr.read_float(*exr.find("ViewLayer.IndexOB.X"), 0.0f);
        std::size_t checked = 0;
        for (int y = 0; y < e.height(); ++y)
            for (int xx = 0; xx < e.width(); ++xx) {
                const std::uint32_t m = e.material.at(xx, y), o = e.object->at(xx, y);
                if (m == 0 || o == 0 || e.material_coverage->coverage_of(m, xx, y) < 0.999f ||
                    e.object_coverage->coverage_of(o, xx, y) < 0.999f)
                    continue;
                ++checked;
                EXPECT_EQ(material_of[int(std::lround(ma.at(xx, y)))], e.materials.entry(m).name)
                    << xx << "," << y;
                EXPECT_EQ(object_of[int(std::lround(ob.at(xx, y)))], e.objects.entry(o).name)
                    << xx << "," << y;
            }
        EXPECT_GT(checked, std::size_t(e.width() * e.height() / 4));

        // The ground plane faces up: its normals are the world's +Z.
        const std::uint32_t ground = e.materials.find("Ground");
        ASSERT_NE(ground, 0u);
        for (int y = 0; y < e.height(); ++y)
            for (int xx = 0; xx < e.width(); ++xx)
                if (e.material.at(xx, y) == ground &&
                    e.material_coverage->coverage_of(ground, xx, y) > 0.999f) {
                    EXPECT_GT(e.normal->at(xx, y).z, 0.999f) << xx << "," << y;
                }
    }
}

TEST(BlenderExport, OperatorWritesOneEpixLikeTheBatchSidecarAndLeavesTheSceneAsItWas) {
    CAPRICCIO_EXPORT(x);
    EXPECT_EQ(x.scene["export_menu_entries"], 1) << "File > Export > Capriccio EPix";
    EXPECT_EQ(x.scene["operator_status"], nlohmann::json::array({"FINISHED"}));
    EXPECT_EQ(x.scene["changed_settings"], nlohmann::json::array())
        << "the export must put the scene's render settings back";
    // Pass indices are what the export does keep: every rendered object and material has its own.
    std::set<int> object_indices, material_indices;
    for (const auto& n : x.scene["objects"])
        object_indices.insert(x.scene["pass_indices_after_export"]["objects"][n].get<int>());
    for (const auto& n : x.scene["materials"])
        material_indices.insert(x.scene["pass_indices_after_export"]["materials"][n].get<int>());
    EXPECT_EQ(object_indices.size(), x.scene["objects"].size());
    EXPECT_EQ(material_indices.size(), x.scene["materials"].size());
    EXPECT_EQ(object_indices.count(0), 0u);
    EXPECT_EQ(material_indices.count(0), 0u);

    // The intermediate EXR went to a scratch folder, not over the user's operator.exr.
    EXPECT_EQ(file_text(x.dir / "operator.exr"), "the user's own file\n");
    EXPECT_FALSE(fs::exists(x.dir / "operator.camera.json"));
    // "Open in Capriccio" started the capriccio-app beside capriccio on the file it wrote.
    // The app is started detached (it outlives Blender), so its note may come a moment later.
    const fs::path note = x.dir / "bin/capriccio-app.opened";
    for (int tries = 0; tries < 300 && !fs::exists(note); ++tries)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    std::ifstream opened(note);
    std::string opened_path;
    std::getline(opened, opened_path);
    EXPECT_EQ(fs::path(opened_path), x.dir / "operator.epix.exr");
    const LoadResult op = load(x.dir / "operator.epix.exr");
    EXPECT_EQ(op.report.format, "epix");
    const EPix batch = load_epix(x.dir / "batch_Persp_0001.exr");
    const EPix& e = op.epix;
    ASSERT_EQ(e.width(), batch.width());
    ASSERT_EQ(e.height(), batch.height());
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            EXPECT_NEAR(e.camera.world_to_camera()[c][r], batch.camera.world_to_camera()[c][r],
                        1e-9);
    EXPECT_NEAR(e.camera.intrinsics().fx, batch.camera.intrinsics().fx, 1e-9);
    EXPECT_NEAR(e.camera.intrinsics().cx, batch.camera.intrinsics().cx, 1e-9);
    // The same render (same seed and samples): the same depth, the same names.
    std::size_t differ = 0;
    for (int y = 0; y < e.height(); ++y)
        for (int xx = 0; xx < e.width(); ++xx)
            if (e.has_surface(xx, y) != batch.has_surface(xx, y) ||
                (e.has_surface(xx, y) && std::abs(e.depth.at(xx, y) - batch.depth.at(xx, y)) >
                                             1e-5f * batch.depth.at(xx, y)))
                ++differ;
    EXPECT_EQ(differ, 0u);
    EXPECT_EQ(painted_names(e.material, e.materials),
              painted_names(batch.material, batch.materials));
    ASSERT_TRUE(e.object.has_value());
    EXPECT_EQ(painted_names(*e.object, e.objects), json_names(x.scene["objects"]));
}

TEST(BlenderExport, BatchScriptRefusesAnUnknownCameraWithOneLine) {
    CAPRICCIO_REQUIRE_BLENDER();
    const auto dir = test::scratch_dir("blender-nocamera");
    const auto r = run_shell(test::quoted(blender.string()) + " -b --factory-startup --python " +
                             test::quoted((source_dir / "src/blender/export_epix.py").string()) +
                             " -- --camera Nope -o " + test::quoted((dir / "x.exr").string()));
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_NE(r.out.find("export_epix: no camera object 'Nope'"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir / "x.exr"));
}

TEST(BlenderExport, EeveeExportHasTheSameGeometryAsCycles) {
    CAPRICCIO_EXPORT(x);
    // EEVEE needs an OpenGL context even in the background: a display, or a virtual one.
    const bool display = std::getenv("DISPLAY") != nullptr;
    if (!display && run_shell("command -v Xvfb").exit_code != 0)
        GTEST_SKIP() << "EEVEE needs a display or Xvfb; neither is here";
    const auto dir = test::scratch_dir("blender-eevee");
    // A server of its own, on a display number it picks itself (other tests run Xvfb meanwhile).
    const std::string xvfb =
        "bash " + test::quoted((source_dir / "scripts/with-xvfb.sh").string()) + " ";
    const auto r = run_shell(
        std::string(display ? "" : xvfb) + test::quoted(blender.string()) +
        " -b --factory-startup " + test::quoted((x.dir / "scene.blend").string()) + " --python " +
        test::quoted((source_dir / "src/blender/export_epix.py").string()) +
        " -- --camera Persp --frames 1 --engine BLENDER_EEVEE --size 160,120 --samples 4 -o " +
        test::quoted((dir / "eevee.exr").string()));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const LoadResult eevee = load(dir / "eevee.exr");
    EXPECT_EQ(eevee.report.format, "blender-multilayer");
    const EPix& e = eevee.epix;
    const fs::path cycles_file = x.dir / "batch_Persp_0001.exr";
    const EPix cycles = load_epix(cycles_file);
    EXPECT_EQ(e.camera, cycles.camera);
    EXPECT_EQ(painted_names(e.material, e.materials), json_names(x.scene["materials"]));
    ASSERT_TRUE(e.object.has_value());
    EXPECT_EQ(painted_names(*e.object, e.objects), json_names(x.scene["objects"]));

    // EEVEE has no Position pass: its depth, unprojected, is held to Cycles' Position pass of
    // the same camera and frame (and its depth to Cycles' depth), away from silhouettes (where the
    // two renderers' samples may fall on different surfaces).
    io::ExrReader exr(cycles_file);
    const auto p =
        exr.read_floats({*exr.find("ViewLayer.Position.X"), *exr.find("ViewLayer.Position.Y"),
                         *exr.find("ViewLayer.Position.Z")},
                        0.0f);
    const double fx = e.camera.intrinsics().fx;
    std::size_t compared = 0, sky_agrees = 0, sky = 0;
    double worst = 0, worst_depth = 0;
    for (int y = 1; y + 1 < e.height(); ++y)
        for (int xx = 1; xx + 1 < e.width(); ++xx) {
            bool interior = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    interior = interior &&
                               cycles.object->at(xx + dx, y + dy) == cycles.object->at(xx, y) &&
                               cycles.has_surface(xx + dx, y + dy) == cycles.has_surface(xx, y);
            if (!interior)
                continue;
            if (!cycles.has_surface(xx, y)) {
                ++sky;
                sky_agrees += !e.has_surface(xx, y);
                continue;
            }
            ASSERT_TRUE(e.has_surface(xx, y)) << xx << "," << y;
            const double d = e.depth.at(xx, y);
            const glm::dvec3 blender_p(p[0].at(xx, y), p[1].at(xx, y), p[2].at(xx, y));
            const double miss = glm::length(world_position(e.camera, xx, y, d) - blender_p);
            worst = std::max(worst, miss / (d / fx));
            worst_depth = std::max(worst_depth, std::abs(d / cycles.depth.at(xx, y) - 1.0));
            ++compared;
        }
    std::cout << "EEVEE: worst miss " << worst << " px, depth " << worst_depth << " relative, over "
              << compared << " pixels\n";
    EXPECT_GT(compared, std::size_t(e.width() * e.height() / 3));
    EXPECT_EQ(sky_agrees, sky);
    // EEVEE 3.4 keeps its depth at half precision (a relative step of 2^-10): measured 9e-4
    // relative and 0.14 px here; a half-pixel slip or another depth convention is far beyond.
    EXPECT_LE(worst_depth, 2e-3);
    EXPECT_LE(worst, 0.3);
    // EEVEE's normals are in world space too: the ground faces +Z.
    ASSERT_TRUE(e.normal.has_value());
    const std::uint32_t ground = e.materials.find("Ground");
    std::size_t ground_pixels = 0;
    for (int y = 0; y < e.height(); ++y)
        for (int xx = 0; xx < e.width(); ++xx)
            if (e.material.at(xx, y) == ground &&
                e.material_coverage->coverage_of(ground, xx, y) > 0.999f) {
                ++ground_pixels;
                EXPECT_GT(e.normal->at(xx, y).z, 0.999f) << xx << "," << y;
            }
    EXPECT_GT(ground_pixels, 1000u);
}
