#include "view_transform.h"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>

namespace capriccio::app {

void ViewTransform::set_viewport(const ScreenRect& viewport) noexcept {
    if (viewport == m_viewport)
        return;
    const glm::dvec2 keep = screen_to_image(m_viewport.centre());
    m_viewport = viewport;
    if (m_fitted) {
        fit();
        return;
    }
    m_pan = m_viewport.centre() - glm::dvec2(m_viewport.x, m_viewport.y) - keep * m_zoom;
}

void ViewTransform::set_image_size(int width, int height) noexcept {
    m_width = std::max(width, 1);
    m_height = std::max(height, 1);
    fit();
}

glm::dvec2 ViewTransform::origin() const noexcept {
    return glm::dvec2(m_viewport.x, m_viewport.y) + m_pan;
}

glm::dvec2 ViewTransform::screen_to_image(glm::dvec2 screen) const noexcept {
    return (screen - origin()) / m_zoom;
}

glm::dvec2 ViewTransform::image_to_screen(glm::dvec2 image) const noexcept {
    return origin() + image * m_zoom;
}

ScreenRect ViewTransform::image_rect() const noexcept {
    const glm::dvec2 o = origin();
    return {o.x, o.y, m_width * m_zoom, m_height * m_zoom};
}

void ViewTransform::zoom_about(glm::dvec2 screen, double zoom) noexcept {
    const glm::dvec2 fixed = screen_to_image(screen);
    m_zoom = std::clamp(zoom, kMinZoom, kMaxZoom);
    m_pan = screen - glm::dvec2(m_viewport.x, m_viewport.y) - fixed * m_zoom;
    m_fitted = false;
}

void ViewTransform::zoom_steps(glm::dvec2 screen, double steps) noexcept {
    zoom_about(screen, m_zoom * std::exp2(steps / kStepsPerOctave));
}

void ViewTransform::pan_by(glm::dvec2 delta) noexcept {
    m_pan += delta;
    m_fitted = false;
}

double ViewTransform::fit_zoom() const noexcept {
    const double z = std::min(m_viewport.width / m_width, m_viewport.height / m_height);
    return std::clamp(z, kMinZoom, kMaxZoom);
}

void ViewTransform::fit() noexcept {
    m_zoom = fit_zoom();
    // Whole screen units keep the picture from shimmering between neighbouring frames.
    m_pan = glm::round(
        (glm::dvec2(m_viewport.width, m_viewport.height) - glm::dvec2(m_width, m_height) * m_zoom) /
        2.0);
    m_fitted = true;
}

void ViewTransform::actual_pixels() noexcept {
    const glm::dvec2 centre = m_viewport.centre();
    zoom_about(centre, 1.0);
    m_pan = glm::round(m_pan);
}

} // namespace capriccio::app
