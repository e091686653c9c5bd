#include "capriccio/tablet/vendor_protocols.h"

#include "capriccio/core/error.h"

#include <algorithm>
#include <string>

namespace capriccio::tablet {
namespace {

/// A field of `size` bits at byte `byte`, bit `bit` (least significant first).
PenField bits(std::uint32_t byte, std::uint32_t bit, std::uint8_t size, bool is_signed = false) {
    PenField f;
    f.pieces[0] = {.offset = byte * 8 + bit, .size = size};
    f.piece_count = 1;
    f.is_signed = is_signed;
    f.logical_min = is_signed ? -(std::int64_t(1) << (size - 1)) : 0;
    f.logical_max = is_signed ? (std::int64_t(1) << (size - 1)) - 1 : (std::int64_t(1) << size) - 1;
    f.physical_min = f.logical_min;
    f.physical_max = f.logical_max;
    return f;
}

/// A switch: one bit.
PenField flag(std::uint32_t byte, std::uint32_t bit) {
    return bits(byte, bit, 1);
}

/// A value in two or three pieces of whole bytes, least significant first.
PenField bytes(std::initializer_list<std::uint32_t> at) {
    PenField f;
    for (std::uint32_t b : at)
        f.pieces[f.piece_count++] = {.offset = b * 8, .size = 8};
    f.logical_max = (std::int64_t(1) << (8 * at.size())) - 1;
    f.physical_max = f.logical_max;
    return f;
}

/// Tilt as int8 degrees (the UC-Logic and XP-Pen convention), really ±60.
PenField tilt(std::uint32_t byte) {
    PenField f = bits(byte, 0, 8, true);
    f.logical_min = f.physical_min = -60;
    f.logical_max = f.physical_max = 60;
    f.unit = 0x14;
    return f;
}

PenReportLayout layout(std::uint8_t id, std::uint32_t size, std::int32_t match_byte,
                       std::uint8_t mask, std::uint8_t value,
                       std::initializer_list<std::pair<PenUsage, PenField>> fields) {
    PenReportLayout l{.report_id = id, .size_bytes = size};
    l.match_byte = match_byte;
    l.match_mask = mask;
    l.match_value = value;
    for (const auto& [u, f] : fields)
        l.field(u) = f;
    return l;
}

std::vector<VendorProtocol> make_table() {
    std::vector<VendorProtocol> t;
    // Huion / Gaomon "v2": reading string 200 (language 0x0409) returns the parameter block
    // and switches the tablet to report ID 8 on interface 0. Byte 1: 0x80 in range, bit 0 tip,
    // bits 1-2 side buttons; 0xE0/0xF0 are pad and dial packets. X = b2 | b3<<8 | b8<<16,
    // Y = b4 | b5<<8 | b9<<16, pressure b6 | b7<<8, tilt int8 b10, b11 (DIGImend HS610 dumps,
    // Linux hid-uclogic's "fragmented hi-res" template).
    t.push_back({
        .name = "huion-v2",
        .vid = 0x256C,
        .pids = {0x0064, 0x006D, 0x006E, 0x006F},
        .interface = 0,
        .init = InitKind::ReadString,
        .parameters = {{.string_index = 200,
                        .min_length = 12,
                        .x_max = {2, 3},
                        .y_max = {5, 3},
                        .pressure_max = {8, 2},
                        .resolution = {10, 2}}},
        .layouts = {layout(8, 12, 1, 0x70, 0x00,
                           {{PenUsage::InRange, flag(1, 7)},
                            {PenUsage::TipSwitch, flag(1, 0)},
                            {PenUsage::Barrel1, flag(1, 1)},
                            {PenUsage::Barrel2, flag(1, 2)},
                            {PenUsage::X, bytes({2, 3, 8})},
                            {PenUsage::Y, bytes({4, 5, 9})},
                            {PenUsage::TipPressure, bytes({6, 7})},
                            {PenUsage::XTilt, tilt(10)},
                            {PenUsage::YTilt, tilt(11)}})},
    });
    // XP-Pen "UGEE v2" (Deco 01 V2, Deco L, Deco Pro, Parblo A610 Pro): output report 02 b0 04
    // on interface 2, then string 100 holds the parameters; pens come as report ID 2 on
    // interface 2. Byte 1: 0xA0 in range, bit 0 tip, bits 1-2 side buttons (Linux hid-uclogic,
    // OpenTabletDriver's OutputInitReport "ArAE").
    t.push_back({
        .name = "ugee-v2",
        .vid = 0x28BD,
        .pids = {0x0902, 0x0905, 0x0909, 0x0933, 0x0934, 0x0935, 0x1903},
        .interface = 2,
        .init = InitKind::OutputReport,
        .init_interface = 2,
        .init_report = {0x02, 0xB0, 0x04, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00},
        .parameters = {{.string_index = 100,
                        .min_length = 12,
                        .x_max = {2, 2},
                        .y_max = {4, 2},
                        .pressure_max = {8, 2},
                        .resolution = {10, 2},
                        .buttons = {6, 1}}},
        .layouts = {layout(2, 10, 1, 0xC0, 0x80,
                           {{PenUsage::InRange, flag(1, 5)},
                            {PenUsage::TipSwitch, flag(1, 0)},
                            {PenUsage::Barrel1, flag(1, 1)},
                            {PenUsage::Barrel2, flag(1, 2)},
                            {PenUsage::X, bytes({2, 3})},
                            {PenUsage::Y, bytes({4, 5})},
                            {PenUsage::TipPressure, bytes({6, 7})},
                            {PenUsage::XTilt, tilt(8)},
                            {PenUsage::YTilt, tilt(9)}}),
                    // out of range: byte 1 is 0xC0 and says nothing else
                    layout(2, 10, 1, 0xFF, 0xC0,
                           {{PenUsage::InRange, flag(1, 5)},
                            {PenUsage::X, bytes({2, 3})},
                            {PenUsage::Y, bytes({4, 5})}})},
    });
    // Wacom Graphire class (PenPartner 2 / PenStation2, Graphire, Volito): SET_FEATURE 02 02
    // enters native mode; report ID 2, byte 1: bit 7 proximity, bit 0 tip, bits 1-2 side
    // buttons, bits 5-6 the tool (1 eraser, 2 mouse: not a pen); X b2-b3, Y b4-b5, pressure
    // b6 | (b7 & 3) << 8 (Linux wacom_graphire_irq; the PenPartner hidrecord). The maxima are
    // per model, from OpenTabletDriver's configurations and the linuxwacom README.
    t.push_back({
        .name = "wacom-graphire",
        .vid = 0x056A,
        .pids = {0x0010, 0x0011, 0x0013, 0x0014, 0x0015, 0x0061},
        .interface = 0,
        .init = InitKind::SetFeature,
        .init_interface = 0,
        .init_report = {0x02, 0x02},
        .layouts = {layout(2, 8, 1, 0x40, 0x00,
                           {{PenUsage::InRange, flag(1, 7)},
                            {PenUsage::TipSwitch, flag(1, 0)},
                            {PenUsage::Barrel1, flag(1, 1)},
                            {PenUsage::Barrel2, flag(1, 2)},
                            {PenUsage::Invert, flag(1, 5)},
                            {PenUsage::X, bytes({2, 3})},
                            {PenUsage::Y, bytes({4, 5})},
                            {PenUsage::TipPressure,
                             [] {
                                 PenField p = bytes({6});
                                 p.pieces[1] = {.offset = 7 * 8, .size = 2};
                                 p.piece_count = 2;
                                 return p;
                             }()}})},
        .fixed_pids = {0x0010, 0x0011, 0x0013, 0x0014, 0x0015, 0x0061},
        .fixed_maxima = {{10208, 7424, 511},
                         {10208, 7424, 511},
                         {10208, 7424, 511},
                         {16704, 12064, 511},
                         {10208, 7424, 511},
                         {3250, 2320, 255}},
    });
    return t;
}

const std::vector<VendorProtocol>& table() {
    static const std::vector<VendorProtocol> t = make_table();
    return t;
}

std::int64_t read_le(std::span<const std::uint8_t> s, ByteField f) {
    std::int64_t v = 0;
    for (std::size_t i = 0; i < f.size; ++i)
        v |= std::int64_t(s[f.offset + i]) << (8 * i);
    return v;
}

void set_max(PenField& f, std::int64_t max) {
    if (f.present()) {
        f.logical_max = max;
        f.physical_max = max;
    }
}

} // namespace

std::span<const VendorProtocol> vendor_protocols() {
    return table();
}

const VendorProtocol* find_vendor_protocol(std::uint16_t vid, std::uint16_t pid) {
    for (const VendorProtocol& p : table())
        if (p.vid == vid &&
            (p.pids.empty() || std::find(p.pids.begin(), p.pids.end(), pid) != p.pids.end()))
            return &p;
    return nullptr;
}

const VendorProtocol* find_vendor_protocol(std::string_view name) {
    for (const VendorProtocol& p : table())
        if (p.name == name)
            return &p;
    return nullptr;
}

VendorParameters parse_parameters(const ParameterBlock& block, std::span<const std::uint8_t> s) {
    const std::string where = "string descriptor " + std::to_string(block.string_index);
    if (s.size() < block.min_length)
        throw FormatError(where, "parameter block of " + std::to_string(s.size()) +
                                     " bytes, expected at least " +
                                     std::to_string(block.min_length));
    for (ByteField f :
         {block.x_max, block.y_max, block.pressure_max, block.resolution, block.buttons})
        if (std::size_t(f.offset) + f.size > s.size())
            throw FormatError(where, "parameter block too short");
    VendorParameters p{.x_max = read_le(s, block.x_max),
                       .y_max = read_le(s, block.y_max),
                       .pressure_max = read_le(s, block.pressure_max),
                       .resolution_lpi = read_le(s, block.resolution),
                       .buttons = int(read_le(s, block.buttons))};
    if (p.x_max <= 0 || p.y_max <= 0 || p.pressure_max <= 0)
        throw FormatError(where, "parameter block gives a zero maximum");
    return p;
}

std::optional<VendorParameters> fixed_parameters(const VendorProtocol& protocol,
                                                 std::uint16_t pid) {
    for (std::size_t i = 0; i < protocol.fixed_pids.size() && i < protocol.fixed_maxima.size(); ++i)
        if (protocol.fixed_pids[i] == pid)
            return protocol.fixed_maxima[i];
    if (protocol.fixed.x_max > 0)
        return protocol.fixed;
    return std::nullopt;
}

PenDecoder vendor_decoder(const VendorProtocol& protocol, const VendorParameters& parameters,
                          const TabletQuirks& quirks) {
    std::vector<PenReportLayout> layouts = protocol.layouts;
    for (PenReportLayout& l : layouts) {
        set_max(l.field(PenUsage::X), parameters.x_max);
        set_max(l.field(PenUsage::Y), parameters.y_max);
        set_max(l.field(PenUsage::TipPressure), parameters.pressure_max);
        if (parameters.resolution_lpi > 0)
            for (PenUsage u : {PenUsage::X, PenUsage::Y}) {
                // Physical size in 0.001 inch, as Linux derives it: max * 1000 / resolution.
                PenField& f = l.field(u);
                f.physical_max = f.logical_max * 1000 / parameters.resolution_lpi;
                f.unit = 0x13;
                f.unit_exponent = -3;
            }
    }
    return PenDecoder(std::move(layouts), quirks);
}

} // namespace capriccio::tablet
