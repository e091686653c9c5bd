// Cryptomatte layers decode to the names, ids and mattes their renderers meant: the hash, the
// header conventions of several renderers, manifests inline and in sidecars, and ground truth.
#include "io/cryptomatte.h"
#include "io/murmur_hash3.h"

#include "capriccio/core/error.h"
#include "test_support.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace capriccio;
using namespace capriccio::io;
namespace fs = std::filesystem;

namespace {

std::string hex(std::uint32_t bits) {
    char s[16];
    std::snprintf(s, sizeof s, "%08x", bits);
    return s;
}

/// One channel of a synthetic EXR, values row by row.
struct Channel {
    std::string name;
    std::vector<float> values;
    OIIO::TypeDesc type = OIIO::TypeDesc::FLOAT;
};

/// Writes a scanline EXR with `channels` and string `attributes`.
void write_exr(const fs::path& path, int w, int h, const std::vector<Channel>& channels,
               const std::map<std::string, std::string>& attributes) {
    OIIO::ImageSpec spec(w, h, int(channels.size()), OIIO::TypeDesc::FLOAT);
    spec.channelnames.clear();
    for (const Channel& c : channels) {
        spec.channelnames.push_back(c.name);
        spec.channelformats.push_back(c.type);
    }
    for (const auto& [name, value] : attributes)
        spec.attribute(name, value);
    std::vector<float> pixels;
    for (std::size_t i = 0; i < std::size_t(w) * std::size_t(h); ++i)
        for (const Channel& c : channels)
            pixels.push_back(c.values.at(i));
    auto out = OIIO::ImageOutput::create(path.string());
    ASSERT_TRUE(out && out->open(path.string(), spec)) << OIIO::geterror();
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data())) << out->geterror();
    ASSERT_TRUE(out->close());
}

/// Copies `src` to `dst` (pixels as float) with its header changed by `edit`.
template <class Edit>
void copy_exr_with(const fs::path& src, const fs::path& dst, Edit edit) {
    auto in = OIIO::ImageInput::open(src.string());
    ASSERT_TRUE(in) << OIIO::geterror();
    OIIO::ImageSpec spec = in->spec();
    std::vector<float> pixels(spec.image_pixels() * std::size_t(spec.nchannels));
    ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()));
    edit(spec);
    auto out = OIIO::ImageOutput::create(dst.string());
    ASSERT_TRUE(out && out->open(dst.string(), spec)) << OIIO::geterror();
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data())) << out->geterror();
    ASSERT_TRUE(out->close());
}

const CryptomatteLayer& layer_named(const std::vector<CryptomatteLayer>& layers,
                                    const std::string& name) {
    for (const CryptomatteLayer& l : layers)
        if (l.name == name)
            return l;
    throw std::runtime_error("no Cryptomatte layer " + name);
}

/// Names of the ids that cover some pixel (coverage > 0 in any rank).
std::set<std::string> names_seen(const DecodedCryptomatte& d) {
    std::set<std::string> out;
    for (int r = 0; r < d.coverage.ranks(); ++r)
        for (std::size_t i = 0; i < d.coverage.ids[r].size(); ++i)
            if (const std::uint32_t id = d.coverage.ids[r].pixels()[i];
                id != 0 && d.coverage.coverage[r].pixels()[i] > 0)
                out.insert(d.table.entry(id).name);
    return out;
}

/// Pixels where a rank with an id has more coverage than the rank before it.
int unsorted_pixels(const DecodedCryptomatte& d) {
    int n = 0;
    for (std::size_t i = 0; i < d.dominant.size(); ++i)
        for (int r = 1; r < d.coverage.ranks(); ++r)
            if (d.coverage.ids[r].pixels()[i] != 0 &&
                d.coverage.coverage[r].pixels()[i] > d.coverage.coverage[r - 1].pixels()[i]) {
                ++n;
                break;
            }
    return n;
}

nlohmann::json read_json(const fs::path& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

} // namespace

TEST(Cryptomatte, MurmurHash3KnownValues) {
    // Reference MurmurHash3_x86_32 values (SMHasher), and Blender's layer-key hash.
    EXPECT_EQ(murmur_hash3_32(""), 0u);
    EXPECT_EQ(murmur_hash3_32("", 1), 0x514e28b7u);
    EXPECT_EQ(murmur_hash3_32("hello"), 0x248bfa47u);
    EXPECT_EQ(murmur_hash3_32("The quick brown fox jumps over the lazy dog"), 0x2e4ff723u);
    EXPECT_EQ(murmur_hash3_32("ViewLayer.CryptoObject"), 0x542cafafu);
}

