// The native EPix file: every channel and attribute survives a save and load bit for bit, and
// saving never leaves a half-written file.
#include "capriccio/core/error.h"
#include "capriccio/io/epix_file.h"
#include "capriccio/io/load.h"
#include "test_support.h"

#include <OpenImageIO/imageio.h>
#include <cstring>
#include <fstream>
#include <random>

using namespace capriccio;

namespace {

/// An EPix with every optional plane, filled with arbitrary bit patterns.
EPix full_epix(std::uint32_t seed) {
    const Camera cam = Camera::look_at({1.25, -7.5, 1.7}, {0.3, 4, 1.1}, {0, 0, 1}, 41.3, 37, 23);
    EPix e(cam);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-2.0f, 2.0f), pos(0.1f, 300.0f);
    e.materials.add("Brick", Rgb{0.5f, 0.2f, 0.1f});
    e.materials.add("Glass \"clear\" / ünïcode");
    e.materials.add("Slate");
    e.objects.add("House");
    e.objects.add("Tree");
    e.object = Plane<std::uint32_t>(37, 23, 0u);
    e.normal = Plane<glm::vec3>(37, 23);
    IdCoverage cov;
    for (int r = 0; r < 2; ++r) {
        cov.ids.emplace_back(37, 23, 0u);
        cov.coverage.emplace_back(37, 23, 0.0f);
    }
    for (int y = 0; y < 23; ++y)
        for (int x = 0; x < 37; ++x) {
            e.colour.at(x, y) = {u(rng), u(rng), u(rng), u(rng)};
            e.depth.at(x, y) = (x + y) % 7 == 0 ? INFINITY : pos(rng);
            e.material.at(x, y) = std::uint32_t(rng() % 4);
            e.object->at(x, y) = std::uint32_t(rng() % 3);
            e.normal->at(x, y) = {u(rng), u(rng), u(rng)};
            cov.ids[0].at(x, y) = e.material.at(x, y);
            cov.ids[1].at(x, y) = std::uint32_t(rng() % 4);
            cov.coverage[0].at(x, y) = 0.75f;
            cov.coverage[1].at(x, y) = 0.25f;
        }
    e.material_coverage = cov;
    e.units = {0.3048, 'Y'};
    e.source = "test seed " + std::to_string(seed);
    return e;
}

} // namespace

TEST(EpixFile, RoundTripIsBitExactForEveryChannelAndAttribute) {
    const auto dir = test::scratch_dir("epix-roundtrip");
    for (bool ortho : {false, true}) {
        EPix e = full_epix(ortho ? 2 : 1);
        if (ortho)
            e.camera = Camera::look_at_ortho({0, -40, 5}, {0, 0, 5}, {0, 0, 1}, 12.5, 37, 23);
        const auto path = dir / "full.epix.exr";
        save_epix(e, path);
        ASSERT_TRUE(is_epix_file(path));
        const LoadResult r = load(path);
        EXPECT_EQ(r.report.format, "epix");
        EXPECT_TRUE(r.report.warnings.empty());
        const EPix& back = r.epix;
        // Compare raw bytes so that -0.0, NaN colours and +inf depth count too.
        EXPECT_EQ(std::memcmp(back.colour.data(), e.colour.data(), e.colour.size() * 16), 0);
        EXPECT_EQ(std::memcmp(back.depth.data(), e.depth.data(), e.depth.size() * 4), 0);
        EXPECT_EQ(back.material, e.material);
        EXPECT_EQ(back.object, e.object);
        EXPECT_EQ(std::memcmp(back.normal->data(), e.normal->data(), e.normal->size() * 12), 0);
        EXPECT_EQ(back.material_coverage, e.material_coverage);
        EXPECT_FALSE(back.object_coverage.has_value());
        EXPECT_EQ(back.materials, e.materials);
        EXPECT_EQ(back.objects, e.objects);
        EXPECT_EQ(back.camera, e.camera);
        EXPECT_EQ(back.units, e.units);
        EXPECT_EQ(back.source, e.source);
        EXPECT_EQ(back, e);
    }
}

TEST(EpixFile, StandardAttributesFollowTheOpenExrConventions) {
    const auto dir = test::scratch_dir("epix-attributes");
    const EPix e = full_epix(3);
    save_epix(e, dir / "a.epix.exr");
    auto in = OIIO::ImageInput::open((dir / "a.epix.exr").string());
    ASSERT_TRUE(in);
    const OIIO::ImageSpec& s = in->spec();
    const OIIO::ParamValue* w2c = s.find_attribute("worldToCamera", OIIO::TypeMatrix44);
    const OIIO::ParamValue* w2n = s.find_attribute("worldToNDC", OIIO::TypeMatrix44);
    ASSERT_TRUE(w2c && w2n);
    const float* m = static_cast<const float*>(w2c->data());
    const float* n = static_cast<const float*>(w2n->data());
    // A world point seen at pixel (10, 5) at depth 20: row vector times the matrices gives
    // camera z = depth and NDC = pixel centre / size (y down), as the OpenEXR spec says.
    const glm::dvec3 p = e.camera.pixel_centre_world(10, 5, 20.0);
    double cam[4] = {0, 0, 0, 0}, ndc[4] = {0, 0, 0, 0};
    const double row[4] = {p.x, p.y, p.z, 1.0};
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) {
            cam[c] += row[r] * m[r * 4 + c];
            ndc[c] += row[r] * n[r * 4 + c];
        }
    EXPECT_NEAR(cam[2], 20.0, 1e-4);
    EXPECT_NEAR(ndc[0] / ndc[3], 10.5 / 37, 1e-5);
    EXPECT_NEAR(ndc[1] / ndc[3], 5.5 / 23, 1e-5);
    EXPECT_EQ(s.get_int_attribute("epix/version"), kEpixFormatVersion);
    EXPECT_EQ(s.get_string_attribute("epix/zKind"), "planar");
    // Background is written as 1e10, as Cycles does, so other tools see a finite number.
    std::vector<float> z(std::size_t(37 * 23));
    const int zc = s.channelindex("Z");
    ASSERT_GE(zc, 0);
    ASSERT_TRUE(in->read_image(0, 0, zc, zc + 1, OIIO::TypeDesc::FLOAT, z.data()));
    EXPECT_EQ(z[0], kEpixBackgroundDepth);
}

TEST(EpixFile, SaveReplacesAtomicallyAndReportsUnwritableFolders) {
    const auto dir = test::scratch_dir("epix-atomic");
    const EPix a = full_epix(4), b = full_epix(5);
    const auto path = dir / "doc.epix.exr";
    save_epix(a, path);
    save_epix(b, path);
    EXPECT_EQ(load_epix(path), b);
    for (const auto& entry : std::filesystem::directory_iterator(dir))
        EXPECT_EQ(entry.path().filename(), "doc.epix.exr") << "temporary file left behind";
    EXPECT_THROW(save_epix(a, dir / "no-such-folder" / "x.epix.exr"), FileError);
    EXPECT_EQ(load_epix(path), b);
}

TEST(EpixFile, TruncatedFilesFailCleanly) {
    const auto dir = test::scratch_dir("epix-truncated");
    save_epix(full_epix(6), dir / "whole.epix.exr");
    std::ifstream in(dir / "whole.epix.exr", std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    for (double fraction : {0.0005, 0.01, 0.1, 0.5, 0.9, 0.999}) {
        const auto cut = dir / "cut.epix.exr";
        std::ofstream(cut, std::ios::binary)
            .write(bytes.data(), std::streamsize(double(bytes.size()) * fraction));
        EXPECT_THROW(load(cut), Error) << "fraction " << fraction;
    }
}
