// Resource limits on hostile files: sizes and channel counts are refused from the header, before
// any pixel buffer exists, by every importer path; a decompression bomb can expand only as far
// as the limits allow; the undo history stays inside its memory budget.
#include "capriccio/core/error.h"
#include "capriccio/core/pixel_budget.h"
#include "capriccio/document/document.h"
#include "capriccio/document/document_geometry.h"
#include "capriccio/io/load.h"
#include "capriccio/samples/sample_scenes.h"
#include "test_support.h"

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <vector>

#include <malloc.h>
#include <unistd.h>

#if defined(__SANITIZE_ADDRESS__)
#define CAPRICCIO_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CAPRICCIO_UNDER_ASAN 1
#endif
#endif

using namespace capriccio;
namespace fs = std::filesystem;

namespace {

/// Restores the process's pixel limit when the test is done.
struct PixelLimit {
    std::int64_t saved;
    explicit PixelLimit(std::int64_t pixels) : saved(set_image_pixel_limit(pixels)) {}
    ~PixelLimit() { set_image_pixel_limit(saved); }
};

/// Writes only the header of an image (the pixels never follow), as a hostile file would.
void write_header_only(const fs::path& p, const OIIO::ImageSpec& spec) {
    auto out = OIIO::ImageOutput::create(p.string());
    ASSERT_TRUE(out && out->open(p.string(), spec)) << OIIO::geterror();
    out.reset();
}

/// Writes a whole image of zeros, one scanline at a time (no buffer of the whole image).
void write_zeros(const fs::path& p, OIIO::ImageSpec spec) {
    auto out = OIIO::ImageOutput::create(p.string());
    ASSERT_TRUE(out && out->open(p.string(), spec)) << OIIO::geterror();
    const std::vector<float> row(std::size_t(spec.width) * std::size_t(spec.nchannels), 0.0f);
    for (int y = 0; y < spec.height; ++y)
        ASSERT_TRUE(out->write_scanline(y, 0, OIIO::TypeDesc::FLOAT, row.data()));
    ASSERT_TRUE(out->close());
}

std::string limit_message(const fs::path& p, const LoadOptions& options = {}) {
    try {
        (void)load(p, options);
    } catch (const LimitError& e) {
        return e.what();
    } catch (const Error& e) {
        return std::string("not a LimitError: ") + e.what();
    }
    return "accepted";
}

/// The process's resident memory (after returning freed pages to the system).
double resident_mib() {
    malloc_trim(0);
    std::ifstream statm("/proc/self/statm");
    std::size_t pages = 0, resident = 0;
    statm >> pages >> resident;
    return double(resident) * double(::sysconf(_SC_PAGESIZE)) / double(1 << 20);
}

} // namespace

TEST(ResourceLimits, AnExrWithHundredsOfChannelsIsRefusedFromItsHeader) {
    // 4096 × 4096 pixels is within the pixel limit; 300 float channels of it would be 20 GiB.
    const fs::path dir = test::scratch_dir("limits-channels");
    OIIO::ImageSpec spec(4096, 4096, 300, OIIO::TypeDesc::HALF);
    spec.channelnames.clear();
    for (int c = 0; c < 300; ++c)
        spec.channelnames.push_back("layer" + std::to_string(c) + ".Y");
    write_header_only(dir / "many.exr", spec);
    const std::string m = limit_message(dir / "many.exr");
    EXPECT_NE(m.find("300 channels"), std::string::npos) << m;
    EXPECT_NE(m.find("MiB of decoded pixels"), std::string::npos) << m;
}

TEST(ResourceLimits, AnAbsurdDataWindowIsRefusedFromTheHeader) {
    // A small display window with a data window of 30000 × 30000: the data window counts.
    const fs::path dir = test::scratch_dir("limits-window");
    OIIO::ImageSpec spec(30000, 30000, 1, OIIO::TypeDesc::HALF);
    spec.full_width = 64;
    spec.full_height = 40;
    write_header_only(dir / "window.exr", spec);
    const std::string m = limit_message(dir / "window.exr");
    EXPECT_NE(m.find("data window"), std::string::npos) << m;
    EXPECT_NE(m.find("beyond the limit"), std::string::npos) << m;
}