TEST(Cryptomatte, IdClampsTheExponent) {
    EXPECT_EQ(cryptomatte_id("/cube1"), 0x5145171au);
    EXPECT_EQ(cryptomatte_id("/sphere1"), 0xa8294cd8u);
    // Raw hashes with exponent 0 and 255 move to 1 and 254; everything else is untouched.
    EXPECT_EQ(murmur_hash3_32("name75"), 0x801bc361u);
    EXPECT_EQ(cryptomatte_id("name75"), 0x809bc361u);
    EXPECT_EQ(murmur_hash3_32("name229"), 0xffedcc85u);
    EXPECT_EQ(cryptomatte_id("name229"), 0xff6dcc85u);
    EXPECT_EQ(murmur_hash3_32("name764"), 0x7f95a576u);
    EXPECT_EQ(cryptomatte_id("name764"), 0x7f15a576u);
    for (int i = 0; i < 100000; ++i) {
        const float f = std::bit_cast<float>(cryptomatte_id("object" + std::to_string(i)));
        ASSERT_TRUE(std::isnormal(f)) << i;
    }
}

TEST(Cryptomatte, IdMatchesEveryManifestEntryOfEveryFile) {
    CAPRICCIO_REQUIRE_DATA("exr");
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(data_root / "exr"))
        if (e.path().extension() == ".exr")
            files.push_back(e.path());
    if (fs::is_directory(data_root / "blender"))
        for (const auto& e : fs::directory_iterator(data_root / "blender"))
            if (e.path().extension() == ".exr")
                files.push_back(e.path());
    int entries = 0, layers = 0;
    for (const fs::path& f : files) {
        ExrReader exr(f);
        for (const CryptomatteLayer& l : find_cryptomatte_layers(exr)) {
            ++layers;
            for (const auto& [bits, name] : l.manifest) {
                ++entries;
                EXPECT_EQ(hex(cryptomatte_id(name)), hex(bits))
                    << f << " " << l.name << " " << name;
            }
        }
    }
    EXPECT_GE(layers, 8);
    EXPECT_GE(entries, 430); // multichannel.exr alone names 407 objects
}

