#include "tablet_input.h"

#include "capriccio/tablet/usb_tablets.h"
#include "input_event.h"

#include <cstdlib>

#include <GLFW/glfw3.h>

namespace capriccio::app {

TabletInput::TabletInput() {
    if (std::getenv("CAPRICCIO_NO_TABLETS"))
        return;
    std::string error;
    std::unique_ptr<tablet::TabletBus> bus = tablet::open_usb_bus(error);
    // glfwGetTime may be called from any thread: samples carry the mouse events' clock.
    m_service = std::make_unique<tablet::TabletService>(std::move(bus), error,
                                                        [] { return glfwGetTime(); });
    m_service->start();
}

TabletInput::~TabletInput() = default;

std::vector<Command> TabletInput::pump(InputQueue& queue, glm::dvec2 window) {
    std::vector<Command> commands;
    if (!m_service)
        return commands;
    const auto active = m_service->active();
    for (const tablet::TabletSample& ts : m_service->take_samples()) {
        auto it = m_mappers.find(ts.device);
        if (it == m_mappers.end()) {
            double aspect = 1.6;
            for (const auto& [info, caps] : active)
                if (info.id() == ts.device)
                    aspect = tablet::tablet_aspect(caps);
            it = m_mappers.emplace(ts.device, tablet::PenMapper(m_settings, aspect)).first;
        }
        for (const tablet::PointerEvent& e : it->second.map(ts.sample, window)) {
            using K = tablet::PointerEventKind;
            switch (e.kind) {
            case K::Move:
                queue.push({.kind = InputEventKind::CursorMove,
                            .cursor = e.position,
                            .time = e.time,
                            .pressure = e.pressure});
                break;
            case K::Press:
            case K::Release:
                queue.push({.kind = InputEventKind::MouseButton,
                            .button = MouseButton(int(e.button)),
                            .action = e.kind == K::Press ? KeyAction::Press : KeyAction::Release,
                            .mods = queue.state().mods,
                            .time = e.time,
                            .pressure = e.pressure});
                break;
            case K::EraserSelected:
                commands.push_back({.kind = CommandKind::SelectEraser});
                break;
            case K::EraserLeft:
                commands.push_back({.kind = CommandKind::SelectBrush});
                break;
            }
        }
        if (ts.sample.unplugged)
            m_mappers.erase(ts.device);
    }
    return commands;
}

std::optional<std::string> TabletInput::take_message() {
    return m_service ? m_service->take_message() : std::nullopt;
}

} // namespace capriccio::app
