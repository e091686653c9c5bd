#pragma once
/// Turns input reports into PenSamples through PenReportLayouts, from a parsed descriptor or
/// from a vendor protocol's table entry, with the device's quirks applied once, up front.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "capriccio/tablet/hid_descriptor.h"
#include "capriccio/tablet/pen_sample.h"
#include "capriccio/tablet/tablet_quirks.h"

namespace capriccio::tablet {

/// What a tablet can report, for listings and the mapping to the window.
struct PenCapabilities {
    std::int64_t x_max = 0, y_max = 0, pressure_max = 0; ///< logical maxima
    double width_mm = 0, height_mm = 0;                  ///< active area, 0 when unknown
    bool pressure = false, tilt = false, twist = false, eraser = false;
    int buttons = 0; ///< side buttons
};

class PenDecoder {
public:
    PenDecoder() = default;
    /// `layouts` are corrected by `quirks` here, once.
    explicit PenDecoder(std::vector<PenReportLayout> layouts, const TabletQuirks& quirks = {});

    /// A sample when `report` is one of the pen reports, nullopt otherwise (pad buttons, mouse
    /// mode, a report too short for its layout). Reads only inside `report`. Thread-safe.
    std::optional<PenSample> decode(std::span<const std::uint8_t> report,
                                    double time) const noexcept;

    const std::vector<PenReportLayout>& layouts() const noexcept { return m_layouts; }
    bool empty() const noexcept { return m_layouts.empty(); }
    /// Of the richest layout (the one with the largest pressure range).
    PenCapabilities capabilities() const noexcept;

private:
    std::vector<PenReportLayout> m_layouts;
    TabletQuirks m_quirks;
};

/// The raw value of `field` in `report`: pieces joined least significant first, sign-extended
/// when the field is signed; 0 where the report is too short.
std::int64_t field_value(const PenField& field, std::span<const std::uint8_t> report) noexcept;

/// The physical size of a field's range in millimetres, 0 when its unit is not a length.
double field_length_mm(const PenField& field) noexcept;

} // namespace capriccio::tablet