TEST(Cryptomatte, SyntheticLayersClarisseKeysAndBitExactIds) {
    const fs::path dir = test::scratch_dir("cryptomatte-synthetic");
    const std::uint32_t wood = cryptomatte_id("wood"), glass = cryptomatte_id("glass"),
                        stone = cryptomatte_id("stone");
    // Two ids one ulp apart that print as "-0.000": only their bits tell them apart.
    const std::uint32_t tiny_a = 0x80800000u, tiny_b = 0x80800001u;
    const auto f = [](std::uint32_t bits) { return std::bit_cast<float>(bits); };
    // 3x2 pixels: (0,0) wood; (1,0) wood+glass; (2,0) glass, stone (unnamed), wood;
    // (0,1) the two tiny ids; (1,1) background with coverage (Arnold-style); (2,1) glass at 0.
    const std::vector<float> id0 = {f(wood), f(wood), f(glass), f(tiny_b), 0.0f, f(glass)};
    const std::vector<float> cov0 = {1.0f, 0.6f, 0.5f, 0.7f, 1.0f, 0.0f};
    const std::vector<float> id1 = {0.0f, f(glass), f(stone), f(tiny_a), 0.0f, 0.0f};
    const std::vector<float> cov1 = {0.0f, 0.4f, 0.3f, 0.3f, 0.0f, 0.0f};
    const std::vector<float> id2 = {0.0f, 0.0f, f(wood), 0.0f, 0.0f, 0.0f};
    const std::vector<float> cov2 = {0.0f, 0.0f, 0.2f, 0.0f, 0.0f, 0.0f};
    const std::vector<float> junk(6, 0.25f), half_id(6, 1.5f);
    const fs::path path = dir / "clarisse_style.exr";
    write_exr(path, 3, 2,
              {{"cryptomatte_material.red", junk}, // deprecated preview: ignored
               {"cryptomatte_material00.red", id0},
               {"cryptomatte_material00.green", cov0},
               {"cryptomatte_material00.blue", id1},
               {"cryptomatte_material00.alpha", cov1},
               {"cryptomatte_material01.red", id2},
               {"cryptomatte_material01.green", cov2},
               {"ViewLayer.CryptoObject00.R", half_id, OIIO::TypeDesc::HALF},
               {"ViewLayer.CryptoObject00.G", junk},
               {"ViewLayer.CryptoObject00.B", half_id, OIIO::TypeDesc::HALF},
               {"ViewLayer.CryptoObject00.A", junk}},
              {{"cryptomatte/0/name", "cryptomatte_material"},
               {"cryptomatte/0/hash", "MurmurHash3_32"},
               {"cryptomatte/0/conversion", "uint32_to_float32"},
               {"cryptomatte/0/manifest",
                "{\"wood\":\"" + hex(wood) + "\",\"glass\":\"" + hex(glass) + "\"}"},
               {"cryptomatte/2/name", "cryptomatte_asset"},
               {"cryptomatte/2/manifest", "{\"car\":\"" + hex(cryptomatte_id("car")) + "\"}"},
               {"cryptomatte/abc1234/name", "ViewLayer.CryptoObject"}});

    ExrReader exr(path);
    const auto layers = find_cryptomatte_layers(exr);
    ASSERT_EQ(layers.size(), 3u);
    const CryptomatteLayer& mat = layer_named(layers, "cryptomatte_material");
    EXPECT_EQ(mat.key, "0");
    EXPECT_EQ(mat.kind, CryptomatteLayer::Kind::Material);
    ASSERT_EQ(mat.ranks.size(), 3u);
    EXPECT_EQ(mat.ranks[0].first.name, "cryptomatte_material00.red");
    EXPECT_EQ(mat.ranks[0].second.name, "cryptomatte_material00.green");
    EXPECT_EQ(mat.ranks[1].first.name, "cryptomatte_material00.blue");
    EXPECT_EQ(mat.ranks[1].second.name, "cryptomatte_material00.alpha");
    EXPECT_EQ(mat.ranks[2].first.name, "cryptomatte_material01.red");
    EXPECT_EQ(mat.ranks[2].second.name, "cryptomatte_material01.green");
    EXPECT_EQ(mat.manifest,
              (std::map<std::uint32_t, std::string>{{wood, "wood"}, {glass, "glass"}}));

    const DecodedCryptomatte d = decode_cryptomatte(exr, mat);
    std::vector<std::uint32_t> unnamed = {stone, tiny_a, tiny_b};
    std::sort(unnamed.begin(), unnamed.end());
    ASSERT_EQ(d.table.size(), 5u);
    EXPECT_EQ(d.table.entry(1).name, "glass");
    EXPECT_EQ(d.table.entry(2).name, "wood");
    for (std::uint32_t i = 0; i < 3; ++i)
        EXPECT_EQ(d.table.entry(3 + i).name, "#" + hex(unnamed[i]));
    const std::vector<std::uint32_t> hashes = {glass, wood, unnamed[0], unnamed[1], unnamed[2]};
    EXPECT_EQ(d.hashes, hashes);
    const auto dense = [&](std::uint32_t bits) { return d.table.find("#" + hex(bits)); };
    const std::uint32_t g = 1, w = 2;
    EXPECT_EQ(d.dominant.pixels()[0], w);
    EXPECT_EQ(d.dominant.pixels()[1], w);
    EXPECT_EQ(d.dominant.pixels()[2], g);
    EXPECT_EQ(d.dominant.pixels()[3], dense(tiny_b));
    EXPECT_EQ(d.dominant.pixels()[4], 0u);
    EXPECT_EQ(d.dominant.pixels()[5], 0u); // rank 0 holds glass, but with no coverage
    ASSERT_EQ(d.coverage.ranks(), 3);
    EXPECT_EQ(d.coverage.ids[1].at(2, 0), dense(stone));
    EXPECT_EQ(d.coverage.ids[1].at(0, 1), dense(tiny_a));
    EXPECT_FLOAT_EQ(d.coverage.coverage_of(w, 2, 0), 0.2f);
    EXPECT_FLOAT_EQ(d.coverage.coverage_of(g, 1, 0), 0.4f);
    EXPECT_FLOAT_EQ(d.coverage.coverage_of(dense(tiny_a), 0, 1), 0.3f);
    EXPECT_FLOAT_EQ(d.coverage.coverage_of(0, 1, 1), 1.0f); // background coverage kept

    // A declared layer whose channels are gone still lists its manifest.
    const CryptomatteLayer& asset = layer_named(layers, "cryptomatte_asset");
    EXPECT_EQ(asset.key, "2");
    EXPECT_EQ(asset.kind, CryptomatteLayer::Kind::Asset);
    EXPECT_TRUE(asset.ranks.empty());
    const DecodedCryptomatte empty = decode_cryptomatte(exr, asset);
    EXPECT_EQ(empty.table.size(), 1u);
    EXPECT_EQ(empty.coverage.ranks(), 0);
    EXPECT_EQ(empty.dominant, Plane<std::uint32_t>(3, 2, 0u));

    // Upper-case .R/.G/.B/.A match too; HALF ids have lost their bits and are refused.
    const CryptomatteLayer& obj = layer_named(layers, "ViewLayer.CryptoObject");
    EXPECT_EQ(obj.kind, CryptomatteLayer::Kind::Object);
    EXPECT_TRUE(obj.manifest.empty());
    ASSERT_EQ(obj.ranks.size(), 2u);
    EXPECT_EQ(obj.ranks[1].second.name, "ViewLayer.CryptoObject00.A");
    EXPECT_THROW(decode_cryptomatte(exr, obj), FormatError);
}

