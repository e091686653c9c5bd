// A plain image with a depth image and a colour-coded id mask becomes an EPix: real RGB-D frames
// (TUM, Redwood), synthetic files of every depth encoding, and broken input.
#include "io/image_depth_import.h"
#include "io/import_support.h"
#include "io/intrinsics_json.h"

#include "capriccio/core/error.h"
#include "test_support.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <typeinfo>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace capriccio;
namespace fs = std::filesystem;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

/// Writes `data` (interleaved, `names.size()` channels) as `type` pixels, values as given: alpha
/// is declared unassociated so that OpenImageIO does not un-premultiply it on the way out.
template <class T>
void write_image(const fs::path& path, int w, int h, OIIO::TypeDesc type,
                 const std::vector<T>& data, const std::vector<std::string>& names) {
    auto out = OIIO::ImageOutput::create(path.string());
    ASSERT_TRUE(out) << OIIO::geterror();
    OIIO::ImageSpec spec(w, h, int(names.size()), type);
    spec.channelnames = names;
    spec.alpha_channel = -1;
    for (std::size_t c = 0; c < names.size(); ++c)
        if (names[c] == "A")
            spec.alpha_channel = int(c);
    spec.attribute("oiio:UnassociatedAlpha", 1);
    ASSERT_TRUE(out->open(path.string(), spec)) << out->geterror();
    ASSERT_TRUE(out->write_image(OIIO::TypeDescFromC<T>::value(), data.data())) << out->geterror();
    ASSERT_TRUE(out->close());
}

/// A flat 8-bit RGB image.
void write_rgb8(const fs::path& path, int w, int h, std::uint8_t r = 128, std::uint8_t g = 64,
                std::uint8_t b = 255) {
    std::vector<std::uint8_t> px;
    for (int i = 0; i < w * h; ++i)
        px.insert(px.end(), {r, g, b});
    write_image(path, w, h, OIIO::TypeDesc::UINT8, px, {"R", "G", "B"});
}

/// A 16-bit grey depth image with raw value `raw(x, y)`.
template <class F>
void write_depth16(const fs::path& path, int w, int h, F raw) {
    std::vector<std::uint16_t> px;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            px.push_back(raw(x, y));
    write_image(path, w, h, OIIO::TypeDesc::UINT16, px, {"Y"});
}

/// The raw channel values of an image, read in `type` (no normalisation for integers).
template <class T>
std::vector<T> read_raw(const fs::path& path, OIIO::TypeDesc type, int& w, int& h, int& nch) {
    auto in = OIIO::ImageInput::open(path.string());
    EXPECT_TRUE(in) << OIIO::geterror();
    if (!in)
        return {};
    w = in->spec().width;
    h = in->spec().height;
    nch = in->spec().nchannels;
    std::vector<T> data(std::size_t(w) * std::size_t(h) * std::size_t(nch));
    EXPECT_TRUE(in->read_image(0, 0, 0, nch, type, data.data())) << in->geterror();
    return data;
}

struct DepthStats {
    std::size_t invalid = 0;
    float min = kInf, max = 0;
};

DepthStats depth_stats(const EPix& e) {
    DepthStats s;
    for (float d : e.depth.pixels()) {
        if (!std::isfinite(d)) {
            ++s.invalid;
            continue;
        }
        s.min = std::min(s.min, d);
        s.max = std::max(s.max, d);
    }
    return s;
}

LoadOptions depth_options(const fs::path& depth, double scale) {
    LoadOptions o;
    o.depth_path = depth;
    o.depth_encoding.scale = scale;
    o.fov_deg = 60.0;
    return o;
}

/// Expects `f` to throw exactly `E` (not a subclass) whose message contains `needle`.
template <class E, class F>
void expect_error(F&& f, const std::string& needle) {
    try {
        f();
        ADD_FAILURE() << "no exception; expected one containing \"" << needle << "\"";
    } catch (const E& e) {
        EXPECT_EQ(typeid(e), typeid(E)) << e.what();
        EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "wrong exception type: " << e.what();
    }
}

} // namespace

// --- real RGB-D frames ---------------------------------------------------------------------

