#include "fuzz_entries.h"

#include "capriccio/core/error.h"
#include "capriccio/core/pixel_budget.h"
#include "capriccio/document/document_file.h"
#include "capriccio/document/palette.h"
#include "capriccio/document/recipe.h"
#include "capriccio/io/epix_file.h"
#include "capriccio/io/load.h"
#include "capriccio/render/model.h"
#include "capriccio/samples/sample_scenes.h"
#include "io/cryptomatte.h"
#include "io/intrinsics_json.h"

#include <OpenImageIO/imageio.h>

#include <array>
#include <bit>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <unistd.h>

namespace capriccio::fuzz {
namespace {

namespace fs = std::filesystem;

constexpr int kW = 16, kH = 12;

/// A scratch folder of this process, in memory where the system has one.
const fs::path& scratch() {
    static const fs::path dir = [] {
        std::error_code ec;
        const fs::path base =
            fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm") : fs::temp_directory_path();
        fs::path d = base / ("capriccio-fuzz-" + std::to_string(::getpid()));
        fs::create_directories(d);
        return d;
    }();
    return dir;
}

fs::path write_file(const std::string& name, Bytes data) {
    const fs::path p = scratch() / name;
    std::ofstream(p, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(data.data()), std::streamsize(data.size()));
    return p;
}

std::string text_of(Bytes data) {
    return std::string(reinterpret_cast<const char*>(data.data()), data.size());
}

/// Writes a float image (channels interleaved) with OpenImageIO; aborts when the fixture cannot
/// be made, which is a broken harness, not a finding.
void write_image(const fs::path& p, const OIIO::ImageSpec& spec, const void* pixels,
                 OIIO::TypeDesc type) {
    auto out = OIIO::ImageOutput::create(p.string());
    if (!out || !out->open(p.string(), spec) || !out->write_image(type, pixels) || !out->close()) {
        std::fprintf(stderr, "fuzz harness: cannot write %s\n", p.c_str());
        std::abort();
    }
}

/// A 16 × 12 float EXR with `channels`, every pixel from `value(channel, x, y)`.
template <class F>
void write_exr(const fs::path& p, const std::vector<std::string>& channels, F value,
               const std::vector<std::pair<std::string, std::string>>& attributes = {}) {
    OIIO::ImageSpec spec(kW, kH, int(channels.size()), OIIO::TypeDesc::FLOAT);
    spec.channelnames = channels;
    for (const auto& [key, text] : attributes)
        spec.attribute(key, text);
    std::vector<float> px;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x)
            for (std::size_t c = 0; c < channels.size(); ++c)
                px.push_back(value(c, x, y));
    write_image(p, spec, px.data(), OIIO::TypeDesc::FLOAT);
}

/// Calls `f`, returning normally when it throws a capriccio::Error (a clean refusal).
template <class F>
bool refusing_cleanly(F&& f) {
    try {
        f();
        return true;
    } catch (const Error&) {
        return false;
    }
}

/// Stops the process when a property the library promises does not hold.
void require(bool ok, const char* what) {
    if (!ok) {
        std::fprintf(stderr, "fuzz: %s\n", what);
        std::abort();
    }
}

} // namespace

void initialize_fuzzer() {
    OIIO::attribute("try_all_readers", 0);
}

std::int64_t prepare() {
    (void)scratch();
    return set_image_pixel_limit(kFuzzPixelLimit);
}

bool epix_file(Bytes data) {
    prepare();
    const fs::path p = write_file("input.epix.exr", data);
    return refusing_cleanly([&] { (void)load(p); });
}

bool exr_import(Bytes data) {
    prepare();
    const fs::path p = write_file("input.exr", data);
    LoadOptions options;
    options.strict = false;
    return refusing_cleanly([&] { (void)load(p, options); });
}