TEST(Cryptomatte, MalformedManifestsAreFormatErrors) {
    const fs::path dir = test::scratch_dir("cryptomatte-bad-manifest");
    const std::vector<float> zero(4, 0.0f);
    const auto write = [&](const std::string& file, const std::string& attr,
                           const std::string& value) {
        write_exr(dir / file, 2, 2, {{"c00.r", zero}, {"c00.g", zero}},
                  {{"cryptomatte/1234567/name", "c"}, {"cryptomatte/1234567/" + attr, value}});
        return dir / file;
    };
    for (const std::string& manifest :
         {std::string("{not json"), std::string("[\"a\", \"b\"]"), std::string("{\"a\": 5}"),
          std::string("{\"a\": \"xyz\"}"), std::string("{\"a\": \"123456789\"}"),
          std::string("{\"a\": \"\"}")}) {
        ExrReader exr(write("bad.exr", "manifest", manifest));
        EXPECT_THROW(find_cryptomatte_layers(exr), FormatError) << manifest;
    }
    {
        ExrReader exr(write("missing.exr", "manif_file", "missing.json"));
        try {
            find_cryptomatte_layers(exr);
            ADD_FAILURE() << "a missing manif_file was accepted";
        } catch (const FormatError& e) {
            EXPECT_NE(std::string(e.what()).find("missing.json"), std::string::npos) << e.what();
        }
    }
    {
        std::ofstream(dir / "broken.json") << "{\"a\": ";
        ExrReader exr(write("broken.exr", "manif_file", "broken.json"));
        EXPECT_THROW(find_cryptomatte_layers(exr), FormatError);
    }
    {
        // The sidecar is found beside the EXR, not in the working folder.
        fs::create_directories(dir / "sub");
        std::ofstream(dir / "sub" / "good.json")
            << "{\"a\": \"" << hex(cryptomatte_id("a")) << "\"}";
        write_exr(
            dir / "sub" / "good.exr", 2, 2, {{"c00.r", zero}, {"c00.g", zero}},
            {{"cryptomatte/1234567/name", "c"}, {"cryptomatte/1234567/manif_file", "good.json"}});
        ExrReader exr(dir / "sub" / "good.exr");
        const auto layers = find_cryptomatte_layers(exr);
        ASSERT_EQ(layers.size(), 1u);
        EXPECT_EQ(layers[0].manifest.at(cryptomatte_id("a")), "a");
    }
}

TEST(Cryptomatte, BrokenManifestsInACopyOfARealFile) {
    CAPRICCIO_REQUIRE_DATA("exr/psyop-cryptomatte/special_chars.exr");
    const fs::path src = data_root / "exr/psyop-cryptomatte/special_chars.exr";
    const fs::path dir = test::scratch_dir("cryptomatte-real-copy");
    const std::string attr = "cryptomatte/fbb35e3/";
    copy_exr_with(src, dir / "not_json.exr",
                  [&](OIIO::ImageSpec& s) { s.attribute(attr + "manifest", "{\"a\": \"1\","); });
    copy_exr_with(src, dir / "no_sidecar.exr", [&](OIIO::ImageSpec& s) {
        s.erase_attribute(attr + "manifest");
        s.attribute(attr + "manif_file", "special_chars.json");
    });
    copy_exr_with(src, dir / "unchanged.exr", [](OIIO::ImageSpec&) {});
    {
        ExrReader exr(dir / "not_json.exr");
        EXPECT_THROW(find_cryptomatte_layers(exr), FormatError);
    }
    {
        ExrReader exr(dir / "no_sidecar.exr");
        EXPECT_THROW(find_cryptomatte_layers(exr), FormatError);
    }
    ExrReader exr(dir / "unchanged.exr");
    EXPECT_EQ(find_cryptomatte_layers(exr).at(0).manifest.size(), 4u);
}