TEST(ImageDepthImport, TumFrameWithOpen3dIntrinsics) {
    CAPRICCIO_REQUIRE_DATA("rgbd/open3d-testdata/other_formats/TUM_depth.png");
    const fs::path dir = data_root / "rgbd/open3d-testdata";
    const fs::path colour = dir / "other_formats/TUM_color.png";
    const fs::path depth = dir / "other_formats/TUM_depth.png";
    const fs::path intrinsics = dir / "camera_primesense.json";

    const CameraIntrinsicsCv k = io::read_intrinsics_json(intrinsics, 640, 480);
    EXPECT_EQ(k.fx, 525.0);
    EXPECT_EQ(k.fy, 525.0);
    EXPECT_EQ(k.cx, 319.5);
    EXPECT_EQ(k.cy, 239.5);

    LoadOptions o;
    o.depth_path = depth;
    o.depth_encoding.scale = 1.0 / 5000.0;
    o.camera_sidecar = intrinsics;
    const LoadResult r = io::import_image_with_depth(colour, o);
    const EPix& e = r.epix;
    ASSERT_EQ(e.width(), 640);
    ASSERT_EQ(e.height(), 480);
    EXPECT_EQ(r.report.format, "image+depth");
    EXPECT_TRUE(r.report.has_depth);
    EXPECT_TRUE(r.report.has_camera);
    EXPECT_EQ(r.report.camera_source, "sidecar " + intrinsics.string());
    EXPECT_EQ(e.units, (SceneUnits{1.0, 'Z'}));
    EXPECT_NE(e.source.find("scale 0.0002"), std::string::npos) << e.source;
    EXPECT_EQ(r.report.channels, (std::vector<std::string>{"TUM_color.png:R", "TUM_color.png:G",
                                                           "TUM_color.png:B", "TUM_depth.png:Y"}));

    // SOURCE.txt: range 1.46-9.33 m, 58,950 zero (invalid) pixels; raw 7320..46655 exactly.
    const DepthStats s = depth_stats(e);
    EXPECT_EQ(s.invalid, 58950u);
    EXPECT_NEAR(s.min, 1.46, 0.01);
    EXPECT_NEAR(s.max, 9.33, 0.01);
    EXPECT_FLOAT_EQ(s.min, 1.464f);
    EXPECT_FLOAT_EQ(s.max, 9.331f);

    // Depth is the integer raw value / 5000, not OpenImageIO's normalised float.
    int w = 0, h = 0, nch = 0;
    const auto raw = read_raw<std::uint16_t>(depth, OIIO::TypeDesc::UINT16, w, h, nch);
    ASSERT_EQ(raw.size(), 640u * 480u);
    for (std::size_t i = 0; i < raw.size(); i += 997) {
        const float d = e.depth.pixels()[i];
        if (raw[i] == 0)
            EXPECT_EQ(d, kInf);
        else
            EXPECT_FLOAT_EQ(d, float(raw[i] * (1.0 / 5000.0)));
    }

    // Unprojection follows OpenCV: x = (u - cx)·d / fx with u the integer pixel index.
    for (const auto& [i, j] : {std::pair{0, 0}, {320, 240}, {639, 479}, {100, 400}, {500, 37}}) {
        const double d = e.depth.at(i, j);
        if (!std::isfinite(d))
            continue;
        const glm::dvec3 p = e.camera.camera_point({i + 0.5, j + 0.5}, d);
        EXPECT_NEAR(p.x, (i - 319.5) * d / 525.0, 1e-9);
        EXPECT_NEAR(p.y, -(j - 239.5) * d / 525.0, 1e-9);
        EXPECT_NEAR(p.z, d, 1e-9);
    }

    // sRGB colour decoded to linear; one material on every pixel with depth.
    const auto rgb = read_raw<std::uint8_t>(colour, OIIO::TypeDesc::UINT8, w, h, nch);
    ASSERT_EQ(nch, 3);
    for (std::size_t i = 0; i < e.colour.size(); i += 1231) {
        const Rgba c = e.colour.pixels()[i];
        EXPECT_FLOAT_EQ(c.r, srgb_to_linear(float(rgb[3 * i]) / 255.0f));
        EXPECT_FLOAT_EQ(c.b, srgb_to_linear(float(rgb[3 * i + 2]) / 255.0f));
        EXPECT_EQ(c.a, 1.0f);
    }
    ASSERT_EQ(e.materials.size(), 1u);
    EXPECT_EQ(e.materials.entry(1).name, "Surface");
    for (std::size_t i = 0; i < e.material.size(); ++i)
        ASSERT_EQ(e.material.pixels()[i], std::isfinite(e.depth.pixels()[i]) ? 1u : 0u);
}