namespace {

struct ImageFixtures {
    fs::path colour, depth, mask;
};

/// A 16 × 12 colour PNG, a 16-bit depth PNG and an id mask of two regions with an anti-aliased
/// seam, made once.
const ImageFixtures& image_fixtures() {
    static const ImageFixtures f = [] {
        ImageFixtures out{scratch() / "colour.png", scratch() / "depth.png",
                          scratch() / "mask.png"};
        OIIO::ImageSpec rgb(kW, kH, 3, OIIO::TypeDesc::UINT8);
        std::vector<std::uint8_t> px(std::size_t(kW * kH * 3));
        for (std::size_t i = 0; i < px.size(); ++i)
            px[i] = std::uint8_t(i * 37);
        write_image(out.colour, rgb, px.data(), OIIO::TypeDesc::UINT8);
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x)
                for (int c = 0; c < 3; ++c)
                    px[std::size_t((y * kW + x) * 3 + c)] = std::uint8_t(x < 7    ? 40
                                                                         : x == 7 ? 120
                                                                                  : 200);
        write_image(out.mask, rgb, px.data(), OIIO::TypeDesc::UINT8);
        OIIO::ImageSpec grey(kW, kH, 1, OIIO::TypeDesc::UINT16);
        std::vector<std::uint16_t> d(std::size_t(kW * kH));
        for (std::size_t i = 0; i < d.size(); ++i)
            d[i] = std::uint16_t(1000 + 13 * i);
        write_image(out.depth, grey, d.data(), OIIO::TypeDesc::UINT16);
        return out;
    }();
    return f;
}

} // namespace

bool image_depth(Bytes data) {
    prepare();
    const ImageFixtures& f = image_fixtures();
    const fs::path &colour = f.colour, &depth = f.depth, &mask = f.mask;
    if (data.size() < 2)
        return false;
    static constexpr std::array<const char*, 6> kExtensions = {".png", ".tif", ".pfm",
                                                               ".exr", ".jpg", ".bmp"};
    const int role = data[0] % 3;
    const fs::path fuzzed = write_file(
        std::string("fuzzed") + kExtensions[data[1] % kExtensions.size()], data.subspan(2));
    LoadOptions options;
    options.fov_deg = 50;
    options.depth_path = role == 1 ? fuzzed : depth;
    options.id_mask_path = role == 2 ? fuzzed : mask;
    switch ((data[1] / kExtensions.size()) % 4) {
    case 0: // metric, millimetres
        options.depth_encoding.scale = 0.001;
        break;
    case 1: // normalised, white near
        options.depth_encoding.near = 0.5;
        options.depth_encoding.far = 20.0;
        break;
    case 2: // normalised, black near, radial
        options.depth_encoding.near = 0.5;
        options.depth_encoding.far = 20.0;
        options.depth_encoding.near_is_white = false;
        options.depth_encoding.radial = true;
        break;
    default: // metric radial, no invalid marker
        options.depth_encoding.radial = true;
        options.depth_encoding.invalid_raw = -1;
        break;
    }
    return refusing_cleanly([&] { (void)load(role == 0 ? fuzzed : colour, options); });
}

bool cryptomatte_manifest(Bytes data) {
    prepare();
    const bool inline_manifest = !data.empty() && data[0] % 2 == 0;
    const std::string manifest = data.empty() ? std::string() : text_of(data.subspan(1));
    const std::array<float, 3> ids = {std::bit_cast<float>(io::cryptomatte_id("wall")),
                                      std::bit_cast<float>(io::cryptomatte_id("floor")), 0.0f};
    const auto pixel = [&](std::size_t c, int x, int y) {
        switch (c) {
        case 0:
        case 1:
        case 2:
        case 3:
            return 0.5f;
        case 4: // Z
            return 2.0f + float(x + y);
        case 5: // rank 0 id, rank 0 coverage, rank 1 id, rank 1 coverage
            return ids[std::size_t(x % 3)];
        case 6:
            return 0.75f;
        case 7:
            return ids[std::size_t((x + 1) % 3)];
        default:
            return 0.25f;
        }
    };
    const std::vector<std::string> channels = {"R",
                                               "G",
                                               "B",
                                               "A",
                                               "Z",
                                               "CryptoMaterial00.r",
                                               "CryptoMaterial00.g",
                                               "CryptoMaterial00.b",
                                               "CryptoMaterial00.a"};
    const fs::path exr = scratch() / "crypto.exr";
    if (inline_manifest) {
        write_exr(exr, channels, pixel,
                  {{"cryptomatte/f834d0a/name", "CryptoMaterial"},
                   {"cryptomatte/f834d0a/hash", "MurmurHash3_32"},
                   {"cryptomatte/f834d0a/conversion", "uint32_to_float32"},
                   {"cryptomatte/f834d0a/manifest", manifest}});
    } else {
        static const bool made = [&] {
            write_exr(exr.parent_path() / "crypto_sidecar.exr", channels, pixel,
                      {{"cryptomatte/f834d0a/name", "CryptoMaterial"},
                       {"cryptomatte/f834d0a/manif_file", "crypto.manifest.json"}});
            return true;
        }();
        (void)made;
        write_file("crypto.manifest.json", data.empty() ? data : data.subspan(1));
    }
    LoadOptions options;
    options.fov_deg = 40;
    return refusing_cleanly([&] {
        (void)load(inline_manifest ? exr : exr.parent_path() / "crypto_sidecar.exr", options);
    });
}