TEST(ResourceLimits, DecompressionBombsAreRefusedBeforeDecoding) {
    // Zeros compress a thousandfold and more: a file of some kilobytes that decodes to
    // gigabytes. Under a lowered limit (the same code path as the real one at 64 Mpx, at a size
    // a test can write), the importers refuse it from its header, whatever the format.
    const fs::path dir = test::scratch_dir("limits-bomb");
    const PixelLimit limit(1 << 20);
    OIIO::ImageSpec exr(1400, 1000, 4, OIIO::TypeDesc::HALF);
    exr.attribute("compression", "zip");
    write_zeros(dir / "bomb.exr", exr);
    const auto file_bytes = fs::file_size(dir / "bomb.exr");
    const double expansion = 1400.0 * 1000.0 * 4 * 4 / double(file_bytes);
    EXPECT_GT(expansion, 300.0) << "not a bomb: " << file_bytes << " bytes";
    std::string m = limit_message(dir / "bomb.exr");
    EXPECT_NE(m.find("1400x1000"), std::string::npos) << m;

    OIIO::ImageSpec png(1400, 1000, 3, OIIO::TypeDesc::UINT8);
    write_zeros(dir / "bomb.png", png);
    LoadOptions options;
    options.fov_deg = 50;
    options.depth_path = dir / "bomb.png";
    m = limit_message(dir / "bomb.png", options);
    EXPECT_NE(m.find("1400x1000"), std::string::npos) << m;
    EXPECT_NE(m.find("beyond the limit"), std::string::npos) << m;

    // Within the limit the same kind of file loads: the limit, not the format, refused it.
    OIIO::ImageSpec small(400, 300, 4, OIIO::TypeDesc::HALF);
    small.channelnames = {"R", "G", "B", "Z"};
    write_zeros(dir / "small.exr", small);
    LoadOptions lenient;
    lenient.strict = false;
    EXPECT_NO_THROW(load(dir / "small.exr", lenient));
}

TEST(ResourceLimits, ImagesWithTooManyChannelsAreRefusedByTheImageImporter) {
    // A TIFF of 64 × 64 pixels and 40 channels under a 4096-pixel limit (256 KiB of decoded
    // pixels): refused from its header, as an EXR would be.
    const fs::path dir = test::scratch_dir("limits-tiff");
    const PixelLimit limit(4096);
    OIIO::ImageSpec tiff(64, 64, 40, OIIO::TypeDesc::UINT8);
    write_zeros(dir / "many.tif", tiff);
    LoadOptions options;
    options.fov_deg = 50;
    options.depth_path = dir / "many.tif";
    const std::string m = limit_message(dir / "many.tif", options);
    EXPECT_NE(m.find("40 channels"), std::string::npos) << m;
}

TEST(ResourceLimits, ThePixelLimitCanBeLoweredButNotRaised) {
    const PixelLimit limit(kMaxImagePixels * 4);
    EXPECT_EQ(image_pixel_limit(), kMaxImagePixels);
    set_image_pixel_limit(100);
    EXPECT_THROW(check_image_size(11, 10, "x"), LimitError);
    EXPECT_NO_THROW(check_image_size(10, 10, "x"));
    EXPECT_THROW(check_decoded_size(10, 10, 17, "x"), LimitError); // 64 bytes a pixel: 16 floats
    EXPECT_NO_THROW(check_decoded_size(10, 10, 16, "x"));
    EXPECT_THROW(check_decoded_size(10, 10, -1, "x"), LimitError);
}