TEST(ImageDepthImport, RedwoodFrameInMillimetres) {
    CAPRICCIO_REQUIRE_DATA("rgbd/open3d-testdata/redwood/depth/00000.png");
    const fs::path dir = data_root / "rgbd/open3d-testdata/redwood";
    LoadOptions o;
    o.depth_path = dir / "depth/00000.png";
    o.depth_encoding.scale = 1.0 / 1000.0;
    o.intrinsics = CameraIntrinsicsCv{525, 525, 319.5, 239.5};
    const LoadResult r = io::import_image_with_depth(dir / "color/00000.jpg", o);
    EXPECT_EQ(r.report.camera_source, "intrinsics");
    // SOURCE.txt: range 0.95-2.70 m (truncated: raw 955..2702 mm), 40,071 invalid pixels.
    const DepthStats s = depth_stats(r.epix);
    EXPECT_EQ(s.invalid, 40071u);
    EXPECT_NEAR(s.min, 0.95, 0.01);
    EXPECT_NEAR(s.max, 2.70, 0.01);
    EXPECT_FLOAT_EQ(s.min, 0.955f);
    EXPECT_FLOAT_EQ(s.max, 2.702f);
    EXPECT_TRUE(r.report.warnings.empty()) << r.report.warnings.front();
    EXPECT_NO_THROW(r.epix.validate("redwood"));
}

// --- synthetic files -----------------------------------------------------------------------

TEST(ImageDepthImport, SixteenBitPngDepthIsRawTimesScale) {
    const fs::path dir = test::scratch_dir("idi-png16");
    write_rgb8(dir / "c.png", 8, 6);
    const auto raw = [](int x, int y) -> std::uint16_t {
        if (x == 1 && y == 1)
            return 0;
        if (x == 2 && y == 1)
            return 65535;
        return std::uint16_t(1000 + 37 * x + 1001 * y);
    };
    write_depth16(dir / "d.png", 8, 6, raw);
    const LoadResult r =
        io::import_image_with_depth(dir / "c.png", depth_options(dir / "d.png", 0.001));
    for (int y = 0; y < 6; ++y)
        for (int x = 0; x < 8; ++x) {
            if (x == 1 && y == 1)
                EXPECT_EQ(r.epix.depth.at(x, y), kInf);
            else
                EXPECT_FLOAT_EQ(r.epix.depth.at(x, y), float(raw(x, y) * 0.001));
        }
    EXPECT_FLOAT_EQ(r.epix.depth.at(2, 1), 65.535f);
    EXPECT_EQ(r.report.camera_source, "--fov");
    EXPECT_NE(r.epix.source.find("d.png scale 0.001"), std::string::npos) << r.epix.source;

    // A chosen invalid raw value: 65535 is no surface, 0 becomes a surface at zero → warned.
    LoadOptions o = depth_options(dir / "d.png", 0.001);
    o.depth_encoding.invalid_raw = 65535;
    const LoadResult r2 = io::import_image_with_depth(dir / "c.png", o);
    EXPECT_EQ(r2.epix.depth.at(2, 1), kInf);
    EXPECT_EQ(r2.epix.depth.at(1, 1), kInf);
    EXPECT_EQ(r2.report.warnings.size(), 1u);
}

TEST(ImageDepthImport, EightBitColourIsDecodedFromSrgb) {
    const fs::path dir = test::scratch_dir("idi-srgb");
    write_rgb8(dir / "c.png", 4, 3, 128, 0, 255);
    write_depth16(dir / "d.png", 4, 3, [](int, int) { return std::uint16_t(2000); });
    const EPix e =
        io::import_image_with_depth(dir / "c.png", depth_options(dir / "d.png", 0.001)).epix;
    const Rgba c = e.colour.at(2, 1);
    EXPECT_FLOAT_EQ(c.r, srgb_to_linear(128.0f / 255.0f));
    EXPECT_NEAR(c.r, 0.2158605f, 1e-6);
    EXPECT_EQ(c.g, 0.0f);
    EXPECT_FLOAT_EQ(c.b, 1.0f);
    EXPECT_EQ(c.a, 1.0f);

    // Straight alpha in the PNG: decode, then premultiply in linear.
    write_image(dir / "ca.png", 4, 3, OIIO::TypeDesc::UINT8,
                std::vector<std::uint8_t>(4 * 3 * 4, 128), {"R", "G", "B", "A"});
    const EPix ea =
        io::import_image_with_depth(dir / "ca.png", depth_options(dir / "d.png", 0.001)).epix;
    EXPECT_FLOAT_EQ(ea.colour.at(0, 0).a, 128.0f / 255.0f);
    EXPECT_FLOAT_EQ(ea.colour.at(0, 0).r, srgb_to_linear(128.0f / 255.0f) * 128.0f / 255.0f);

    // 16-bit grey: replicated, decoded from sRGB.
    write_depth16(dir / "grey.png", 4, 3, [](int, int) { return std::uint16_t(32768); });
    const EPix eg =
        io::import_image_with_depth(dir / "grey.png", depth_options(dir / "d.png", 0.001)).epix;
    const float g = srgb_to_linear(float(32768.0 / 65535.0));
    EXPECT_FLOAT_EQ(eg.colour.at(3, 2).r, g);
    EXPECT_FLOAT_EQ(eg.colour.at(3, 2).g, g);
    EXPECT_FLOAT_EQ(eg.colour.at(3, 2).b, g);
}

