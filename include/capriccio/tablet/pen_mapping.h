#pragma once
/// From pen samples to pointer events in a window: the tablet's area mapped to the window
/// keeping its aspect ratio, pressure through the user's curve, the eraser end selecting the
/// eraser, side buttons bound to pointer buttons. The app turns these into its InputEvents, so a
/// pen drives exactly the path a mouse drives.
#include <optional>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>

#include "capriccio/paint/curve.h"
#include "capriccio/tablet/pen_decoder.h"
#include "capriccio/tablet/pen_sample.h"

namespace capriccio::tablet {

/// Pointer buttons, numbered as the app's MouseButton (GLFW's numbers).
enum class PointerButton : int { Left = 0, Right = 1, Middle = 2 };

struct PenMappingSettings {
    /// Pressure 0..1 in, brush pressure 0..1 out.
    paint::Curve pressure_curve = paint::Curve::identity();
    /// The button a stroke started with a side button held presses: right trains the tool's
    /// direction, middle pans (the app's bindings for those buttons).
    PointerButton barrel1 = PointerButton::Right;
    PointerButton barrel2 = PointerButton::Middle;
    /// Keep the tablet's aspect ratio: the largest centred part of the tablet with the window's
    /// shape covers the window. Off: the whole tablet stretches over the window.
    bool keep_aspect = true;
};

enum class PointerEventKind {
    Move,           ///< the pen moved (hovering or touching)
    Press,          ///< `button` went down (the tip touched)
    Release,        ///< `button` went up (the tip lifted, or the tablet was unplugged)
    EraserSelected, ///< the eraser end came near
    EraserLeft,     ///< the tip end is back (or the pen left while on the eraser end)
};

struct PointerEvent {
    PointerEventKind kind = PointerEventKind::Move;
    glm::dvec2 position{0.0}; ///< window coordinates, y down
    float pressure = 0;       ///< after the curve, 0..1
    PointerButton button = PointerButton::Left;
    double time = 0;
};

/// Where the tablet's normalised (0..1) position lands in a window of `window` size.
glm::dvec2 map_to_window(glm::dvec2 tablet01, glm::dvec2 window, double tablet_aspect,
                         bool keep_aspect) noexcept;

/// Width over height of the tablet's active area (millimetres when known, else logical units).
double tablet_aspect(const PenCapabilities& caps) noexcept;

/// The pen's state between samples. One per tablet; not thread-safe (call from the UI thread).
class PenMapper {
public:
    explicit PenMapper(PenMappingSettings settings = {}, double aspect = 1.6)
        : m_settings(std::move(settings)), m_aspect(aspect) {}

    /// The pointer events `sample` causes in a window of `window` size.
    std::vector<PointerEvent> map(const PenSample& sample, glm::dvec2 window);

    bool pressed() const noexcept { return m_pressed.has_value(); }
    const PenMappingSettings& settings() const noexcept { return m_settings; }
    /// New settings from the next sample on; a press in progress keeps its button until it
    /// ends.
    void set_settings(PenMappingSettings settings) { m_settings = std::move(settings); }

private:
    PenMappingSettings m_settings;
    double m_aspect;
    std::optional<PointerButton> m_pressed;
    bool m_eraser = false;
    glm::dvec2 m_last{0.0};
};

} // namespace capriccio::tablet
