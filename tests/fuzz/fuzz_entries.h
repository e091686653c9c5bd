#pragma once
// The entry functions of the fuzz targets, shared by the libFuzzer binaries (tests/fuzz/*_fuzz.cpp)
// and by the unit test that replays tests/fuzz/regressions/<target>/* in the normal build.
//
// Each takes the fuzzer's bytes, hands them to the library the way a user's file reaches it
// (most readers take a path, so the bytes are written to a scratch file first), and returns true
// when the library accepted them, false when it threw a capriccio::Error (a clean refusal).
// Anything else escapes: another exception, a sanitizer report or a crash is a bug.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace capriccio::fuzz {

using Bytes = std::span<const std::uint8_t>;

/// The pixel limit the harness runs under (set by prepare()): libFuzzer's default memory cap is
/// 2 GiB, less than the largest image; the limit path itself is what is exercised.
inline constexpr std::int64_t kFuzzPixelLimit = std::int64_t{2048} * 2048;

/// Once per fuzzer process (LLVMFuzzerInitialize): OpenImageIO tries only the reader its file
/// name implies. By default, a file its reader refuses is offered to every format plugin (RAW,
/// video, ...), which takes seconds per input and is not how Capriccio's readers are reached.
void initialize_fuzzer();

/// Lowers the pixel limit to kFuzzPixelLimit and creates the scratch folder; returns the
/// previous limit. Every entry calls it.
std::int64_t prepare();

/// The bytes as `input.epix.exr`, opened with load() as a document is.
bool epix_file(Bytes data);
/// The bytes as `input.exr`, opened leniently with load(): EPix, Blender multilayer or any
/// renderer's EXR, with Cryptomatte layers and inline manifests.
bool exr_import(Bytes data);
/// A colour image, a depth image and an id mask of 16 × 12 pixels; byte 0 picks which one the
/// rest of the bytes replace, byte 1 its format and the depth encoding.
bool image_depth(Bytes data);
/// A Cryptomatte EXR whose manifest is the bytes: inline (byte 0 even) or a manif_file sidecar.
bool cryptomatte_manifest(Bytes data);
/// A Blender multilayer EXR whose camera sidecar (`<stem>.camera.json`) is the bytes.
bool blender_sidecar(Bytes data);
/// The bytes as an Open3D intrinsics JSON file.
bool intrinsics_json(Bytes data);
/// The bytes as palette JSON; a palette read is written and read back unchanged.
bool palette(Bytes data);
/// The bytes as recipe JSON; a recipe read is written and read back unchanged, then applied to
/// a small document.
bool recipe(Bytes data);
/// The bytes as a document (`input.capriccio`, a zip of EXRs and JSON), opened with its history
/// replayed and checked against the saved canvas and checkpoints.
bool document(Bytes data);
/// The bytes as `input.obj`, read by the model loader (Assimp behind Capriccio's checks of
/// units, axes, materials and sizes).
bool model(Bytes data);

struct Target {
    std::string_view name; ///< the target's folder under tests/fuzz/regressions and its binary
    bool (*run)(Bytes);
};
/// Every entry above, by name.
std::span<const Target> targets();

/// Inputs every target starts from (each one accepted by its entry): small EPix files, palettes,
/// recipes and sidecars made by the library itself. `make fuzz` adds the real files of
/// ../shared/data.
std::vector<std::vector<std::uint8_t>> seeds(std::string_view target);

} // namespace capriccio::fuzz
