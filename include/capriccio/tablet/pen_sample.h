#pragma once
/// One decoded pen report, whatever protocol the tablet speaks.
#include <cstdint>

namespace capriccio::tablet {

/// Side buttons, as bits of PenSample::buttons.
inline constexpr std::uint32_t kBarrel1 = 0x1;
inline constexpr std::uint32_t kBarrel2 = 0x2;
inline constexpr std::uint32_t kBarrel3 = 0x4;

/// The pen at one report. Positions are normalised to the tablet's logical range (0 at the
/// left/top, 1 at the right/bottom); raw values are kept for diagnosis.
struct PenSample {
    double time = 0; ///< seconds (the reader's steady clock, or the recording's timestamps)
    std::uint8_t report_id = 0;
    std::int64_t x_raw = 0, y_raw = 0;
    double x = 0, y = 0; ///< 0..1
    std::int64_t pressure_raw = 0;
    float pressure = 0;        ///< 0..1, clamped (some tablets exceed their declared maximum)
    float tilt_x = 0;          ///< degrees, + towards the right
    float tilt_y = 0;          ///< degrees, + towards the user
    float twist = 0;           ///< degrees
    bool tip = false;          ///< touching the surface
    bool in_range = false;     ///< near enough to be tracked
    bool eraser = false;       ///< the eraser end (Invert or Eraser) is towards the tablet
    std::uint32_t buttons = 0; ///< kBarrel* bits
    /// The device went away while the pen was in range: this sample lifts the pen (tip and
    /// in_range false) so that a stroke in progress ends cleanly.
    bool unplugged = false;
};

} // namespace capriccio::tablet