TEST(Cryptomatte, KarmaInlineAndSidecarManifestsDecodeAlike) {
    CAPRICCIO_REQUIRE_DATA("exr/cryptomatte-api");
    const fs::path dir = data_root / "exr/cryptomatte-api";
    ExrReader inline_exr(dir / "karma_cpu_solaris_one_crypto.exr");
    ExrReader sidecar_exr(dir / "karma_cpu_solaris_one_crypto_sidecar_manif.exr");
    const auto a = find_cryptomatte_layers(inline_exr);
    const auto b = find_cryptomatte_layers(sidecar_exr);
    ASSERT_EQ(a.size(), 1u);
    ASSERT_EQ(b.size(), 1u);
    EXPECT_EQ(a[0].key, "3ae39a5");
    EXPECT_EQ(a[0].name, "CryptoObject");
    EXPECT_EQ(b[0].name, "CryptoObject");
    EXPECT_EQ(a[0].kind, CryptomatteLayer::Kind::Object);
    EXPECT_EQ(a[0].ranks.size(),
              6u); // CryptoObject00..02; the preview CryptoObject.R/G/B is not one
    const std::map<std::uint32_t, std::string> manifest = {
        {0x5145171au, "/cube1"}, {0xa8294cd8u, "/sphere1"}, {0xff21a168u, "/grid1/mesh_0"}};
    EXPECT_EQ(a[0].manifest, manifest);
    EXPECT_EQ(b[0].manifest, manifest);

    const DecodedCryptomatte da = decode_cryptomatte(inline_exr, a[0]);
    const DecodedCryptomatte db = decode_cryptomatte(sidecar_exr, b[0]);
    EXPECT_EQ(da.table, db.table);
    EXPECT_EQ(da.hashes, db.hashes);
    EXPECT_TRUE(da.dominant == db.dominant);
    EXPECT_TRUE(da.coverage == db.coverage);
    ASSERT_EQ(da.table.size(), 3u);
    EXPECT_EQ(da.table.entry(1).name, "/cube1");
    EXPECT_EQ(da.table.entry(2).name, "/grid1/mesh_0");
    EXPECT_EQ(da.table.entry(3).name, "/sphere1");
}

TEST(Cryptomatte, KarmaMattesMatchTheReferenceMasks) {
    CAPRICCIO_REQUIRE_DATA("exr/cryptomatte-api/reference/hou_karma_cpu");
    const fs::path dir = data_root / "exr/cryptomatte-api";
    for (const char* file :
         {"karma_cpu_solaris_one_crypto.exr", "karma_cpu_solaris_one_crypto_sidecar_manif.exr"}) {
        ExrReader exr(dir / file);
        const CryptomatteLayer layer = find_cryptomatte_layers(exr).at(0);
        const DecodedCryptomatte d = decode_cryptomatte(exr, layer);
        int masks = 0;
        for (const auto& [bits, name] : layer.manifest) {
            // crypto_object__grid1_mesh_0.exr is the matte of "/grid1/mesh_0": '/' became '_'.
            std::string stem = "crypto_object_" + name;
            std::replace(stem.begin(), stem.end(), '/', '_');
            ExrReader ref(dir / "reference/hou_karma_cpu" / (stem + ".exr"));
            ASSERT_EQ(ref.width(), exr.width());
            ASSERT_EQ(ref.height(), exr.height());
            const Plane<float> expected = ref.read_float(ref.find("Y").value(), 0.0f);
            const std::uint32_t id = d.table.find(name);
            ASSERT_NE(id, 0u) << name;
            EXPECT_EQ(d.hashes[id - 1], bits);
            // Exact: each id holds at most one rank per pixel here, so the sum is that rank's
            // float32 coverage, which is what the reference stores.
            int covered = 0;
            for (int y = 0; y < exr.height(); ++y)
                for (int x = 0; x < exr.width(); ++x) {
                    ASSERT_EQ(d.coverage.coverage_of(id, x, y), expected.at(x, y))
                        << file << " " << name << " at " << x << "," << y;
                    covered += expected.at(x, y) > 0;
                }
            EXPECT_GT(covered, 100) << name;
            ++masks;
        }
        EXPECT_EQ(masks, 3);
    }
}

