#pragma once
/// Tablets whose pen data arrives in vendor-specific reports, as a table: which devices, the
/// initialisation step that switches them into that mode, where the device's parameter string
/// keeps its maxima, and the report layout (PenReportLayout, decoded by PenDecoder like any
/// descriptor). Adding a model is adding data, not code.
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "capriccio/tablet/hid_descriptor.h"
#include "capriccio/tablet/pen_decoder.h"

namespace capriccio::tablet {

/// How a tablet is switched into its vendor mode.
enum class InitKind {
    None,
    ReadString,   ///< reading a string descriptor (Huion/Gaomon: 200, older ones 100)
    OutputReport, ///< an output report, then the parameter string (XP-Pen UGEE v2)
    SetFeature,   ///< SET_REPORT(feature) (Wacom before ~2016: 02 02 enters native mode)
};

/// A little-endian unsigned value at `offset` (bytes, the 2-byte descriptor header included).
struct ByteField {
    std::uint8_t offset = 0;
    std::uint8_t size = 0; ///< 0: absent
};

/// Where a parameter string descriptor keeps the tablet's maxima.
struct ParameterBlock {
    std::uint8_t string_index = 0;
    std::uint8_t min_length = 0; ///< bytes, header included
    ByteField x_max, y_max, pressure_max, resolution, buttons;
};

/// What a parameter string says.
struct VendorParameters {
    std::int64_t x_max = 0, y_max = 0, pressure_max = 0;
    std::int64_t resolution_lpi = 0; ///< lines per inch, 0 when unknown
    int buttons = 0;                 ///< frame (pad) buttons
};

/// One row of the table.
struct VendorProtocol {
    std::string_view name;
    std::uint16_t vid = 0;
    std::vector<std::uint16_t> pids; ///< empty: every product of the vendor
    int interface = 0;               ///< the interface whose interrupt-IN endpoint carries pens
    InitKind init = InitKind::None;
    int init_interface = 0;                 ///< OutputReport / SetFeature target
    std::vector<std::uint8_t> init_report;  ///< OutputReport / SetFeature bytes (id first)
    std::vector<ParameterBlock> parameters; ///< tried in order; empty: fixed maxima
    VendorParameters fixed{};               ///< when `parameters` is empty
    /// The packets: the pen first, then any others (out of range); maxima fill each of them.
    std::vector<PenReportLayout> layouts;
    std::vector<std::uint16_t> fixed_pids{}; ///< per-product maxima (same order as fixed_maxima)
    std::vector<VendorParameters> fixed_maxima{};
};

/// The whole table.
std::span<const VendorProtocol> vendor_protocols();

/// The protocol for a device, or null.
const VendorProtocol* find_vendor_protocol(std::uint16_t vid, std::uint16_t pid);
/// The protocol called `name` (for --vendor on the command line), or null.
const VendorProtocol* find_vendor_protocol(std::string_view name);

/// Reads the maxima from a parameter string descriptor (bLength, bDescriptorType, data).
/// Throws FormatError when it is shorter than the block needs or a maximum is zero.
VendorParameters parse_parameters(const ParameterBlock& block,
                                  std::span<const std::uint8_t> string_descriptor);

/// The protocol's fixed maxima for `pid` (Wacom's per-model table), or nullopt.
std::optional<VendorParameters> fixed_parameters(const VendorProtocol& protocol, std::uint16_t pid);

/// A decoder for the protocol with these maxima (quirks for the device applied too).
PenDecoder vendor_decoder(const VendorProtocol& protocol, const VendorParameters& parameters,
                          const TabletQuirks& quirks = {});

} // namespace capriccio::tablet
