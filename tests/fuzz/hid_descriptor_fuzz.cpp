// libFuzzer target: a HID report descriptor and a report from the same bytes. The first byte
// splits the input: the descriptor is the next N bytes (N = byte 0 * 2), the report the rest.
// The parser must reject hostile descriptors with FormatError and the decoder must never read
// outside the report (run under ASan/UBSan by the fuzz build).
#include "capriccio/core/error.h"
#include "capriccio/tablet/hid_descriptor.h"
#include "capriccio/tablet/pen_decoder.h"
#include "capriccio/tablet/tablet_quirks.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size == 0)
        return 0;
    const std::span<const std::uint8_t> input(data, size);
    const std::size_t split = std::min<std::size_t>(std::size_t(input[0]) * 2, size - 1);
    const auto descriptor = input.subspan(1, split);
    const auto report = input.subspan(1 + split);
    try {
        const capriccio::tablet::ReportDescriptor d =
            capriccio::tablet::parse_report_descriptor(descriptor);
        // With and without the quirks that rewrite fields (byte swap, moved buttons).
        const capriccio::tablet::PenDecoder plain(d.pen_reports);
        const capriccio::tablet::PenDecoder quirky(d.pen_reports, {.tilt_degrees = 60,
                                                                   .invert_is_barrel = true,
                                                                   .secondary_tip_is_barrel = true,
                                                                   .pressure_big_endian = true,
                                                                   .pressure_max = 1023});
        (void)plain.decode(report, 0.0);
        (void)quirky.decode(report, 0.0);
        (void)plain.capabilities();
    } catch (const capriccio::FormatError&) {
        // a clean rejection
    }
    return 0;
}
