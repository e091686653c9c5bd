#include "capriccio/tablet/pen_decoder.h"

#include <algorithm>
#include <cmath>

namespace capriccio::tablet {
namespace {

constexpr std::uint32_t kUnitDegrees = 0x14; // English rotation: degrees

/// Moves `from` into `to` when `to` is free (a side button reported under another usage).
void move_field(PenReportLayout& layout, PenUsage from, PenUsage to) {
    if (!layout.has(from))
        return;
    if (!layout.has(to))
        layout.field(to) = layout.field(from);
    layout.field(from) = {};
}

void apply_quirks(PenReportLayout& layout, const TabletQuirks& q) {
    PenField& pressure = layout.field(PenUsage::TipPressure);
    if (q.pressure_big_endian && pressure.piece_count == 1 && pressure.pieces[0].size == 16) {
        const std::uint32_t at = pressure.pieces[0].offset;
        pressure.pieces[0] = {.offset = at + 8, .size = 8};
        pressure.pieces[1] = {.offset = at, .size = 8};
        pressure.piece_count = 2;
    }
    if (q.pressure_max > 0 && pressure.present()) {
        pressure.logical_max = q.pressure_max;
        pressure.physical_max = q.pressure_max;
    }
    if (q.tilt_degrees > 0)
        for (PenUsage u : {PenUsage::XTilt, PenUsage::YTilt}) {
            PenField& f = layout.field(u);
            if (!f.present())
                continue;
            // The raw values are degrees already; only the declared range is wrong.
            const auto t = std::int64_t(q.tilt_degrees);
            f.logical_min = f.physical_min = -t;
            f.logical_max = f.physical_max = t;
            f.unit = kUnitDegrees;
            f.unit_exponent = 0;
        }
    if (q.invert_is_barrel) {
        move_field(layout, PenUsage::Invert, PenUsage::Barrel2);
        move_field(layout, PenUsage::Eraser, PenUsage::Barrel2);
    }
    if (q.secondary_tip_is_barrel)
        move_field(layout, PenUsage::SecondaryTip, PenUsage::Barrel2);
}

double pow10(int e) noexcept {
    return std::pow(10.0, double(e));
}

/// 0..1 across the logical range, clamped.
double normalised(const PenField& f, std::int64_t raw) noexcept {
    if (f.logical_max <= f.logical_min)
        return 0;
    const double t = double(raw - f.logical_min) / double(f.logical_max - f.logical_min);
    return std::clamp(t, 0.0, 1.0);
}

/// Degrees for tilt and twist: through the physical range when the unit says degrees, else the
/// raw value (the Huion / XP-Pen convention: int8 degrees with no unit).
float degrees(const PenField& f, std::int64_t raw) noexcept {
    if ((f.unit & 0xFF) != kUnitDegrees || f.logical_max <= f.logical_min)
        return float(raw);
    // Clamped: a pen past the declared range (HS610 buttons dump: 120) is at its limit.
    const double t =
        std::clamp(double(raw - f.logical_min) / double(f.logical_max - f.logical_min), 0.0, 1.0);
    const double physical = double(f.physical_min) + t * double(f.physical_max - f.physical_min);
    return float(physical * pow10(f.unit_exponent));
}

bool bit(const PenReportLayout& l, PenUsage u, std::span<const std::uint8_t> r) noexcept {
    return l.has(u) && field_value(l.field(u), r) != 0;
}

bool matches(const PenReportLayout& l, std::span<const std::uint8_t> report) noexcept {
    if (report.empty() || (l.report_id != 0 && report[0] != l.report_id))
        return false;
    if (l.match_byte >= 0 && (std::size_t(l.match_byte) >= report.size() ||
                              (report[std::size_t(l.match_byte)] & l.match_mask) != l.match_value))
        return false;
    std::uint32_t end = 0;
    for (const PenField& f : l.fields)
        end = std::max(end, f.end_bit());
    return end <= report.size() * 8;
}

} // namespace

std::int64_t field_value(const PenField& field, std::span<const std::uint8_t> report) noexcept {
    std::uint64_t value = 0;
    std::uint32_t shift = 0;
    for (std::size_t p = 0; p < field.piece_count && p < field.pieces.size(); ++p) {
        const BitRange& r = field.pieces[p];
        if (r.size == 0 || r.size > 32 || std::uint64_t(r.offset) + r.size > report.size() * 8)
            return 0;
        for (std::uint32_t i = 0; i < r.size; ++i) {
            const std::uint32_t b = r.offset + i;
            value |= std::uint64_t((report[b / 8] >> (b % 8)) & 1) << (shift + i);
        }
        shift += r.size;
    }
    if (field.is_signed && shift > 0 && shift < 64 && (value >> (shift - 1)) & 1)
        return std::int64_t(value) - (std::int64_t(1) << shift);
    return std::int64_t(value);
}

double field_length_mm(const PenField& f) noexcept {
    const std::uint32_t system = f.unit & 0xF, length = (f.unit >> 4) & 0xF;
    if (length == 0 || (system != 1 && system != 3))
        return 0;
    const double per_unit = system == 1 ? 10.0 : 25.4; // cm or inch
    return double(f.physical_max - f.physical_min) * pow10(f.unit_exponent) * per_unit;
}

PenDecoder::PenDecoder(std::vector<PenReportLayout> layouts, const TabletQuirks& quirks)
    : m_layouts(std::move(layouts)), m_quirks(quirks) {
    for (PenReportLayout& l : m_layouts)
        apply_quirks(l, m_quirks);
}

std::optional<PenSample> PenDecoder::decode(std::span<const std::uint8_t> report,
                                            double time) const noexcept {
    for (const PenReportLayout& l : m_layouts) {
        if (!matches(l, report))
            continue;
        PenSample s;
        s.time = time;
        s.report_id = l.report_id;
        const PenField& fx = l.field(PenUsage::X);
        const PenField& fy = l.field(PenUsage::Y);
        s.x_raw = field_value(fx, report);
        s.y_raw = field_value(fy, report);
        s.x = normalised(fx, s.x_raw);
        s.y = normalised(fy, s.y_raw);
        if (l.has(PenUsage::TipPressure)) {
            const PenField& fp = l.field(PenUsage::TipPressure);
            s.pressure_raw = field_value(fp, report);
            s.pressure = float(normalised(fp, s.pressure_raw));
        }
        if (l.has(PenUsage::XTilt))
            s.tilt_x =
                degrees(l.field(PenUsage::XTilt), field_value(l.field(PenUsage::XTilt), report));
        if (l.has(PenUsage::YTilt))
            s.tilt_y =
                degrees(l.field(PenUsage::YTilt), field_value(l.field(PenUsage::YTilt), report));
        if (l.has(PenUsage::Twist))
            s.twist =
                degrees(l.field(PenUsage::Twist), field_value(l.field(PenUsage::Twist), report));
        const bool eraser_switch = bit(l, PenUsage::Eraser, report);
        s.eraser = bit(l, PenUsage::Invert, report) || eraser_switch;
        // When inverted, the Eraser switch takes the Tip Switch's place (HID 1.11, 16.4).
        if (l.has(PenUsage::TipSwitch))
            s.tip = bit(l, PenUsage::TipSwitch, report) || eraser_switch;
        else
            s.tip = eraser_switch || s.pressure_raw > 0;
        s.in_range = l.has(PenUsage::InRange) ? bit(l, PenUsage::InRange, report) || s.tip : true;
        s.buttons = (bit(l, PenUsage::Barrel1, report) ? kBarrel1 : 0) |
                    (bit(l, PenUsage::Barrel2, report) ? kBarrel2 : 0) |
                    (bit(l, PenUsage::Barrel3, report) ? kBarrel3 : 0);
        return s;
    }
    return std::nullopt;
}

PenCapabilities PenDecoder::capabilities() const noexcept {
    PenCapabilities c;
    const PenReportLayout* best = nullptr;
    for (const PenReportLayout& l : m_layouts)
        if (!best || l.field(PenUsage::TipPressure).logical_max >
                         best->field(PenUsage::TipPressure).logical_max)
            best = &l;
    if (!best)
        return c;
    const PenReportLayout& l = *best;
    c.x_max = l.field(PenUsage::X).logical_max;
    c.y_max = l.field(PenUsage::Y).logical_max;
    c.pressure = l.has(PenUsage::TipPressure);
    c.pressure_max = l.field(PenUsage::TipPressure).logical_max;
    c.width_mm = field_length_mm(l.field(PenUsage::X));
    c.height_mm = field_length_mm(l.field(PenUsage::Y));
    c.tilt = l.has(PenUsage::XTilt) && l.has(PenUsage::YTilt);
    c.twist = l.has(PenUsage::Twist);
    c.eraser = l.has(PenUsage::Invert) || l.has(PenUsage::Eraser);
    c.buttons = int(l.has(PenUsage::Barrel1)) + int(l.has(PenUsage::Barrel2)) +
                int(l.has(PenUsage::Barrel3));
    return c;
}

} // namespace capriccio::tablet