TEST(Cryptomatte, PsyopMultichannelHasThreeKindsOfLayer) {
    CAPRICCIO_REQUIRE_DATA("exr/psyop-cryptomatte/multichannel.exr");
    ExrReader exr(data_root / "exr/psyop-cryptomatte/multichannel.exr");
    const auto layers = find_cryptomatte_layers(exr);
    ASSERT_EQ(layers.size(), 3u);
    const std::map<std::string, CryptomatteLayer::Kind> kinds = {
        {"crypto_asset", CryptomatteLayer::Kind::Asset},
        {"crypto_material", CryptomatteLayer::Kind::Material},
        {"crypto_object", CryptomatteLayer::Kind::Object}};
    for (const auto& [name, kind] : kinds) {
        const CryptomatteLayer& l = layer_named(layers, name);
        EXPECT_EQ(l.kind, kind) << name;
        ASSERT_EQ(l.ranks.size(), 6u) << name;
        // The preview layer (crypto_asset.R/G/B, HALF) is not a rank; the ranks are FLOAT.
        for (const auto& [id, cov] : l.ranks) {
            EXPECT_EQ(id.name.rfind(name + "0", 0), 0u) << id.name;
            EXPECT_TRUE(id.type == OIIO::TypeDesc::FLOAT) << id.name;
        }
    }
    const CryptomatteLayer& material = layer_named(layers, "crypto_material");
    EXPECT_EQ(material.manifest.at(0x0247c000u), "/shop/mat3/standard_surface1"); // "\/" unescaped
    const DecodedCryptomatte objects =
        decode_cryptomatte(exr, layer_named(layers, "crypto_object"));
    EXPECT_EQ(objects.table.size(), 407u); // every manifest name, and no unnamed ids
    EXPECT_EQ(names_seen(objects).size(), 300u);
    const DecodedCryptomatte assets = decode_cryptomatte(exr, layer_named(layers, "crypto_asset"));
    EXPECT_EQ(names_seen(assets), (std::set<std::string>{"ball_asset", "toroidal_asset"}));
}

TEST(Cryptomatte, PsyopSidecarManifestResolves) {
    CAPRICCIO_REQUIRE_DATA("exr/psyop-cryptomatte/sidecar_manifest.exr");
    const fs::path dir = data_root / "exr/psyop-cryptomatte";
    ExrReader exr(dir / "sidecar_manifest.exr");
    const auto layers = find_cryptomatte_layers(exr);
    ASSERT_EQ(layers.size(), 1u);
    const CryptomatteLayer& l = layers[0];
    EXPECT_EQ(l.name, "crypto_asset");
    EXPECT_EQ(l.ranks.size(), 6u);
    EXPECT_EQ(l.ranks[0].first.name, "crypto_asset00.red");
    const nlohmann::json sidecar = read_json(dir / "sidecar_manifest.crypto_asset.json");
    ASSERT_EQ(l.manifest.size(), sidecar.size());
    for (const auto& [name, value] : sidecar.items())
        EXPECT_EQ(hex(cryptomatte_id(name)), value.get<std::string>()) << name;
    EXPECT_EQ(l.manifest.at(0xce406a47u), "leftAsset");
    const DecodedCryptomatte d = decode_cryptomatte(exr, l);
    EXPECT_EQ(d.table.size(), 8u);
    EXPECT_EQ(names_seen(d), (std::set<std::string>{"default", "default_111", "default_444",
                                                    "leftAsset", "rightAsset"}));
}