TEST(ImageDepthImport, FloatColourIsAlreadyLinear) {
    const fs::path dir = test::scratch_dir("idi-float");
    write_image(dir / "c.tif", 4, 3, OIIO::TypeDesc::FLOAT, std::vector<float>(4 * 3 * 3, 0.5f),
                {"R", "G", "B"});
    write_image(dir / "d.tif", 4, 3, OIIO::TypeDesc::FLOAT, std::vector<float>(4 * 3, 2.5f), {"Y"});
    const EPix e =
        io::import_image_with_depth(dir / "c.tif", depth_options(dir / "d.tif", 2.0)).epix;
    EXPECT_EQ(e.colour.at(1, 1), (Rgba{0.5f, 0.5f, 0.5f, 1.0f}));
    EXPECT_FLOAT_EQ(e.depth.at(1, 1), 5.0f);

    // OpenEXR colour is premultiplied already; a TIFF with unassociated alpha is premultiplied.
    write_image(dir / "c.exr", 4, 3, OIIO::TypeDesc::HALF, std::vector<float>(4 * 3 * 4, 0.5f),
                {"R", "G", "B", "A"});
    const EPix ex =
        io::import_image_with_depth(dir / "c.exr", depth_options(dir / "d.tif", 1.0)).epix;
    EXPECT_EQ(ex.colour.at(3, 2), (Rgba{0.5f, 0.5f, 0.5f, 0.5f}));
    write_image(dir / "ca.tif", 4, 3, OIIO::TypeDesc::FLOAT, std::vector<float>(4 * 3 * 4, 0.5f),
                {"R", "G", "B", "A"});
    const EPix et =
        io::import_image_with_depth(dir / "ca.tif", depth_options(dir / "d.tif", 1.0)).epix;
    EXPECT_EQ(et.colour.at(3, 2), (Rgba{0.25f, 0.25f, 0.25f, 0.5f}));
}

TEST(ImageDepthImport, PfmDepthRowsAreStoredBottomUp) {
    // Written byte by byte: a greyscale PFM, little-endian (negative scale), bottom row first.
    const fs::path dir = test::scratch_dir("idi-pfm");
    const std::vector<float> bottom_up{1, 2, 3, 4, 5, 6}; // 3x2: bottom row 1 2 3, top 4 5 6
    {
        std::ofstream f(dir / "d.pfm", std::ios::binary);
        f << "Pf\n3 2\n-1.0\n";
        f.write(reinterpret_cast<const char*>(bottom_up.data()),
                std::streamsize(bottom_up.size() * sizeof(float)));
    }
    write_rgb8(dir / "c.png", 3, 2);
    const EPix e =
        io::import_image_with_depth(dir / "c.png", depth_options(dir / "d.pfm", 0.5)).epix;
    EXPECT_FLOAT_EQ(e.depth.at(0, 0), 2.0f);
    EXPECT_FLOAT_EQ(e.depth.at(2, 0), 3.0f);
    EXPECT_FLOAT_EQ(e.depth.at(0, 1), 0.5f);
}

