// `capriccio info --json` on every third-party EXR and on our own files: the facts it states
// agree with what the files hold.
#include "capriccio/io/epix_file.h"
#include "capriccio/samples/sample_scenes.h"
#include "cli_test_support.h"
#include "test_support.h"

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>
#include <set>

using namespace capriccio;
using nlohmann::json;
using test::quoted;
using test::run_cli;

namespace {

json info(const std::string& args) {
    const auto r = run_cli("info --json " + args);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    try {
        return json::parse(r.out);
    } catch (const json::exception& e) {
        ADD_FAILURE() << "not JSON: " << r.out;
        return json::object();
    }
}

std::set<std::string> manifest_names(const OIIO::ImageSpec& spec) {
    std::set<std::string> names;
    for (const auto& p : spec.extra_attribs) {
        const std::string key = p.name().string();
        if (key.rfind("cryptomatte/", 0) == 0 && key.size() > 9 &&
            key.compare(key.size() - 9, 9, "/manifest") == 0) {
            const json manifest = json::parse(p.get_string());
            for (const auto& [name, hash] : manifest.items())
                names.insert(name);
        }
    }
    return names;
}

} // namespace

TEST(CliInfo, EveryThirdPartyExrIsDescribedTruthfully) {
    CAPRICCIO_REQUIRE_DATA("exr");
    std::vector<std::filesystem::path> files;
    for (const char* folder : {"exr", "blender"})
        for (const auto& entry : std::filesystem::recursive_directory_iterator(data_root / folder))
            if (entry.path().extension() == ".exr" &&
                entry.path().string().find("reference") == std::string::npos)
                files.push_back(entry.path());
    ASSERT_GE(files.size(), 9u);
    for (const auto& f : files) {
        SCOPED_TRACE(f.string());
        const json j = info(quoted(f.string()));
        auto in = OIIO::ImageInput::open(f.string());
        ASSERT_TRUE(in);
        const OIIO::ImageSpec& spec = in->spec();
        EXPECT_EQ(j["width"], spec.full_width);
        EXPECT_EQ(j["height"], spec.full_height);
        // Depth is reported exactly when the file has a depth channel somewhere.
        bool has_z = false;
        for (int part = 0; in->seek_subimage(part, 0); ++part)
            for (const auto& c : in->spec().channelnames)
                has_z = has_z || c == "Z" || c.ends_with(".Depth.Z");
        EXPECT_EQ(!j["depth"].is_null(), has_z);
        if (has_z) {
            EXPECT_GT(j["depth"]["surface_pixels"].get<long>(), 0);
            EXPECT_GT(j["depth"]["min"].get<double>(), 0.0);
        }
        in->seek_subimage(0, 0);
        // Every material named in pixels is a name from the file's own manifests.
        const auto names = manifest_names(in->spec());
        long painted = 0;
        for (const auto& m : j["materials"]) {
            if (m["pixels"].get<long>() > 0 && !names.empty()) {
                EXPECT_TRUE(names.count(m["name"]) || m["name"].get<std::string>()[0] == '#')
                    << m["name"];
            }
            painted += m["pixels"].get<long>();
        }
        if (!names.empty()) {
            EXPECT_GT(painted, 0);
        }
        EXPECT_LE(painted, long(spec.full_width) * spec.full_height);
    }
}

TEST(CliInfo, BlenderPixelQueryMatchesThePositionPass) {
    CAPRICCIO_REQUIRE_DATA("blender/court_persp.exr");
    const auto path = data_root / "blender/court_persp.exr";
    const json j = info(quoted(path.string()) + " --pixel 320,200");
    const json& p = j["pixel"];
    auto in = OIIO::ImageInput::open(path.string());
    const OIIO::ImageSpec& s = in->spec();
    const int px = s.channelindex("ViewLayer.Position.X");
    ASSERT_GE(px, 0);
    float pos[3];
    std::vector<float> row(std::size_t(s.width) * 3);
    ASSERT_TRUE(
        in->read_scanlines(0, 0, 200, 201, 0, px, px + 3, OIIO::TypeDesc::FLOAT, row.data()));
    std::copy_n(row.begin() + 320 * 3, 3, pos);
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(p["world_position"][std::size_t(i)].get<double>(), pos[i], 1e-3);
    EXPECT_EQ(p["material"]["name"], "Render");
    EXPECT_EQ(p["object"]["name"], "WallPier1");
    EXPECT_EQ(p["normal_source"], "file");
    EXPECT_EQ(j["camera"]["projection"], "perspective");
}

TEST(CliInfo, SampleRoundTripThroughTheCli) {
    const auto dir = test::scratch_dir("cli-sample");
    const auto file = (dir / "boxes.epix.exr").string();
    const auto r = run_cli("sample boxes --size 64,40 -o " + quoted(file));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const EPix e = render_sample_scene("boxes", {.width = 64, .height = 40});
    const json j = info(quoted(file) + " --pixel 32,30");
    EXPECT_EQ(j["format"], "epix");
    EXPECT_EQ(j["materials"].size(), e.materials.size());
    const json& p = j["pixel"];
    ASSERT_FALSE(p["depth"].is_null());
    EXPECT_DOUBLE_EQ(p["depth"].get<double>(), double(e.depth.at(32, 30)));
    const glm::dvec3 w = e.camera.pixel_centre_world(32, 30, e.depth.at(32, 30));
    EXPECT_NEAR(p["world_position"][2].get<double>(), w.z, 1e-9);
    EXPECT_EQ(p["material"]["name"], e.materials.name_or_placeholder(e.material.at(32, 30)));
    // The text form says the same in words.
    const auto text = run_cli("info " + quoted(file));
    EXPECT_EQ(text.exit_code, 0);
    EXPECT_NE(text.out.find("64x40"), std::string::npos) << text.out;
    EXPECT_NE(text.out.find("perspective"), std::string::npos) << text.out;
}
