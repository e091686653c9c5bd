#pragma once
/// Pen tablets in the app: the samples of every tablet become InputEvents on the same queue the
/// GLFW callbacks fill, so a pen drives the tool controller exactly as a mouse does, with its
/// pressure. The eraser end selects the eraser and the tip end the brush again.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>

#include "capriccio/tablet/pen_mapping.h"
#include "capriccio/tablet/tablet_service.h"
#include "command.h"

namespace capriccio::app {

class InputQueue;

class TabletInput {
public:
    /// Starts looking for tablets (libusb, hot-plug), unless CAPRICCIO_NO_TABLETS is set in the
    /// environment. Never throws: without tablets the mouse works as before.
    TabletInput();
    ~TabletInput();
    TabletInput(const TabletInput&) = delete;
    TabletInput& operator=(const TabletInput&) = delete;

    /// Appends the pen's events since the last call to `queue`, in a window of `window` size
    /// (screen units), and returns the tool changes the eraser end asks for.
    std::vector<Command> pump(InputQueue& queue, glm::dvec2 window);
    /// A line for the status bar, once per situation (why no tablet is in use, or which is).
    std::optional<std::string> take_message();

    /// The pressure curve and button bindings new samples are mapped with.
    const tablet::PenMappingSettings& settings() const noexcept { return m_settings; }
    /// Applies `settings` from the next sample on, to every tablet (the Tablet panel's edits).
    void set_settings(const tablet::PenMappingSettings& settings);

    /// The tablets in use now, with what they can do.
    std::vector<std::pair<tablet::TabletDeviceInfo, tablet::PenCapabilities>> active() const;
    /// The last line take_message() gave (why no tablet is in use...), or empty.
    const std::string& last_message() const noexcept { return m_last_message; }
    /// The pen's pressure (0..1, before the curve) while a pen is near a tablet.
    std::optional<float> pen_pressure() const noexcept { return m_pen_pressure; }

    /// Looks for tablets on `bus` instead, between strokes (tests: a mock bus); null: no bus,
    /// `error` says why.
    void use_bus(std::unique_ptr<tablet::TabletBus> bus, const std::string& error = {});

private:
    std::unique_ptr<tablet::TabletService> m_service;
    tablet::PenMappingSettings m_settings;
    std::map<std::string, tablet::PenMapper> m_mappers; ///< per tablet
    std::string m_last_message;
    std::optional<float> m_pen_pressure;
};

} // namespace capriccio::app
