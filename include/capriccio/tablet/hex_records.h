#pragma once
/// Reads the text forms report descriptors and recorded reports come in: plain hex (one report
/// a line, optionally after a timestamp), usbhid-dump output (DESCRIPTOR / STREAM headers with
/// bus:device:interface), hid-recorder output (R: and E: lines) and probe.txt string
/// descriptors ("S C8 13 03 ..."), so the same files work in tests and on the command line.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace capriccio::tablet {

/// One recorded report.
struct HexRecord {
    std::optional<double> time; ///< seconds, when the recording has timestamps
    int interface = -1;         ///< usbhid-dump's interface number, -1 when unknown
    std::vector<std::uint8_t> bytes;
};

/// The reports in `text`. Formats, detected per line:
/// - `bus:dev:iface:STREAM  time` followed by hex lines (usbhid-dump -es);
/// - `E: time length bytes...` (hid-recorder);
/// - `[time] hex hex ...` where a leading token with a '.' or ending in ':' is a timestamp.
/// Blank lines and lines starting with '#' are skipped. Throws FormatError (`source` names the
/// file) on a token that is not a hex byte, with its line number.
std::vector<HexRecord> read_hex_records(std::string_view text,
                                        const std::string& source = "reports");

/// The report descriptors in `text`: each usbhid-dump DESCRIPTOR block, each hid-recorder `R:`
/// line, or (with neither) all the hex bytes of the text as one descriptor.
std::vector<std::vector<std::uint8_t>>
read_hex_descriptors(std::string_view text, const std::string& source = "descriptor");

/// A descriptor file's bytes: raw binary (a .hid.bin) when it holds a byte that cannot be hex
/// text, else the descriptors of read_hex_descriptors.
std::vector<std::vector<std::uint8_t>> read_descriptor_file_contents(std::string_view contents,
                                                                     const std::string& source);

/// The string descriptors of a probe.txt ("S <index> <bytes>", index in hex), by index.
std::map<int, std::vector<std::uint8_t>> read_string_descriptors(std::string_view text);

/// Lower-case hex bytes separated by spaces.
std::string to_hex(const std::vector<std::uint8_t>& bytes);

} // namespace capriccio::tablet
