// Bad input of every kind gets one clear line and a non-zero exit from the CLI, and a
// capriccio::Error from the library: never a crash.
#include "capriccio/core/error.h"
#include "capriccio/io/epix_file.h"
#include "capriccio/io/load.h"
#include "capriccio/samples/sample_scenes.h"
#include "cli_test_support.h"
#include "test_support.h"

#include <OpenImageIO/imageio.h>
#include <fstream>

using namespace capriccio;
using test::quoted;
using test::run_cli;

namespace {

/// The CLI fails with exit 1 and exactly one line that contains `expected`.
void expect_one_line_error(const std::string& args, const std::string& expected) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_EQ(r.out.rfind("capriccio: ", 0), 0u) << r.out;
    EXPECT_NE(r.out.find(expected), std::string::npos)
        << "wanted '" << expected << "' in " << r.out;
}

void write_text(const std::filesystem::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
}

/// A small float EXR with the given channels, all set to `value`, plus optional attributes.
void write_exr(const std::filesystem::path& p, const std::vector<std::string>& channels,
               float value, int w = 8, int h = 6) {
    OIIO::ImageSpec spec(w, h, int(channels.size()), OIIO::TypeDesc::FLOAT);
    spec.channelnames = channels;
    std::vector<float> px(std::size_t(w * h) * channels.size(), value);
    auto out = OIIO::ImageOutput::create(p.string());
    ASSERT_TRUE(out && out->open(p.string(), spec));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
    out->close();
}

} // namespace

TEST(BadInput, MissingFileAndFolder) {
    const auto dir = test::scratch_dir("bad-missing");
    EXPECT_THROW(load(dir / "nothing.exr"), FileError);
    expect_one_line_error("info " + quoted((dir / "nothing.exr").string()), "no such file");
    expect_one_line_error("info " + quoted(dir.string()), "is a folder");
}

TEST(BadInput, NotAnImage) {
    const auto dir = test::scratch_dir("bad-notimage");
    write_text(dir / "notes.png", "these are not pixels\n");
    write_text(dir / "fake.exr", std::string("\x76\x2f\x31\x01garbage header", 18));
    EXPECT_THROW(load(dir / "fake.exr"), FormatError);
    expect_one_line_error("info " + quoted((dir / "fake.exr").string()), "fake.exr");
    LoadOptions o;
    o.depth_path = dir / "notes.png";
    o.fov_deg = 50;
    EXPECT_THROW(load(dir / "notes.png", o), Error);
    expect_one_line_error("info " + quoted((dir / "notes.png").string()), "notes.png");
}

TEST(BadInput, TruncatedExrFromARenderer) {
    CAPRICCIO_REQUIRE_DATA("blender/court_persp.exr");
    const auto dir = test::scratch_dir("bad-truncated");
    std::ifstream in(data_root / "blender/court_persp.exr", std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::filesystem::copy_file(data_root / "blender/court_persp.camera.json",
                               dir / "court.camera.json");
    std::ofstream(dir / "court.exr", std::ios::binary)
        .write(bytes.data(), std::streamsize(bytes.size() * 2 / 3));
    EXPECT_THROW(load(dir / "court.exr"), FormatError);
    expect_one_line_error("info " + quoted((dir / "court.exr").string()), "truncated");
}

TEST(BadInput, ExrWithoutDepthCannotBePainted) {
    const auto dir = test::scratch_dir("bad-nodepth");
    write_exr(dir / "flat.exr", {"R", "G", "B", "A"}, 0.5f);
    LoadOptions o;
    o.fov_deg = 40;
    EXPECT_THROW(load(dir / "flat.exr", o), FormatError);
    expect_one_line_error("convert --fov 40 " + quoted((dir / "flat.exr").string()) + " -o " +
                              quoted((dir / "out.epix.exr").string()),
                          "no depth channel");
    EXPECT_FALSE(std::filesystem::exists(dir / "out.epix.exr"));
    // `info` still describes it, and says what is missing.
    const auto r = run_cli("info --json " + quoted((dir / "flat.exr").string()));
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("\"depth\": null"), std::string::npos) << r.out;
}