TEST(ImageDepthImport, NormalisedEightBitDepthBothPolarities) {
    const fs::path dir = test::scratch_dir("idi-norm8");
    write_rgb8(dir / "c.png", 4, 1);
    write_image(dir / "d.png", 4, 1, OIIO::TypeDesc::UINT8,
                std::vector<std::uint8_t>{0, 51, 255, 102}, {"Y"});
    LoadOptions o = depth_options(dir / "d.png", 1.0);
    o.depth_encoding.near = 2.0;
    o.depth_encoding.far = 10.0;
    o.depth_encoding.near_is_white = true;
    EPix e = io::import_image_with_depth(dir / "c.png", o).epix;
    EXPECT_EQ(e.depth.at(0, 0), kInf); // raw 0 is the default invalid value
    EXPECT_FLOAT_EQ(e.depth.at(1, 0), 8.4f);
    EXPECT_FLOAT_EQ(e.depth.at(2, 0), 2.0f);
    EXPECT_FLOAT_EQ(e.depth.at(3, 0), 6.8f);

    o.depth_encoding.near_is_white = false;
    o.depth_encoding.invalid_raw = -1; // no raw value is invalid: black is the near plane
    e = io::import_image_with_depth(dir / "c.png", o).epix;
    EXPECT_FLOAT_EQ(e.depth.at(0, 0), 2.0f);
    EXPECT_FLOAT_EQ(e.depth.at(1, 0), 3.6f);
    EXPECT_FLOAT_EQ(e.depth.at(2, 0), 10.0f);
    EXPECT_FLOAT_EQ(e.depth.at(3, 0), 5.2f);

    // 16-bit normalised: raw / 65535.
    write_depth16(dir / "d16.png", 4, 1, [](int x, int) { return std::uint16_t(x * 21845); });
    o.depth_path = dir / "d16.png";
    o.depth_encoding.near_is_white = true;
    e = io::import_image_with_depth(dir / "c.png", o).epix;
    EXPECT_FLOAT_EQ(e.depth.at(1, 0), 10.0f - 8.0f / 3.0f);
    EXPECT_FLOAT_EQ(e.depth.at(3, 0), 2.0f);

    // An 8-bit image cannot be metric; near without far is a parameter error.
    LoadOptions metric = depth_options(dir / "d.png", 0.01);
    expect_error<FormatError>([&] { io::import_image_with_depth(dir / "c.png", metric); },
                              "--depth-near and --depth-far");
    metric.depth_encoding.near = 1.0;
    expect_error<ParameterError>([&] { io::import_image_with_depth(dir / "c.png", metric); },
                                 "--depth-far");
    metric.depth_encoding.far = 0.5;
    expect_error<ParameterError>([&] { io::import_image_with_depth(dir / "c.png", metric); },
                                 "near < far");
}

TEST(ImageDepthImport, RadialExrDepthBecomesPlanar) {
    const fs::path dir = test::scratch_dir("idi-radial");
    const int w = 16, h = 12;
    const double fov = 60.0, plane_z = 5.0;
    // A wall facing the camera at planar depth 5: the distance from the eye grows off-axis.
    const double f = 0.5 * w / std::tan(0.5 * fov * M_PI / 180.0);
    std::vector<float> radial;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double dx = (x + 0.5 - 0.5 * w) / f, dy = (y + 0.5 - 0.5 * h) / f;
            radial.push_back(float(plane_z * std::sqrt(1 + dx * dx + dy * dy)));
        }
    write_image(dir / "d.exr", w, h, OIIO::TypeDesc::FLOAT, radial, {"Z"});
    write_rgb8(dir / "c.png", w, h);
    LoadOptions o = depth_options(dir / "d.exr", 1.0);
    o.fov_deg = fov;
    o.depth_encoding.radial = true;
    const LoadResult r = io::import_image_with_depth(dir / "c.png", o);
    EXPECT_EQ(r.report.channels.back(), "d.exr:Z");
    EXPECT_NE(r.epix.source.find("radial"), std::string::npos);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            EXPECT_NEAR(r.epix.depth.at(x, y), plane_z, 1e-5);
            // The world has Z up: a point above the image centre is above the camera.
            if (y < h / 2) {
                EXPECT_GT(r.epix.camera.pixel_centre_world(x, y, plane_z).z, 0.0);
            }
        }
    EXPECT_GT(radial.front(), float(plane_z) * 1.1f); // the corner really is off-axis

    // Without `radial` the same file is taken as planar.
    o.depth_encoding.radial = false;
    const EPix planar = io::import_image_with_depth(dir / "c.png", o).epix;
    EXPECT_FLOAT_EQ(planar.depth.at(0, 0), radial.front());
}