bool blender_sidecar(Bytes data) {
    prepare();
    static const fs::path exr = scratch() / "court.exr";
    static const bool made = [] {
        write_exr(exr,
                  {"ViewLayer.Combined.R", "ViewLayer.Combined.G", "ViewLayer.Combined.B",
                   "ViewLayer.Combined.A", "ViewLayer.Depth.Z", "ViewLayer.IndexMA.X",
                   "ViewLayer.IndexOB.X"},
                  [](std::size_t c, int x, int y) {
                      return c < 4 ? 0.5f : c == 4 ? 3.0f + 0.1f * float(x * y) : float(x % 3);
                  });
        return true;
    }();
    (void)made;
    write_file("court.camera.json", data);
    return refusing_cleanly([&] { (void)load(exr); });
}

bool intrinsics_json(Bytes data) {
    prepare();
    const fs::path p = write_file("intrinsics.json", data);
    const bool looks_like_one = io::is_intrinsics_json(p); // never throws
    const bool read = refusing_cleanly([&] { (void)io::read_intrinsics_json(p, 640, 480); });
    require(!read || looks_like_one, "intrinsics were read from a file not taken for them");
    return read;
}

bool palette(Bytes data) {
    prepare();
    return refusing_cleanly([&] {
        const PaletteRead read = parse_palette(text_of(data), "fuzz");
        const PaletteRead again = parse_palette(palette_json(read.palette), "fuzz (written)");
        require(again.palette == read.palette, "a palette changed on writing and reading back");
    });
}

bool recipe(Bytes data) {
    prepare();
    return refusing_cleanly([&] {
        const Recipe read = parse_recipe(text_of(data), "fuzz");
        const Recipe again = parse_recipe(recipe_json(read), "fuzz (written)");
        require(again == read, "a recipe changed on writing and reading back");
        static const EPix scene = render_sample_scene("boxes", {.width = 24, .height = 16});
        Document document(scene);
        apply_recipe(read, document,
                     data.size() % 2 == 0 ? RecipeAnchor::Image : RecipeAnchor::World);
    });
}

bool document(Bytes data) {
    prepare();
    const fs::path p = write_file("input.capriccio", data);
    return refusing_cleanly([&] { (void)open_document(p, {.verify = true}); });
}

bool model(Bytes data) {
    prepare();
    const fs::path p = write_file("input.obj", data);
    return refusing_cleanly([&] { (void)render::load_model(p); });
}

namespace {

std::vector<std::uint8_t> file_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::uint8_t> prefixed(std::vector<std::uint8_t> prefix,
                                   const std::vector<std::uint8_t>& rest) {
    prefix.insert(prefix.end(), rest.begin(), rest.end());
    return prefix;
}

std::vector<std::uint8_t> text_bytes(const std::string& text) {
    return {text.begin(), text.end()};
}

std::string hex(std::uint32_t bits) {
    char s[16];
    std::snprintf(s, sizeof s, "%08x", bits);
    return s;
}

} // namespace

