#pragma once
// Helpers for the tablet tests: the HID data under ../shared/data/hid, read as the CLI reads it.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "capriccio/tablet/hex_records.h"
#include "capriccio/tablet/hid_descriptor.h"
#include "capriccio/tablet/pen_decoder.h"

namespace capriccio::test {

inline std::string read_file_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// The descriptors of a file (raw .hid.bin or hex text).
inline std::vector<std::vector<std::uint8_t>> descriptors_of(const std::filesystem::path& path) {
    return tablet::read_descriptor_file_contents(read_file_text(path), path.string());
}

/// Every report of a recording decoded by `decoder` (reports it does not know are dropped).
inline std::vector<tablet::PenSample> decode_all(const tablet::PenDecoder& decoder,
                                                 const std::filesystem::path& recording) {
    std::vector<tablet::PenSample> out;
    for (const tablet::HexRecord& r :
         tablet::read_hex_records(read_file_text(recording), recording.string()))
        if (auto s = decoder.decode(r.bytes, r.time.value_or(0)))
            out.push_back(*s);
    return out;
}

} // namespace capriccio::test