TEST(ImageDepthImport, IdMaskColoursBecomeMaterialsAndEdgesTakeANeighbour) {
    const fs::path dir = test::scratch_dir("idi-mask");
    const int w = 100, h = 80; // 8000 pixels: colours on fewer than 8 are edges
    using C = std::array<std::uint8_t, 3>;
    const C red{255, 0, 0}, green{0, 255, 0}, black{0, 0, 0};
    std::vector<C> px(std::size_t(w * h));
    const auto at = [&](int x, int y) -> C& { return px[std::size_t(y * w + x)]; };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            at(x, y) = x < 40 ? red : x < 70 ? green : black;
    // Anti-aliased edges: a column of 5 blends on the red|green border, a 3×3 block of three
    // blends on the green|black border (its centre has no flat neighbour), one JPEG-like speck
    // inside red.
    for (int y = 10; y < 15; ++y)
        at(40, y) = {128, 128, 0};
    for (int y = 50; y < 53; ++y) {
        at(69, y) = {0, 190, 0};
        at(70, y) = {0, 128, 0};
        at(71, y) = {0, 64, 0};
    }
    at(20, 60) = {250, 3, 2};
    std::vector<std::uint8_t> flat;
    for (const C& c : px)
        flat.insert(flat.end(), c.begin(), c.end());
    write_image(dir / "mask.png", w, h, OIIO::TypeDesc::UINT8, flat, {"R", "G", "B"});
    write_rgb8(dir / "c.png", w, h);
    write_depth16(dir / "d.png", w, h, [](int x, int) { return std::uint16_t(x == 0 ? 0 : 1500); });

    LoadOptions o = depth_options(dir / "d.png", 0.001);
    o.id_mask_path = dir / "mask.png";
    const LoadResult r = io::import_image_with_depth(dir / "c.png", o);
    const EPix& e = r.epix;
    ASSERT_EQ(e.materials.size(), 3u);
    EXPECT_EQ(e.materials.entry(1).name, "#FF0000");
    EXPECT_EQ(e.materials.entry(2).name, "#00FF00");
    EXPECT_EQ(e.materials.entry(3).name, "#000000");
    EXPECT_EQ(e.materials.entry(1).display_colour, (Rgb{1, 0, 0}));
    EXPECT_EQ(e.materials.entry(3).display_colour, (Rgb{0, 0, 0}));
    EXPECT_NE(r.epix.source.find("3 materials"), std::string::npos) << r.epix.source;
    ASSERT_EQ(r.report.warnings.size(), 1u);
    EXPECT_NE(r.report.warnings[0].find("15 pixels in 5 colours"), std::string::npos)
        << r.report.warnings[0];

    const auto id_of = [&](const C& c) -> std::uint32_t {
        return c == red ? 1 : c == green ? 2 : c == black ? 3 : 0;
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::uint32_t id = e.material.at(x, y);
            const std::uint32_t flat_id = id_of(at(x, y));
            if (flat_id != 0) {
                ASSERT_EQ(id, flat_id) << x << "," << y; // flat colours, with or without depth
                continue;
            }
            // An edge pixel has the id of a flat pixel nearby.
            bool neighbour = false;
            for (int dy = -2; dy <= 2; ++dy)
                for (int dx = -2; dx <= 2; ++dx)
                    neighbour |=
                        e.material.contains(x + dx, y + dy) && id_of(at(x + dx, y + dy)) == id;
            EXPECT_TRUE(neighbour) << "edge pixel " << x << "," << y << " got id " << id;
        }
    EXPECT_EQ(e.material.at(20, 60), 1u); // the speck, all red around it
    EXPECT_EQ(e.material.at(40, 10), 2u); // 4 green against 3 red neighbours
    EXPECT_EQ(e.material.at(40, 12), 1u); // 3 : 3, the smaller id
    EXPECT_EQ(e.material.at(69, 51), 2u); // 3 green neighbours, the rest edges
    EXPECT_EQ(e.material.at(71, 51), 3u);
    EXPECT_EQ(e.material.at(70, 51), 3u); // filled in the second layer: 5 black, 3 green
}

TEST(ImageDepthImport, IdMaskAlphaZeroIsNoMaterial) {
    const fs::path dir = test::scratch_dir("idi-mask-alpha");
    std::vector<std::uint8_t> px;
    for (int i = 0; i < 4 * 2; ++i)
        px.insert(px.end(), {10, 20, 30, std::uint8_t(i < 4 ? 255 : 0)});
    write_image(dir / "mask.png", 4, 2, OIIO::TypeDesc::UINT8, px, {"R", "G", "B", "A"});
    write_rgb8(dir / "c.png", 4, 2);
    write_depth16(dir / "d.png", 4, 2, [](int, int) { return std::uint16_t(1000); });
    LoadOptions o = depth_options(dir / "d.png", 0.001);
    o.id_mask_path = dir / "mask.png";
    const EPix e = io::import_image_with_depth(dir / "c.png", o).epix;
    ASSERT_EQ(e.materials.size(), 1u);
    EXPECT_EQ(e.materials.entry(1).name, "#0A141E");
    EXPECT_EQ(e.material.at(3, 0), 1u);
    EXPECT_EQ(e.material.at(0, 1), 0u);
}

