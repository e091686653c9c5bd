#include "io/cryptomatte.h"

#include "capriccio/core/error.h"
#include "io/murmur_hash3.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <unordered_map>

#include <nlohmann/json.hpp>

namespace capriccio::io {

std::uint32_t cryptomatte_id(std::string_view name) {
    const std::uint32_t h = murmur_hash3_32(name, 0);
    const std::uint32_t e = std::clamp((h >> 23) & 0xffu, 1u, 254u);
    return (h & 0x80000000u) | (e << 23) | (h & 0x7fffffu);
}

namespace {

constexpr std::string_view attribute_prefix = "cryptomatte/";

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out)
        c = char(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

CryptomatteLayer::Kind kind_of(std::string_view name) {
    // Blender prefixes the view layer ("ViewLayer.CryptoObject"), whose name must not count;
    // Clarisse's "cryptomatte_asset" would be a material by the "mat" in "cryptomatte".
    const std::size_t dot = name.rfind('.');
    std::string type = lower(dot == std::string_view::npos ? name : name.substr(dot + 1));
    for (std::size_t at; (at = type.find("cryptomatte")) != std::string::npos;)
        type.erase(at, std::string_view("cryptomatte").size());
    if (type.find("mat") != std::string::npos)
        return CryptomatteLayer::Kind::Material;
    if (type.find("obj") != std::string::npos)
        return CryptomatteLayer::Kind::Object;
    if (type.find("asset") != std::string::npos)
        return CryptomatteLayer::Kind::Asset;
    return CryptomatteLayer::Kind::Other;
}

/// Parses a manifest: a JSON object of name -> hex string of the id bits.
std::map<std::uint32_t, std::string>
parse_manifest(const std::string& text, const std::string& path, const std::string& what) {
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
        throw FormatError(path, what + " is not valid JSON (" + e.what() + ")");
    }
    if (!j.is_object())
        throw FormatError(path, what + " is not a JSON object of name -> hex id");
    std::map<std::uint32_t, std::string> manifest;
    for (const auto& [name, value] : j.items()) {
        const std::string* hex = value.get_ptr<const std::string*>();
        std::uint32_t bits = 0;
        const bool ok = hex && !hex->empty() && hex->size() <= 8 &&
                        std::from_chars(hex->data(), hex->data() + hex->size(), bits, 16).ptr ==
                            hex->data() + hex->size();
        if (!ok)
            throw FormatError(path, what + ": the id of \"" + name +
                                        "\" is not a hex string of up to 8 digits");
        // Two names with one hash cannot be told apart in the pixels; the first (by name) wins.
        manifest.emplace(bits, name);
    }
    return manifest;
}

std::map<std::uint32_t, std::string>
read_manifest(const ExrReader& exr, int part, const std::string& key, const std::string& name) {
    const std::string base = std::string(attribute_prefix) + key + "/";
    const std::string exr_path = exr.path().string();
    const std::string layer = "Cryptomatte layer \"" + name + "\"";
    if (const auto inline_manifest = exr.string_attribute(base + "manifest", part))
        return parse_manifest(*inline_manifest, exr_path,
                              layer + " manifest (" + base + "manifest)");
    const auto file = exr.string_attribute(base + "manif_file", part);
    if (!file)
        return {};
    const std::filesystem::path sidecar = exr.path().parent_path() / *file;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(sidecar, ec))
        throw FormatError(exr_path, layer + " manifest file \"" + *file + "\" is missing (" +
                                        sidecar.string() + ")");
    std::ifstream in(sidecar, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in)
        throw FormatError(sidecar.string(), layer + " manifest file cannot be read");
    return parse_manifest(text.str(), sidecar.string(), layer + " manifest file");
}

/// The rank channels of layer `name` in `part`, rank order; empty when the part has none.
std::vector<std::pair<ExrChannel, ExrChannel>> rank_channels(const ExrReader& exr, int part,
                                                             const std::string& name) {
    std::unordered_map<std::string, ExrChannel> by_name;
    for (const ExrChannel& c : exr.channels())
        if (c.part == part)
            by_name.emplace(lower(c.name), c);
    const auto find = [&](const std::string& layer, const char* short_suffix,
                          const char* long_suffix) -> std::optional<ExrChannel> {
        for (const char* suffix : {short_suffix, long_suffix})
            if (const auto it = by_name.find(layer + "." + suffix); it != by_name.end())
                return it->second;
        return std::nullopt;
    };
    std::vector<std::pair<ExrChannel, ExrChannel>> ranks;
    const std::string base = lower(name);
    for (int i = 0;; ++i) {
        char digits[16];
        std::snprintf(digits, sizeof digits, "%02d", i);
        const std::string layer = base + digits;
        const auto id0 = find(layer, "r", "red"), cov0 = find(layer, "g", "green");
        if (!id0 || !cov0)
            break;
        ranks.emplace_back(*id0, *cov0);
        const auto id1 = find(layer, "b", "blue"), cov1 = find(layer, "a", "alpha");
        if (id1 && cov1)
            ranks.emplace_back(*id1, *cov1);
    }
    return ranks;
}