TEST(Cryptomatte, PsyopSpecialCharactersDecodeExactly) {
    CAPRICCIO_REQUIRE_DATA("exr/psyop-cryptomatte/special_chars.exr");
    ExrReader exr(data_root / "exr/psyop-cryptomatte/special_chars.exr");
    const auto layers = find_cryptomatte_layers(exr);
    ASSERT_EQ(layers.size(), 1u);
    EXPECT_EQ(layers[0].kind, CryptomatteLayer::Kind::Other);
    const DecodedCryptomatte d = decode_cryptomatte(exr, layers[0]);
    // Sorted bytewise; the Cyrillic "равнина" (UTF-8 bytes below) comes last.
    const std::string plain = "\xd1\x80\xd0\xb0\xd0\xb2\xd0\xbd\xd0\xb8\xd0\xbd\xd0\xb0";
    const std::vector<std::string> names = {"name containing a \"quote\"  ", "name, with, comma",
                                            "name_containing/slash", plain};
    ASSERT_EQ(d.table.size(), 4u);
    for (std::uint32_t i = 0; i < 4; ++i)
        EXPECT_EQ(d.table.entry(i + 1).name, names[i]);
    EXPECT_EQ(d.hashes[3], 0x9623511eu);
    EXPECT_EQ(cryptomatte_id(plain), 0x9623511eu);
    EXPECT_EQ(names_seen(d), std::set<std::string>(names.begin(), names.end()));
}

TEST(Cryptomatte, CoverageSumsToAtMostOneAndRanksAreMostlySorted) {
    CAPRICCIO_REQUIRE_DATA("exr");
    // What holds on the real files: coverage in [0, 1], sums <= 1 + 1e-6 (the largest excess is
    // 6.3e-7, float rounding of six summed ranks), and ranks sorted by coverage wherever an id is
    // present -- except where noted: V-Ray's ranks and Blender's CryptoMaterial are not always
    // sorted, which is why mattes sum over every rank.
    // Per layer: 0 = sorted everywhere, -1 = some pixel has a rank above the rank before it.
    const std::map<std::string, std::map<std::string, int>> expected = {
        {"exr/cryptomatte-api/karma_cpu_solaris_one_crypto.exr", {{"CryptoObject", 0}}},
        {"exr/psyop-cryptomatte/multichannel.exr",
         {{"crypto_asset", 0}, {"crypto_material", 0}, {"crypto_object", 0}}},
        {"exr/psyop-cryptomatte/sidecar_manifest.exr", {{"crypto_asset", 0}}},
        {"exr/psyop-cryptomatte/special_chars.exr", {{"special_chars", 0}}},
        {"exr/psyop-cryptomatte/cornellBox_CryptoWildcard.0001.exr", {{"uCryptoWildcard", -1}}},
        {"blender/court_persp.exr",
         {{"ViewLayer.CryptoObject", 0}, {"ViewLayer.CryptoMaterial", -1}}},
        {"blender/court_ortho.exr",
         {{"ViewLayer.CryptoObject", 0}, {"ViewLayer.CryptoMaterial", -1}}},
    };
    for (const auto& [file, layer_expect] : expected) {
        if (!fs::exists(data_root / file))
            continue;
        ExrReader exr(data_root / file);
        const auto layers = find_cryptomatte_layers(exr);
        ASSERT_EQ(layers.size(), layer_expect.size()) << file;
        for (const auto& [name, unsorted] : layer_expect) {
            const DecodedCryptomatte d = decode_cryptomatte(exr, layer_named(layers, name));
            float worst = 0;
            for (std::size_t i = 0; i < d.dominant.size(); ++i) {
                float sum = 0;
                for (int r = 0; r < d.coverage.ranks(); ++r) {
                    const float c = d.coverage.coverage[r].pixels()[i];
                    ASSERT_GE(c, 0.0f) << file << " " << name;
                    sum += c;
                }
                worst = std::max(worst, sum);
            }
            EXPECT_LE(worst, 1.0f + 1e-6f) << file << " " << name;
            const int found = unsorted_pixels(d);
            if (unsorted == 0)
                EXPECT_EQ(found, 0) << file << " " << name;
            else
                EXPECT_GT(found, 0) << file << " " << name << " is sorted now; update the notes";
        }
    }
}

