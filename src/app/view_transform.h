#pragma once
/// Where the image lies in the window: zoom and pan of the canvas view.
#include <glm/vec2.hpp>

namespace capriccio::app {

/// An axis-aligned rectangle in window coordinates (screen units, origin top-left, y down).
struct ScreenRect {
    double x = 0, y = 0, width = 0, height = 0;
    bool contains(glm::dvec2 p) const noexcept {
        return p.x >= x && p.y >= y && p.x < x + width && p.y < y + height;
    }
    glm::dvec2 centre() const noexcept { return {x + width / 2, y + height / 2}; }
    bool operator==(const ScreenRect&) const = default;
};

/// The mapping screen = origin + image · zoom between image pixel coordinates (x right, y down;
/// pixel (i, j) covers [i, i+1) × [j, j+1)) and window coordinates, inside a viewport. Zoom is
/// screen units per image pixel, within [kMinZoom, kMaxZoom]. Until the user zooms or pans, the
/// view stays fitted to the viewport as that changes size.
class ViewTransform {
public:
    static constexpr double kMinZoom = 1.0 / 16;
    static constexpr double kMaxZoom = 16;
    /// Wheel steps that double the zoom.
    static constexpr double kStepsPerOctave = 4;

    /// The area the canvas is shown in. A fitted view refits; otherwise the image point at the
    /// viewport's centre stays there.
    void set_viewport(const ScreenRect& viewport) noexcept;
    /// The image's size in pixels; fits the view.
    void set_image_size(int width, int height) noexcept;

    const ScreenRect& viewport() const noexcept { return m_viewport; }
    double zoom() const noexcept { return m_zoom; }
    /// The window position of image point (0, 0).
    glm::dvec2 origin() const noexcept;
    /// True while the view follows the viewport's size (after fit(), before any zoom or pan).
    bool fitted() const noexcept { return m_fitted; }
    int image_width() const noexcept { return m_width; }
    int image_height() const noexcept { return m_height; }

    glm::dvec2 screen_to_image(glm::dvec2 screen) const noexcept;
    glm::dvec2 image_to_screen(glm::dvec2 image) const noexcept;
    /// The image's rectangle in window coordinates.
    ScreenRect image_rect() const noexcept;

    /// Sets the zoom (clamped) keeping the image point under `screen` where it is.
    void zoom_about(glm::dvec2 screen, double zoom) noexcept;
    /// Zooms by `steps` wheel steps (2^(steps / kStepsPerOctave)) about `screen`.
    void zoom_steps(glm::dvec2 screen, double steps) noexcept;
    /// Moves the image by `delta` screen units.
    void pan_by(glm::dvec2 delta) noexcept;
    /// The whole image, centred, as large as fits (within the zoom range).
    void fit() noexcept;
    /// 100 %: one image pixel per screen unit, about the viewport's centre, on whole units.
    void actual_pixels() noexcept;
    /// The zoom fit() chooses.
    double fit_zoom() const noexcept;

private:
    ScreenRect m_viewport{0, 0, 1, 1};
    int m_width = 1, m_height = 1;
    double m_zoom = 1;
    glm::dvec2 m_pan{0.0}; ///< origin() − viewport top-left
    bool m_fitted = true;
};

} // namespace capriccio::app