/// Hex name of id bits that the manifest does not name.
std::string placeholder_name(std::uint32_t bits) {
    char s[16];
    std::snprintf(s, sizeof s, "#%08x", bits);
    return s;
}

/// No hash has a zero exponent (the clamp), so ±0.0f and denormals all mean "no object".
bool is_none(std::uint32_t bits) {
    return (bits & 0x7f800000u) == 0;
}

} // namespace

std::vector<CryptomatteLayer> find_cryptomatte_layers(const ExrReader& exr) {
    // A key may be declared in several parts (multi-part writers copy the header): first wins.
    std::map<std::string, CryptomatteLayer> layers;
    for (int part = 0; part < exr.parts(); ++part) {
        for (const OIIO::ParamValue& p : exr.spec(part).extra_attribs) {
            const std::string attr = p.name().string();
            if (p.type() != OIIO::TypeDesc::STRING || !attr.starts_with(attribute_prefix) ||
                !attr.ends_with("/name"))
                continue;
            const std::size_t begin = attribute_prefix.size(), end = attr.size() - 5;
            if (end <= begin)
                continue;
            const std::string key = attr.substr(begin, end - begin);
            if (key.find('/') != std::string::npos || layers.contains(key))
                continue;
            CryptomatteLayer layer;
            layer.key = key;
            layer.name = p.get_ustring().string();
            layer.kind = kind_of(layer.name);
            layer.manifest = read_manifest(exr, part, key, layer.name);
            // The channels are usually in the declaring part; otherwise the first part that has
            // them, so that one read covers every rank.
            layer.ranks = rank_channels(exr, part, layer.name);
            for (int other = 0; layer.ranks.empty() && other < exr.parts(); ++other)
                if (other != part)
                    layer.ranks = rank_channels(exr, other, layer.name);
            layers.emplace(key, std::move(layer));
        }
    }
    std::vector<CryptomatteLayer> out;
    for (auto& [key, layer] : layers)
        out.push_back(std::move(layer));
    return out;
}

DecodedCryptomatte decode_cryptomatte(ExrReader& exr, const CryptomatteLayer& layer) {
    std::vector<ExrChannel> channels;
    for (const auto& [id, cov] : layer.ranks) {
        if (id.type.basetype != OIIO::TypeDesc::FLOAT || id.type.aggregate != 1)
            throw FormatError(exr.path().string(), "Cryptomatte id channel \"" + id.name +
                                                       "\" is " + std::string(id.type.c_str()) +
                                                       ", not 32-bit float: its ids are lost");
        channels.push_back(id);
        channels.push_back(cov);
    }
    // FLOAT to FLOAT is a plain copy, so the id bits come through unchanged.
    std::vector<Plane<float>> planes = exr.read_floats(channels, 0.0f);
    const std::size_t ranks = layer.ranks.size();

    std::vector<std::uint32_t> unnamed;
    {
        std::uint32_t last = 0;
        for (std::size_t r = 0; r < ranks; ++r)
            for (float v : planes[2 * r].pixels()) {
                const std::uint32_t bits = std::bit_cast<std::uint32_t>(v);
                if (bits == last || is_none(bits) || layer.manifest.contains(bits))
                    continue;
                last = bits;
                unnamed.push_back(bits);
            }
        std::sort(unnamed.begin(), unnamed.end());
        unnamed.erase(std::unique(unnamed.begin(), unnamed.end()), unnamed.end());
    }

    DecodedCryptomatte out;
    std::vector<std::pair<std::string, std::uint32_t>> named;
    for (const auto& [bits, name] : layer.manifest)
        named.emplace_back(name, bits);
    std::sort(named.begin(), named.end());
    std::unordered_map<std::uint32_t, std::uint32_t> dense;
    for (const auto& [name, bits] : named) {
        dense.emplace(bits, out.table.add(name));
        out.hashes.push_back(bits);
    }
    for (std::uint32_t bits : unnamed) {
        dense.emplace(bits, out.table.add(placeholder_name(bits)));
        out.hashes.push_back(bits);
    }

    const int w = exr.width(), h = exr.height();
    for (std::size_t r = 0; r < ranks; ++r) {
        Plane<std::uint32_t> ids(w, h, 0u);
        const std::span<const float> raw = planes[2 * r].pixels();
        const std::span<std::uint32_t> dst = ids.pixels();
        for (std::size_t i = 0; i < raw.size(); ++i) {
            const std::uint32_t bits = std::bit_cast<std::uint32_t>(raw[i]);
            dst[i] = is_none(bits) ? 0u : dense.at(bits);
        }
        out.coverage.ids.push_back(std::move(ids));
        out.coverage.coverage.push_back(std::move(planes[2 * r + 1]));
    }

    out.dominant = Plane<std::uint32_t>(w, h, 0u);
    if (ranks > 0) {
        const std::span<const std::uint32_t> id0 = out.coverage.ids[0].pixels();
        const std::span<const float> cov0 = out.coverage.coverage[0].pixels();
        const std::span<std::uint32_t> dst = out.dominant.pixels();
        for (std::size_t i = 0; i < dst.size(); ++i)
            dst[i] = cov0[i] > 0.0f ? id0[i] : 0u;
    }
    return out;
}

} // namespace capriccio::io
