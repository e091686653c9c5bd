#include "capriccio/tablet/tablet_quirks.h"

#include <array>

namespace capriccio::tablet {
namespace {

// Each entry is backed by recordings or descriptors in ../shared/data/hid (see docs/tablets.md).
constexpr std::array<QuirkEntry, 3> kQuirks{{
    {.vid = 0x256C,
     .pid = 0x006D,
     .device = "Huion HS610 and the other Huion/Gaomon tablets sharing 256c:006d",
     .why = "tilt is declared -127..127 but the recorded pens never pass -60..60",
     .quirks = {.tilt_degrees = 60}},
    {.vid = 0x256C,
     .pid = 0x006B,
     .device = "Huion Kamvas Pro 19",
     .why = "the second side button is reported as Secondary Tip Switch",
     .quirks = {.tilt_degrees = 60, .secondary_tip_is_barrel = true}},
    {.vid = 0x172F,
     .pid = 0x0052,
     .device = "Waltop 172f:0052 (Yiynova MSP19)",
     .why = "pressure 0..1023 is sent big-endian: read little-endian it reaches 65283",
     .quirks = {.pressure_big_endian = true, .pressure_max = 1023}},
}};

} // namespace

std::span<const QuirkEntry> quirk_table() noexcept {
    return kQuirks;
}

TabletQuirks quirks_for(std::uint16_t vid, std::uint16_t pid) noexcept {
    for (const QuirkEntry& e : kQuirks)
        if (e.vid == vid && e.pid == pid)
            return e.quirks;
    return {};
}

} // namespace capriccio::tablet
