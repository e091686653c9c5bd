// Exports: PNG and TIFF at 8 and 16 bits in sRGB, JPEG, EXR with depth and materials, and
// layered OpenRaster, each with the print resolution; checked by reading the files back.
#include "capriccio/core/error.h"
#include "capriccio/document/document_export.h"
#include "capriccio/io/epix_file.h"
#include "effect_test_support.h"
#include "io/zip_archive.h"
#include "test_support.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

using namespace capriccio;

namespace {

std::unique_ptr<Document> painted() {
    auto d = test::sample_document("boxes", 120, 80);
    Operation op;
    op.kind = OperationKind::Stroke;
    op.colour.flat = {0.9f, 0.2f, 0.1f, 1};
    op.brush = {.radius = 6, .hardness = 1};
    op.samples = {{.x = 10, .y = 40}, {.x = 110, .y = 40}};
    d->apply(op);
    Operation cp;
    cp.kind = OperationKind::Checkpoint;
    cp.name = "red <line>";
    d->apply(cp);
    return d;
}

OIIO::ImageSpec spec_of(const std::filesystem::path& p) {
    auto in = OIIO::ImageInput::open(p.string());
    EXPECT_TRUE(in) << p;
    return in ? in->spec() : OIIO::ImageSpec();
}

} // namespace

TEST(DocumentExport, PicturesHaveTheirBitDepthResolutionAndSrgbValues) {
    const auto dir = test::scratch_dir("export");
    auto d = painted();
    struct Case {
        std::string file;
        int bits;
        OIIO::TypeDesc type;
    };
    const Case cases[] = {{"a.png", 8, OIIO::TypeDesc::UINT8},
                          {"b.png", 16, OIIO::TypeDesc::UINT16},
                          {"c.tif", 8, OIIO::TypeDesc::UINT8},
                          {"d.tiff", 16, OIIO::TypeDesc::UINT16},
                          {"e.jpg", 8, OIIO::TypeDesc::UINT8}};
    const Rgba p = d->canvas().at(60, 40); // opaque, painted
    ASSERT_NEAR(p.a, 1.0f, 1e-6f);
    for (const Case& c : cases) {
        export_document(*d, dir / c.file, {.bits = c.bits, .dpi = 240});
        const OIIO::ImageSpec s = spec_of(dir / c.file);
        EXPECT_EQ(s.width, 120);
        EXPECT_EQ(s.height, 80);
        EXPECT_EQ(s.nchannels, 3) << c.file;
        EXPECT_EQ(s.format, c.type) << c.file;
        EXPECT_NEAR(s.get_float_attribute("XResolution"), 240.0f, 0.5f) << c.file;
        EXPECT_NEAR(s.get_float_attribute("YResolution"), 240.0f, 0.5f) << c.file;
        if (c.file.ends_with(".jpg"))
            continue;
        // The stored value is the sRGB encoding of the linear canvas, to the last step.
        auto in = OIIO::ImageInput::open((dir / c.file).string());
        std::vector<float> px(std::size_t(120 * 80 * 3));
        ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, px.data()));
        const float step = c.bits == 16 ? 1.0f / 65535 : 1.0f / 255;
        EXPECT_NEAR(px[(40 * 120 + 60) * 3 + 0], linear_to_srgb(p.r), step) << c.file;
        EXPECT_NEAR(px[(40 * 120 + 60) * 3 + 1], linear_to_srgb(p.g), step) << c.file;
    }
    export_document(*d, dir / "alpha.png", {.bits = 16, .keep_alpha = true});
    EXPECT_EQ(spec_of(dir / "alpha.png").nchannels, 4);
    EXPECT_THROW(export_document(*d, dir / "x.jpg", {.bits = 16}), ParameterError);
    EXPECT_THROW(export_document(*d, dir / "x.bmpx"), ParameterError);
    EXPECT_THROW(export_document(*d, dir / "x.png", {.bits = 12}), ParameterError);
    EXPECT_FALSE(std::filesystem::exists(dir / "x.jpg"));
}

TEST(DocumentExport, ExrKeepsTheLinearCanvasDepthAndMaterials) {
    const auto dir = test::scratch_dir("export-exr");
    auto d = painted();
    export_document(*d, dir / "m.exr");
    const EPix e = load_epix(dir / "m.exr");
    EXPECT_TRUE(e.colour == d->canvas());
    EXPECT_TRUE(e.depth == d->depth());
    EXPECT_TRUE(e.material == d->material());
    EXPECT_EQ(e.materials, d->materials());
}

TEST(DocumentExport, OpenRasterHasItsLayersStackAndResolution) {
    const auto dir = test::scratch_dir("export-ora");
    auto d = painted();
    const auto f = dir / "layers.ora";
    export_document(*d, f, {.dpi = 300});
    const io::ZipReader zip(f);
    EXPECT_EQ(zip.first_name(), "mimetype");
    EXPECT_EQ(zip.read_text("mimetype", 64), "image/openraster");
    const std::string stack = zip.read_text("stack.xml", 1 << 20);
    EXPECT_NE(stack.find("w=\"120\" h=\"80\""), std::string::npos) << stack;
    EXPECT_NE(stack.find("xres=\"300\" yres=\"300\""), std::string::npos) << stack;
    EXPECT_NE(stack.find("name=\"Checkpoint: red &lt;line&gt;\""), std::string::npos) << stack;
    std::size_t layers = 0;
    for (std::size_t at = 0; (at = stack.find("<layer ", at)) != std::string::npos; ++at) {
        ++layers;
        const std::size_t src = stack.find("src=\"", at) + 5;
        const std::string file = stack.substr(src, stack.find('"', src) - src);
        EXPECT_TRUE(zip.contains(file)) << file;
        const auto png = dir / "layer.png";
        zip.extract(file, png, 1 << 26);
        const OIIO::ImageSpec s = spec_of(png);
        EXPECT_EQ(s.width, 120);
        EXPECT_EQ(s.nchannels, 4) << file;
        EXPECT_NEAR(s.get_float_attribute("XResolution"), 300.0f, 0.5f);
    }
    EXPECT_EQ(layers, 3u) << "painting, one checkpoint, the input render";
    EXPECT_NE(stack.find("visibility=\"visible\""), std::string::npos);
    ASSERT_TRUE(zip.contains("mergedimage.png"));
    ASSERT_TRUE(zip.contains("Thumbnails/thumbnail.png"));
    zip.extract("Thumbnails/thumbnail.png", dir / "t.png", 1 << 26);
    EXPECT_LE(std::max(spec_of(dir / "t.png").width, spec_of(dir / "t.png").height), 256);
}
