#pragma once
/// Corrections for descriptors that lie, by USB vendor and product id. Data, not code: each
/// entry says which declared property is wrong and what it really is.
#include <cstdint>
#include <span>
#include <string_view>

namespace capriccio::tablet {

struct TabletQuirks {
    /// Tilt really spans ±this many degrees although the descriptor declares more (0: trust it).
    float tilt_degrees = 0;
    /// The Invert / Eraser usages are the second side button, not the eraser end.
    bool invert_is_barrel = false;
    /// Secondary Tip Switch is the second side button.
    bool secondary_tip_is_barrel = false;
    /// The 16-bit pressure field is big-endian (values far above the declared maximum).
    bool pressure_big_endian = false;
    /// The real pressure maximum when the declared one is wrong (0: trust it).
    std::int64_t pressure_max = 0;
};

struct QuirkEntry {
    std::uint16_t vid = 0, pid = 0;
    std::string_view device; ///< who it was seen on
    std::string_view why;    ///< the evidence
    TabletQuirks quirks;
};

/// The table itself, for listings and docs.
std::span<const QuirkEntry> quirk_table() noexcept;
/// The corrections for a device (all defaults when it has none).
TabletQuirks quirks_for(std::uint16_t vid, std::uint16_t pid) noexcept;

} // namespace capriccio::tablet