std::vector<std::vector<std::uint8_t>> seeds(std::string_view target) {
    prepare();
    std::vector<std::vector<std::uint8_t>> out;
    if (target == "epix" || target == "exr_import") {
        for (const char* scene : {"boxes", "city", "courtyard"})
            for (const bool orthographic : {false, true}) {
                const fs::path p = scratch() / "seed.epix.exr";
                save_epix(render_sample_scene(
                              scene, {.width = 40, .height = 24, .orthographic = orthographic}),
                          p);
                out.push_back(file_bytes(p));
            }
    } else if (target == "image_depth") {
        const ImageFixtures& f = image_fixtures();
        out.push_back(prefixed({0, 0}, file_bytes(f.colour)));
        out.push_back(prefixed({1, 0}, file_bytes(f.depth)));
        out.push_back(prefixed({1, 6}, file_bytes(f.depth)));  // normalised
        out.push_back(prefixed({1, 18}, file_bytes(f.depth))); // metric radial
        out.push_back(prefixed({2, 0}, file_bytes(f.mask)));
    } else if (target == "cryptomatte_manifest") {
        const std::string manifest = "{\"wall\":\"" + hex(io::cryptomatte_id("wall")) +
                                     "\",\"floor\":\"" + hex(io::cryptomatte_id("floor")) + "\"}";
        out.push_back(prefixed({0}, text_bytes(manifest)));
        out.push_back(prefixed({1}, text_bytes(manifest)));
    } else if (target == "blender_sidecar") {
        // Camera 5 units behind the origin looking along +Y (Blender's camera looks down -Z).
        out.push_back(text_bytes(R"({"resolution": [16, 12],
 "camera_to_world": [[1, 0, 0, 0], [0, 0, -1, -5], [0, 1, 0, 1], [0, 0, 0, 1]],
 "projection": [[2.0, 0, 0, 0], [0, 2.6667, 0, 0], [0, 0, -1.002, -0.2002], [0, 0, -1, 0]],
 "clip": [0.1, 100.0], "materials": {"Brick": 1, "Glass": 2}, "objects": {"Wall": 1}})"));
    } else if (target == "intrinsics") {
        out.push_back(text_bytes(R"({"width": 640, "height": 480,
 "intrinsic_matrix": [525.0, 0, 0, 0, 525.0, 0, 319.5, 239.5, 1]})"));
    } else if (target == "palette") {
        Palette p{.name = "seed"};
        ToolPreset wash{.name = "Wash", .help = "a soft flat colour", .colour = {0.8f, 0.6f, 0.4f}};
        wash.brush.radius = 24;
        ToolPreset fog{.name = "Fog", .effect = "fog"};
        fog.paint.mode = paint::PaintMode::Multiply;
        p.presets = {wash, fog};
        out.push_back(text_bytes(palette_json(p)));
    } else if (target == "recipe") {
        Document document(render_sample_scene("boxes", {.width = 24, .height = 16}));
        Operation stroke;
        stroke.samples = {
            {.x = 2, .y = 3}, {.x = 12, .y = 8, .pressure = 0.5f}, {.x = 20, .y = 12}};
        stroke.colour.flat = {0.9f, 0.2f, 0.1f, 1};
        document.apply(stroke);
        Operation fill;
        fill.kind = OperationKind::Fill;
        fill.fill_x = 12;
        fill.fill_y = 8;
        fill.colour.kind = ColourKind::Effect;
        fill.colour.effect = "fog";
        document.apply(fill);
        out.push_back(text_bytes(recipe_json(record_recipe(document))));
    } else if (target == "document") {
        // A stroke, a checkpoint and an undone stroke: every part of the format once.
        Document d(render_sample_scene("boxes", {.width = 24, .height = 16}));
        Operation stroke;
        stroke.samples = {{.x = 2, .y = 3}, {.x = 20, .y = 12, .pressure = 0.5f}};
        stroke.colour.flat = {0.9f, 0.2f, 0.1f, 1};
        d.apply(stroke);
        Operation checkpoint;
        checkpoint.kind = OperationKind::Checkpoint;
        checkpoint.name = "first";
        d.apply(checkpoint);
        d.apply(stroke);
        d.undo();
        const fs::path p = scratch() / "seed.capriccio";
        save_document(d, p);
        out.push_back(file_bytes(p));
    } else if (target == "model") {
        // A unit box with a material, and the project's interior model.
        out.push_back(text_bytes("mtllib none.mtl\no box\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                 "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nvn 0 0 1\nusemtl Brick\n"
                                 "f 1 2 3 4\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\n"
                                 "f 4 1 5 8\n"));
        out.push_back(file_bytes(fs::path(CAPRICCIO_SOURCE_DIR) / "samples/models/interior.obj"));
    }
    return out;
}

std::span<const Target> targets() {
    static constexpr Target all[] = {{"epix", epix_file},
                                     {"exr_import", exr_import},
                                     {"image_depth", image_depth},
                                     {"cryptomatte_manifest", cryptomatte_manifest},
                                     {"blender_sidecar", blender_sidecar},
                                     {"intrinsics", intrinsics_json},
                                     {"palette", palette},
                                     {"recipe", recipe},
                                     {"document", document},
                                     {"model", model}};
    return all;
}

} // namespace capriccio::fuzz
