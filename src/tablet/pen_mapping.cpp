#include "capriccio/tablet/pen_mapping.h"

#include <algorithm>

#include <glm/common.hpp>

namespace capriccio::tablet {

glm::dvec2 map_to_window(glm::dvec2 t, glm::dvec2 window, double aspect,
                         bool keep_aspect) noexcept {
    glm::dvec2 lo{0.0}, size{1.0}; // the part of the tablet (0..1) that covers the window
    if (keep_aspect && aspect > 0 && window.x > 0 && window.y > 0) {
        const double window_aspect = window.x / window.y;
        if (window_aspect < aspect)
            size.x = window_aspect / aspect; // a narrower window: use the tablet's middle
        else
            size.y = aspect / window_aspect;
        lo = (glm::dvec2(1.0) - size) * 0.5;
    }
    const glm::dvec2 u = glm::clamp((t - lo) / size, glm::dvec2(0.0), glm::dvec2(1.0));
    return u * window;
}

double tablet_aspect(const PenCapabilities& caps) noexcept {
    if (caps.width_mm > 0 && caps.height_mm > 0)
        return caps.width_mm / caps.height_mm;
    if (caps.x_max > 0 && caps.y_max > 0)
        return double(caps.x_max) / double(caps.y_max);
    return 1.6;
}

std::vector<PointerEvent> PenMapper::map(const PenSample& s, glm::dvec2 window) {
    std::vector<PointerEvent> out;
    const bool near = s.in_range || s.tip;
    const float pressure = std::clamp(m_settings.pressure_curve(s.pressure), 0.0f, 1.0f);
    if (near && !s.unplugged)
        m_last = map_to_window({s.x, s.y}, window, m_aspect, m_settings.keep_aspect);
    const auto event = [&](PointerEventKind kind, PointerButton b = PointerButton::Left) {
        out.push_back(
            {.kind = kind, .position = m_last, .pressure = pressure, .button = b, .time = s.time});
    };
    if (near && s.eraser != m_eraser && !m_pressed) {
        m_eraser = s.eraser;
        event(m_eraser ? PointerEventKind::EraserSelected : PointerEventKind::EraserLeft);
    }
    if (near)
        event(PointerEventKind::Move);
    if (s.tip && !m_pressed) {
        // A side button held when the tip touches makes the drag that button's.
        PointerButton b = PointerButton::Left;
        if (s.buttons & kBarrel1)
            b = m_settings.barrel1;
        else if (s.buttons & kBarrel2)
            b = m_settings.barrel2;
        m_pressed = b;
        event(PointerEventKind::Press, b);
    } else if (!s.tip && m_pressed) {
        event(PointerEventKind::Release, *m_pressed);
        m_pressed.reset();
    }
    if (!near && m_eraser) {
        m_eraser = false;
        event(PointerEventKind::EraserLeft);
    }
    return out;
}

} // namespace capriccio::tablet
