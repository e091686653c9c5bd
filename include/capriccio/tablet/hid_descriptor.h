#pragma once
/// HID report descriptors, read generically: which bits of which input report hold a pen's
/// position, pressure, switches, tilt and twist. Vendor protocols (vendor_protocols.h) describe
/// their reports with these same types, so one decoder (pen_decoder.h) serves every tablet.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace capriccio::tablet {

/// What a pen report can say. Buttons 1..3 of the Button page fill Tip/Barrel1/Barrel2 when the
/// report has no Digitizer switches (the "mouse with pressure" reports of UC-Logic and XP-Pen).
enum class PenUsage : std::uint8_t {
    X,
    Y,
    TipPressure,
    TipSwitch,
    InRange,
    Barrel1,
    Barrel2,
    Barrel3,
    Invert,
    Eraser,
    SecondaryTip,
    XTilt,
    YTilt,
    Twist,
};
inline constexpr std::size_t kPenUsageCount = 14;

/// "x", "tip_pressure", ... (for listings and JSON).
std::string_view pen_usage_name(PenUsage usage) noexcept;

/// A run of bits in a report, counted from bit 0 of byte 0 (the report id byte when the device
/// uses report ids), least significant bit first as HID packs them.
struct BitRange {
    std::uint32_t offset = 0;
    std::uint8_t size = 0; ///< 1..32
};

/// One value of a report. Most fields are one BitRange; UC-Logic's high-resolution X and Y put
/// their high byte elsewhere, so a field may have up to three pieces, least significant first.
struct PenField {
    std::array<BitRange, 3> pieces{};
    std::uint8_t piece_count = 0; ///< 0: the report does not carry this usage
    bool is_signed = false;       ///< two's complement (logical minimum below zero)
    std::int64_t logical_min = 0;
    std::int64_t logical_max = 0;
    std::int64_t physical_min = 0;
    std::int64_t physical_max = 0;
    std::uint32_t unit = 0;        ///< HID unit code (0x13 inch, 0x11 cm, 0x14 degrees)
    std::int8_t unit_exponent = 0; ///< physical values are in unit * 10^exponent

    bool present() const noexcept { return piece_count > 0; }
    std::uint32_t bit_count() const noexcept;
    /// The largest bit (exclusive) any piece reaches.
    std::uint32_t end_bit() const noexcept;
};

/// An input report that carries a pen, with every field found in it.
struct PenReportLayout {
    std::uint8_t report_id = 0;   ///< 0: the device sends no report id byte
    std::uint32_t size_bytes = 0; ///< including the report id byte
    std::array<PenField, kPenUsageCount> fields{};
    /// Vendor reports share one report id between pen and pad packets: a report is this
    /// layout's only when (byte[match_byte] & match_mask) == match_value. -1: no test.
    std::int32_t match_byte = -1;
    std::uint8_t match_mask = 0;
    std::uint8_t match_value = 0;

    const PenField& field(PenUsage u) const noexcept { return fields[std::size_t(u)]; }
    PenField& field(PenUsage u) noexcept { return fields[std::size_t(u)]; }
    bool has(PenUsage u) const noexcept { return field(u).present(); }
};

/// Any input report the descriptor declares, pen or not (for listings).
struct InputReportInfo {
    std::uint8_t report_id = 0;
    std::uint32_t size_bytes = 0;  ///< including the report id byte
    std::uint32_t application = 0; ///< usage page << 16 | usage of its application collection
};

/// What a report descriptor declares.
struct ReportDescriptor {
    bool uses_report_ids = false;
    std::vector<PenReportLayout> pen_reports;   ///< by report id
    std::vector<InputReportInfo> input_reports; ///< by report id
    std::vector<std::uint32_t> applications;    ///< top-level collections, page << 16 | usage

    /// The pen layout for `report_id`, or null.
    const PenReportLayout* pen_report(std::uint8_t report_id) const noexcept;
    /// True when no pen report was found and some application collection is on a vendor page
    /// (0xFF00..0xFFFF): the tablet needs a vendor protocol.
    bool vendor_only() const noexcept;
};

/// Largest input report accepted (bytes, with the id byte); USB HID interrupt reports are far
/// smaller, so a larger declaration is hostile or broken.
inline constexpr std::uint32_t kMaxReportBytes = 4096;

/// Parses a HID report descriptor. Short and long items, Push/Pop, Usage Minimum/Maximum,
/// 4-byte extended usages and logical maxima, signed and unsigned ranges. Wacom's vendor page
/// 0xFF0D is read as Linux reads it: FF0D:00uu is Digitizer uu and FF0D:01uu Generic Desktop uu.
/// Throws FormatError (path "report descriptor", naming the byte offset) on truncated items,
/// unbalanced collections or Pop, ranges beyond kMaxReportBytes or nesting beyond 64 levels; it
/// never reads outside `bytes`.
ReportDescriptor parse_report_descriptor(std::span<const std::uint8_t> bytes);

} // namespace capriccio::tablet
