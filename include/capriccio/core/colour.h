#pragma once
/// Colour values and the sRGB transfer function. The working space is scene-linear Rec.709.
#include <cmath>

namespace capriccio {

/// A scene-linear RGB triple.
struct Rgb {
    float r = 0, g = 0, b = 0;
    bool operator==(const Rgb&) const = default;
};

/// A scene-linear RGBA pixel, colour premultiplied by alpha as in OpenEXR.
struct Rgba {
    float r = 0, g = 0, b = 0, a = 0;
    bool operator==(const Rgba&) const = default;
};

/// sRGB-encoded value in [0, 1] to linear.
inline float srgb_to_linear(float v) noexcept {
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}
/// Linear value to sRGB encoding (not clamped).
inline float linear_to_srgb(float v) noexcept {
    return v <= 0.0031308f ? v * 12.92f : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

} // namespace capriccio