TEST(Cryptomatte, VRayUnsortedRanksStillGiveTheSummedMatte) {
    CAPRICCIO_REQUIRE_DATA("exr/psyop-cryptomatte/cornellBox_CryptoWildcard.0001.exr");
    // V-Ray, data window x 167..792 of a 960 display: outside it there is no object.
    ExrReader exr(data_root / "exr/psyop-cryptomatte/cornellBox_CryptoWildcard.0001.exr");
    const CryptomatteLayer layer = find_cryptomatte_layers(exr).at(0);
    EXPECT_EQ(layer.name, "uCryptoWildcard");
    EXPECT_EQ(layer.manifest.at(0x5def0d04u), "has_*_asterisk");
    const DecodedCryptomatte d = decode_cryptomatte(exr, layer);
    EXPECT_EQ(d.dominant.width(), 960);
    EXPECT_EQ(d.table.size(), 7u);
    for (int y = 0; y < d.dominant.height(); ++y) {
        EXPECT_EQ(d.dominant.at(0, y), 0u);
        EXPECT_EQ(d.dominant.at(959, y), 0u);
    }
    // At (748,0) rank 0 is "Rect_[]_right" at 0.065 and rank 1 "rect_[_top" at 0.935: the
    // dominant id follows rank 0 (the spec), the mattes are still right.
    const std::uint32_t right = d.table.find("Rect_[]_right"), top = d.table.find("rect_[_top");
    EXPECT_EQ(d.dominant.at(748, 0), right);
    EXPECT_GT(d.coverage.coverage_of(top, 748, 0), 0.9f);
    EXPECT_LT(d.coverage.coverage_of(right, 748, 0), 0.1f);
}

TEST(Cryptomatte, BlenderCourtNamesAndPixelsAgreeWithTheSidecar) {
    CAPRICCIO_REQUIRE_DATA("blender/court_persp.exr");
    const nlohmann::json sidecar = read_json(data_root / "blender/court_persp.camera.json");
    ExrReader exr(data_root / "blender/court_persp.exr");
    const auto layers = find_cryptomatte_layers(exr);
    ASSERT_EQ(layers.size(), 2u);
    const CryptomatteLayer& mat = layer_named(layers, "ViewLayer.CryptoMaterial");
    const CryptomatteLayer& obj = layer_named(layers, "ViewLayer.CryptoObject");
    EXPECT_EQ(mat.key, "c7dbf5e");
    EXPECT_EQ(obj.key, "542cafa"); // first 7 hex digits of MurmurHash3("ViewLayer.CryptoObject")
    EXPECT_EQ(mat.kind, CryptomatteLayer::Kind::Material);
    EXPECT_EQ(obj.kind, CryptomatteLayer::Kind::Object);

    // Blender's manifest also lists its default_* materials; the pixels hold exactly the scene's.
    std::set<std::string> materials, objects;
    for (const auto& [name, index] : sidecar.at("materials").items())
        materials.insert(name);
    for (const auto& [name, index] : sidecar.at("objects").items())
        objects.insert(name);
    const DecodedCryptomatte dm = decode_cryptomatte(exr, mat);
    EXPECT_EQ(dm.table.size(), 11u);
    EXPECT_NE(dm.table.find("default_surface"), 0u);
    EXPECT_EQ(names_seen(dm), materials);
    const DecodedCryptomatte dobj = decode_cryptomatte(exr, obj);
    EXPECT_EQ(names_seen(dobj), objects);

    // (32,24) is sky in this render; (320,200) is fully WallPier1 (pass index 3).
    EXPECT_EQ(dobj.dominant.at(32, 24), 0u);
    const std::uint32_t pier = dobj.coverage.ids[0].at(320, 200);
    ASSERT_NE(pier, 0u);
    EXPECT_EQ(dobj.hashes[pier - 1], 0xfef2e653u);
    EXPECT_EQ(dobj.table.entry(pier).name, "WallPier1");
    EXPECT_EQ(dobj.coverage.coverage[0].at(320, 200), 1.0f);

    // Wherever rank 0 covers the whole pixel, its object's pass index is Blender's IndexOB.
    const Plane<float> index_ob = exr.read_float(exr.find("ViewLayer.IndexOB.X").value(), 0.0f);
    int full = 0;
    for (int y = 0; y < exr.height(); ++y)
        for (int x = 0; x < exr.width(); ++x) {
            const std::uint32_t id = dobj.dominant.at(x, y);
            if (id == 0) {
                ASSERT_EQ(index_ob.at(x, y), 0.0f) << x << "," << y;
            } else if (dobj.coverage.coverage[0].at(x, y) == 1.0f) {
                ++full;
                const int pass_index = sidecar.at("objects").at(dobj.table.entry(id).name);
                ASSERT_EQ(index_ob.at(x, y), float(pass_index)) << x << "," << y;
            }
        }
    EXPECT_GT(full, 100000);
}
