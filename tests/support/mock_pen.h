#pragma once
// The mock pen tablet of the tests (its reader loop in the unit tests, the app's Tablet window
// in the GUI tests): report 1 of 8 bytes; byte 1 holds the tip (bit 0), in range (bit 1) and
// side button 1 (bit 2); X, Y and pressure follow as 16-bit little-endian numbers.
#include <cstdint>
#include <vector>

#include "capriccio/tablet/hid_descriptor.h"

namespace capriccio::test {

/// The layout a descriptor of the mock tablet would give, X in [0, x_max], Y in [0, y_max],
/// pressure in [0, pressure_max].
inline tablet::PenReportLayout mock_pen_layout(std::int64_t x_max, std::int64_t y_max,
                                               std::int64_t pressure_max) {
    tablet::PenReportLayout l{.report_id = 1, .size_bytes = 8};
    auto field = [](std::uint32_t at, std::uint8_t size, std::int64_t max) {
        tablet::PenField f;
        f.pieces[0] = {.offset = at, .size = size};
        f.piece_count = 1;
        f.logical_max = max;
        return f;
    };
    using U = tablet::PenUsage;
    l.field(U::TipSwitch) = field(8, 1, 1);
    l.field(U::InRange) = field(9, 1, 1);
    l.field(U::Barrel1) = field(10, 1, 1);
    l.field(U::X) = field(16, 16, x_max);
    l.field(U::Y) = field(32, 16, y_max);
    l.field(U::TipPressure) = field(48, 16, pressure_max);
    return l;
}

/// One report of the mock tablet.
inline std::vector<std::uint8_t> mock_pen_report(bool tip, bool near, int x, int y, int pressure) {
    return {0x01,
            std::uint8_t((tip ? 1 : 0) | (near ? 2 : 0)),
            std::uint8_t(x & 0xFF),
            std::uint8_t(x >> 8),
            std::uint8_t(y & 0xFF),
            std::uint8_t(y >> 8),
            std::uint8_t(pressure & 0xFF),
            std::uint8_t(pressure >> 8)};
}

} // namespace capriccio::test
