#pragma once
/// Pen tablets in the app: the samples of every tablet become InputEvents on the same queue the
/// GLFW callbacks fill, so a pen drives the tool controller exactly as a mouse does, with its
/// pressure. The eraser end selects the eraser and the tip end the brush again.
#include <map>
#include <memory>
#include <optional>
#include <string>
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
    tablet::PenMappingSettings& settings() noexcept { return m_settings; }

private:
    std::unique_ptr<tablet::TabletService> m_service;
    tablet::PenMappingSettings m_settings;
    std::map<std::string, tablet::PenMapper> m_mappers; ///< per tablet
};

} // namespace capriccio::app
