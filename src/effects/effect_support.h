#pragma once
// Small helpers shared by the effects' own files (internal to src/effects).
#include <algorithm>
#include <bit>
#include <cstdint>
#include <memory>
#include <string>

#include "capriccio/core/colour.h"
#include "capriccio/core/plane.h"
#include "capriccio/effects/effect.h"

namespace capriccio::effects {

/// A premultiplied pixel as straight RGB (black where alpha is 0).
inline Rgb straight(const Rgba& p) noexcept {
    const float inv = p.a > 0.0f ? 1.0f / p.a : 0.0f;
    return {p.r * inv, p.g * inv, p.b * inv};
}

/// Rec.709 luminance of straight linear RGB.
inline float luminance(const Rgb& c) noexcept {
    return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

/// c ? a : b on the bits. GCC moves floating-point work that only one arm of a plain select uses
/// under a branch, where (it may trap) the loop can no longer be vectorised.
inline float pick(bool c, float a, float b) noexcept {
    const std::int32_t m = -std::int32_t(c);
    return std::bit_cast<float>((std::bit_cast<std::int32_t>(a) & m) |
                                (std::bit_cast<std::int32_t>(b) & ~m));
}

inline float lerp(float a, float b, float t) noexcept {
    return a + (b - a) * t;
}
inline Rgb lerp(const Rgb& a, const Rgb& b, float t) noexcept {
    return {lerp(a.r, b.r, t), lerp(a.g, b.g, t), lerp(a.b, b.b, t)};
}

/// "strength": the largest effect scale; 0 changes nothing.
inline ParamSpec strength_param(
    double default_value = 1.0,
    std::string help = "how much of the effect applies where it is fullest; 0 changes nothing") {
    return {.key = "strength",
            .label = "Strength",
            .min = 0,
            .max = 1,
            .ui_min = 0,
            .ui_max = 1,
            .default_value = default_value,
            .help = std::move(help)};
}

/// A choice of the picture an effect reads: the input rendering, or the canvas as painted so far
/// (which changes while the effect paints, so effects copy what they read from it).
inline ParamSpec picture_choice_param(std::string key, std::string label, std::string help) {
    return {.key = std::move(key),
            .label = std::move(label),
            .type = ParamType::Choice,
            .default_value = std::string("input"),
            .help = std::move(help),
            .choices = {"input", "canvas"}};
}

/// A colour source that keeps its own copy of an image and returns it row by row.
class OwnedImageColour final : public paint::ColourSource {
public:
    explicit OwnedImageColour(Plane<Rgba> image) : m_image(std::move(image)) {}
    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        const Rgba* row = m_image.row(y).data();
        std::copy(row + x0, row + x1, out);
    }
    const Plane<Rgba>& image() const noexcept { return m_image; }

private:
    Plane<Rgba> m_image;
};

} // namespace capriccio::effects