TEST(BadInput, NanAndNegativeDepthAreReportedAndBecomeBackground) {
    const auto dir = test::scratch_dir("bad-nan");
    OIIO::ImageSpec spec(4, 1, 5, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B", "A", "Z"};
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::vector<float> px = {1, 1, 1, 1, 5.0f,  1, 1, 1, 1, nan,
                             1, 1, 1, 1, -2.0f, 1, 1, 1, 1, 7.0f};
    auto out = OIIO::ImageOutput::create("openexr");
    ASSERT_TRUE(out->open((dir / "nan.exr").string(), spec));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
    out->close();
    LoadOptions o;
    o.fov_deg = 40;
    const LoadResult r = load(dir / "nan.exr", o);
    EXPECT_EQ(r.epix.depth.at(0, 0), 5.0f);
    EXPECT_FALSE(r.epix.has_surface(1, 0));
    EXPECT_FALSE(r.epix.has_surface(2, 0));
    EXPECT_EQ(r.epix.depth.at(3, 0), 7.0f);
    ASSERT_EQ(r.report.warnings.size(), 2u);
    EXPECT_NE(r.report.warnings[0].find("NaN"), std::string::npos);
    EXPECT_NE(r.report.warnings[1].find("negative"), std::string::npos);
}

TEST(BadInput, InformatixEpxIsNamedAsUnsupported) {
    const auto dir = test::scratch_dir("bad-epx");
    write_text(dir / "house.epx", "EPX\x01 proprietary bytes");
    EXPECT_THROW(load(dir / "house.epx"), FormatError);
    expect_one_line_error("info " + quoted((dir / "house.epx").string()), "Piranesi");
}

TEST(BadInput, HugeImagesAreRefusedBeforeAllocating) {
    // A real EXR header claiming 100000 × 100000 pixels with no pixel data behind it.
    const auto dir = test::scratch_dir("bad-huge");
    OIIO::ImageSpec spec(100000, 100000, 4, OIIO::TypeDesc::HALF);
    auto out = OIIO::ImageOutput::create("openexr");
    ASSERT_TRUE(out->open((dir / "huge.exr").string(), spec));
    out.reset(); // abandon: the header is on disk, the pixels are not
    try {
        load(dir / "huge.exr");
        FAIL() << "a 10 Gpx image was accepted";
    } catch (const LimitError& e) {
        EXPECT_NE(std::string(e.what()).find("beyond the limit"), std::string::npos) << e.what();
    } catch (const FormatError&) {
        // Some OpenEXR versions refuse such a header outright; also fine.
    }
    expect_one_line_error("info " + quoted((dir / "huge.exr").string()), "huge.exr");
    EXPECT_THROW(Plane<float>(kMaxImageSide + 1, 1), LimitError);
    EXPECT_THROW(Plane<float>(9000, 9000), LimitError);
}

TEST(BadInput, MismatchedSizesAreRefused) {
    const auto dir = test::scratch_dir("bad-sizes");
    EPix e = render_sample_scene("boxes", {.width = 32, .height = 20});
    e.material = Plane<std::uint32_t>(16, 20, 0u);
    EXPECT_THROW(e.validate("test"), FormatError);
    EXPECT_THROW(save_epix(e, dir / "x.epix.exr"), FormatError);
    EXPECT_FALSE(std::filesystem::exists(dir / "x.epix.exr"));
}

TEST(BadInput, BadCommandLineParametersAreOneLine) {
    const auto dir = test::scratch_dir("bad-params");
    expect_one_line_error("sample nowhere -o " + quoted((dir / "x.epix.exr").string()), "nowhere");
    const auto r = run_cli("info");
    EXPECT_NE(r.exit_code, 0);
}