TEST(ResourceLimits, TheUndoHistoryStaysWithinItsBudgetWhateverTheSteps) {
    // Strokes, fills, checkpoints and undo/redo in a mixed order: after every step the history
    // holds at most the budget, the newest step can always be undone when it fits, and dropping
    // undo data never drops an operation from the record.
    const EPix e = render_sample_scene("boxes", {.width = 320, .height = 200});
    const std::size_t budget = 1 << 20; // 1 MiB: 16 canvas tiles
    Document doc(e, {.memory_budget = budget});
    int applied = 0;
    for (int i = 0; i < 40; ++i) {
        Operation op;
        if (i % 5 == 4) {
            op.kind = OperationKind::Fill;
            op.colour.flat = {0.02f * float(i), 0.4f, 0.3f, 1};
        } else if (i % 7 == 6) {
            op.kind = OperationKind::Checkpoint;
            op.name = "c" + std::to_string(i % 2);
        } else {
            op.brush.radius = 6.0f + float(i % 4) * 10.0f;
            op.samples = {{.x = float(i * 7 % 320), .y = 10}, {.x = float(i * 13 % 320), .y = 190}};
            op.colour.flat = {1, 0.01f * float(i), 0, 1};
        }
        doc.apply(op);
        ++applied;
        EXPECT_LE(doc.history_bytes(), budget) << "after step " << i;
        if (i % 3 == 2) {
            if (doc.undo()) {
                EXPECT_LE(doc.history_bytes(), budget);
            }
            if (doc.redo()) {
                EXPECT_LE(doc.history_bytes(), budget);
            }
        }
    }
    EXPECT_EQ(doc.operations().size(), std::size_t(applied));
    int undone = 0;
    while (doc.undo())
        ++undone;
    EXPECT_GT(undone, 0);
    EXPECT_LT(undone, applied) << "1 MiB cannot hold every step of this history";
}

TEST(ResourceLimits, AStepLargerThanTheBudgetIsAppliedButNotKept) {
    const EPix e = render_sample_scene("boxes", {.width = 512, .height = 256});
    Document doc(e, {.memory_budget = 256 * 1024}); // a whole-image fill keeps 2 MiB of tiles
    Operation fill;
    fill.kind = OperationKind::Fill;
    fill.colour.flat = {0.2f, 0.3f, 0.9f, 1};
    doc.apply(fill);
    EXPECT_EQ(doc.history_bytes(), 0u);
    EXPECT_FALSE(doc.can_undo());
    EXPECT_EQ(doc.operations().size(), 1u);
    EXPECT_NEAR(doc.canvas().at(10, 10).b, 0.9f, 0.05f) << "the fill happened";
}

TEST(ResourceLimits, A4kDocumentsResidentMemoryIsMeasured) {
    // The figure of docs/reliability.md: a 3840 × 2160 document with its geometry, after a
    // whole-image fill (whose undo tiles are history). The bound is the planes' own bytes with
    // a quarter more for the allocator and the rest of the process.
#ifdef CAPRICCIO_UNDER_ASAN
    GTEST_SKIP() << "resident memory under AddressSanitizer is the sanitizer's, not ours";
#endif
    const double base = resident_mib();
    EPix input = render_sample_scene("city", {.width = 3840, .height = 2160});
    const double with_input = resident_mib();
    const std::size_t pixels = input.colour.size();
    // Input: colour 16 B, depth 4, material 4, normal 12 when present, object 4 when present.
    const double input_bytes =
        double(pixels) * (24.0 + (input.normal ? 12.0 : 0.0) + (input.object ? 4.0 : 0.0));
    Document doc(std::move(input));
    attach_geometry(doc);
    const double with_document = resident_mib();
    Operation fill;
    fill.kind = OperationKind::Fill;
    fill.colour.flat = {0.8f, 0.7f, 0.5f, 1};
    doc.apply(fill);
    const double after_fill = resident_mib();
    std::cout << "4K document resident memory (MiB): input EPix " << with_input - base
              << ", with document and geometry " << with_document - base << ", after a fill "
              << after_fill - base << " (history " << double(doc.history_bytes()) / (1 << 20)
              << ")\n";
    // The document's planes: canvas 16 B, depth 4, material 4, accumulation 4, scratch 4,
    // normal 12, plane and orientation ids 8; the geometry's: normal 12, curvature 4, plane id
    // 4, orientation id 2, four edge and flag bytes.
    const double document_bytes = double(pixels) * (52.0 + 26.0);
    const double bound_mib =
        1.25 * (input_bytes + document_bytes + double(doc.history_bytes())) / double(1 << 20) +
        64.0;
    EXPECT_LT(after_fill - base, bound_mib);
    EXPECT_GT(after_fill - base, input_bytes / double(1 << 20)) << "the measure is broken";
}
