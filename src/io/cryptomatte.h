#pragma once
// Cryptomatte (Psyop, spec 1.2.0) layers of an OpenEXR file from any renderer: finding the layers
// the header declares, their manifests, and decoding their ranked id/coverage channels.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "capriccio/core/epix.h"
#include "io/exr_reader.h"

namespace capriccio::io {

/// The Cryptomatte id of a name: MurmurHash3 with the float exponent clamped to [1,254] (spec),
/// so that the id, read as a float, is never 0, denormal, inf or NaN.
std::uint32_t cryptomatte_id(std::string_view name);

struct CryptomatteLayer {
    /// Metadata key, e.g. "c7dbf5e" (Clarisse uses "0", "2").
    std::string key;
    /// e.g. "ViewLayer.CryptoMaterial", "crypto_asset", "CryptoObject".
    std::string name;
    /// (id channel, coverage channel) per rank, rank order; empty when the header declares the
    /// layer but the file holds none of its channels (a compositor may have dropped them).
    std::vector<std::pair<ExrChannel, ExrChannel>> ranks;
    /// Id bits -> name; empty if the file has no manifest.
    std::map<std::uint32_t, std::string> manifest;
    /// From the name after its last '.', case-insensitively and without the word "cryptomatte":
    /// "mat" -> Material, "obj" -> Object, "asset" -> Asset (checked in that order).
    enum class Kind { Material, Object, Asset, Other } kind = Kind::Other;
};

/// All Cryptomatte layers the header declares (cryptomatte/<key>/name), in key order, with their
/// rank channels (<name>00.r/.g/.b/.a, 01..., matched case-insensitively, also
/// .red/.green/.blue/.alpha) and manifests (inline /manifest JSON, or /manif_file relative to the
/// EXR's folder). Throws FormatError for a malformed manifest or a manif_file that is missing,
/// and ignores the deprecated preview layer <name>.r/g/b.
std::vector<CryptomatteLayer> find_cryptomatte_layers(const ExrReader& exr);

struct DecodedCryptomatte {
    /// Dense ids 1..n: manifest names sorted by name (bytewise UTF-8), then ids seen in pixels but
    /// not in the manifest (named "#xxxxxxxx", hex of the bits), sorted by bits.
    IdTable table;
    /// Per pixel the dense id of rank 0 where its coverage > 0, else 0. The spec makes rank 0 the
    /// highest-coverage id, so we follow it; the id with the largest coverage summed over ranks
    /// would be better, as real files do not always sort their ranks (V-Ray; Blender's
    /// CryptoMaterial at a few edge pixels).
    Plane<std::uint32_t> dominant;
    /// Per rank: dense id + coverage planes. Where a rank's id is none (0) its coverage is kept as
    /// the file has it: Arnold records the coverage of the background there.
    IdCoverage coverage;
    /// hashes[dense_id - 1] = the Cryptomatte id bits.
    std::vector<std::uint32_t> hashes;
};

/// Decodes `layer` (found in `exr`) in one read of its rank channels. Ids are compared as bits;
/// bits with a zero exponent (±0.0f, denormals: no hash has one) mean "no object". Throws
/// FormatError when an id channel is not 32-bit FLOAT (HALF or UINT would have lost the bits).
DecodedCryptomatte decode_cryptomatte(ExrReader& exr, const CryptomatteLayer& layer);

} // namespace capriccio::io