TEST(ImageDepthImport, LenientWithoutDepthLoadsWithoutSurfaces) {
    const fs::path dir = test::scratch_dir("idi-lenient");
    write_rgb8(dir / "c.png", 4, 3);
    LoadOptions o;
    o.strict = false;
    const LoadResult r = io::import_image_with_depth(dir / "c.png", o);
    EXPECT_FALSE(r.report.has_depth);
    EXPECT_FALSE(r.report.has_camera);
    EXPECT_EQ(r.report.camera_source, "default");
    for (float d : r.epix.depth.pixels())
        EXPECT_EQ(d, kInf);
    for (std::uint32_t id : r.epix.material.pixels())
        EXPECT_EQ(id, 0u);
}

TEST(ImageDepthImport, IntrinsicsSidecarBesideTheImageIsUsed) {
    const fs::path dir = test::scratch_dir("idi-beside");
    write_rgb8(dir / "shot.png", 4, 3);
    write_depth16(dir / "d.png", 4, 3, [](int, int) { return std::uint16_t(1000); });
    std::ofstream(dir / "shot.camera.json")
        << R"({"width": 4, "height": 3, "intrinsic_matrix": [3, 0, 0, 0, 4, 0, 1.5, 1, 1]})";
    LoadOptions o;
    o.depth_path = dir / "d.png";
    const LoadResult r = io::import_image_with_depth(dir / "shot.png", o);
    EXPECT_EQ(r.report.camera_source, "sidecar " + (dir / "shot.camera.json").string());
    EXPECT_EQ(r.epix.camera.intrinsics(), (Intrinsics{3, 4, 2.0, 1.5}));
}

// --- bad input -----------------------------------------------------------------------------

TEST(ImageDepthImport, BadInputGivesOneClearError) {
    const fs::path dir = test::scratch_dir("idi-bad");
    write_rgb8(dir / "c.png", 8, 6);
    write_depth16(dir / "small.png", 4, 3, [](int, int) { return std::uint16_t(1000); });
    write_depth16(dir / "d.png", 8, 6, [](int, int) { return std::uint16_t(1000); });
    std::ofstream(dir / "text.png") << "this is not an image\n";

    expect_error<FormatError>(
        [&] { io::import_image_with_depth(dir / "c.png", depth_options(dir / "small.png", 1e-3)); },
        "depth image is 4x3 but the colour image is 8x6");
    expect_error<FileError>(
        [&] { io::import_image_with_depth(dir / "c.png", depth_options(dir / "none.png", 1e-3)); },
        "no such file");
    expect_error<FormatError>(
        [&] { io::import_image_with_depth(dir / "c.png", depth_options(dir / "text.png", 1e-3)); },
        "not an image");
    expect_error<FileError>(
        [&] {
            io::import_image_with_depth(dir / "nothing.png", depth_options(dir / "d.png", 1e-3));
        },
        "no such file");
    expect_error<FormatError>([&] { io::import_image_with_depth(dir / "c.png", LoadOptions{}); },
                              "--depth");
    expect_error<ParameterError>(
        [&] { io::import_image_with_depth(dir / "c.png", depth_options(dir / "d.png", -1.0)); },
        "--depth-scale");

    // A truncated depth PNG (noise, so that its pixel data is large) fails when its header or
    // its pixels are read, not with a crash.
    write_rgb8(dir / "c64.png", 64, 48);
    write_depth16(dir / "noisy.png", 64, 48, [](int x, int y) {
        return std::uint16_t((x * 7919 + y * 104729) * 2654435761u >> 16);
    });
    std::ifstream in(dir / "noisy.png", std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), {}};
    for (const std::size_t keep : {bytes.size() / 2, std::size_t(60)}) {
        std::ofstream(dir / "cut.png", std::ios::binary) << bytes.substr(0, keep);
        try {
            io::import_image_with_depth(dir / "c64.png", depth_options(dir / "cut.png", 1e-3));
            ADD_FAILURE() << "a truncated PNG loaded";
        } catch (const FormatError& e) {
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        }
    }

    // The id mask must match too, and be an integer image with flat colours.
    LoadOptions o = depth_options(dir / "d.png", 1e-3);
    o.id_mask_path = dir / "small.png";
    expect_error<FormatError>([&] { io::import_image_with_depth(dir / "c.png", o); },
                              "id mask is 4x3 but the colour image is 8x6");
    write_image(dir / "fmask.exr", 8, 6, OIIO::TypeDesc::FLOAT, std::vector<float>(48, 0.5f),
                {"Y"});
    o.id_mask_path = dir / "fmask.exr";
    expect_error<FormatError>([&] { io::import_image_with_depth(dir / "c.png", o); },
                              "8- or 16-bit");
    write_rgb8(dir / "c2000.png", 50, 40);
    write_depth16(dir / "d2000.png", 50, 40, [](int, int) { return std::uint16_t(1000); });
    write_depth16(dir / "noise2000.png", 50, 40,
                  [](int x, int y) { return std::uint16_t(x + 50 * y); });
    o.depth_path = dir / "d2000.png";
    o.id_mask_path = dir / "noise2000.png";
    expect_error<FormatError>([&] { io::import_image_with_depth(dir / "c2000.png", o); },
                              "flat colours");
}

TEST(ImageDepthImport, ImagesBeyondTheLimitAreRejectedBeforeReading) {
    const fs::path dir = test::scratch_dir("idi-limit");
    write_image(dir / "wide.png", 40000, 1, OIIO::TypeDesc::UINT8,
                std::vector<std::uint8_t>(40000, 7), {"Y"});
    write_rgb8(dir / "c.png", 4, 3);
    EXPECT_THROW(io::import_image_with_depth(dir / "wide.png", depth_options(dir / "wide.png", 1)),
                 LimitError);
    EXPECT_THROW(io::import_image_with_depth(dir / "c.png", depth_options(dir / "wide.png", 1)),
                 LimitError);
}

TEST(IntrinsicsJson, MalformedOrMismatchedFilesAreFormatErrors) {
    const fs::path dir = test::scratch_dir("idi-json");
    const auto write = [&](const char* name, const std::string& text) {
        std::ofstream(dir / name) << text;
        return dir / name;
    };
    const fs::path good = write("good.json", R"({"width": 640, "height": 480,
                         "intrinsic_matrix": [525.0, 0, 0, 0, 525.0, 0, 319.5, 239.5, 1]})");
    const CameraIntrinsicsCv k = io::read_intrinsics_json(good, 640, 480);
    EXPECT_EQ(k.cx, 319.5);
    EXPECT_TRUE(io::is_intrinsics_json(good));

    expect_error<FormatError>([&] { io::read_intrinsics_json(good, 320, 240); },
                              "intrinsics are for a 640x480 image but the image is 320x240");
    expect_error<FormatError>(
        [&] { io::read_intrinsics_json(write("broken.json", R"({"width": 640,)"), 640, 480); },
        "not valid JSON");
    expect_error<FormatError>(
        [&] { io::read_intrinsics_json(write("array.json", "[1, 2, 3]"), 640, 480); },
        "must be an object");
    expect_error<FormatError>(
        [&] {
            io::read_intrinsics_json(write("short.json", R"({"width": 640, "height": 480,
                                                            "intrinsic_matrix": [1, 2]})"),
                                     640, 480);
        },
        "9 numbers");
    expect_error<FormatError>(
        [&] {
            io::read_intrinsics_json(write("rowmajor.json", R"({"width": 640, "height": 480,
                       "intrinsic_matrix": [525, 0, 319.5, 0, 525, 239.5, 0, 0, 1]})"),
                                     640, 480);
        },
        "row-major");
    expect_error<FormatError>(
        [&] {
            io::read_intrinsics_json(write("nosize.json", R"({"intrinsic_matrix": [1]})"), 640,
                                     480);
        },
        "\"width\"");
    expect_error<FileError>([&] { io::read_intrinsics_json(dir / "absent.json", 640, 480); },
                            "no such file");
    EXPECT_FALSE(io::is_intrinsics_json(dir / "broken.json"));
    EXPECT_FALSE(io::is_intrinsics_json(dir / "absent.json"));

    // Through the importer: the sidecar must fit the image.
    write_rgb8(dir / "c.png", 8, 6);
    write_depth16(dir / "d.png", 8, 6, [](int, int) { return std::uint16_t(1000); });
    LoadOptions o = depth_options(dir / "d.png", 1e-3);
    o.camera_sidecar = good;
    expect_error<FormatError>([&] { io::import_image_with_depth(dir / "c.png", o); },
                              "the image is 8x6");
    o.camera_sidecar = dir / "broken.json";
    expect_error<FormatError>([&] { io::import_image_with_depth(dir / "c.png", o); },
                              "not valid JSON");
}
