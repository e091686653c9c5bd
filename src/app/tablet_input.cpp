#include "tablet_input.h"

#include "capriccio/tablet/usb_tablets.h"
#include "input_event.h"

#include <cstdlib>

#include <GLFW/glfw3.h>

namespace capriccio::app {

TabletInput::TabletInput() {
    if (std::getenv("CAPRICCIO_NO_TABLETS")) {
        m_last_message = "Pen tablets are off (CAPRICCIO_NO_TABLETS is set); the mouse is used.";
        return;
    }
    std::string error;
    std::unique_ptr<tablet::TabletBus> bus = tablet::open_usb_bus(error);
    use_bus(std::move(bus), error);
}

TabletInput::~TabletInput() = default;

void TabletInput::use_bus(std::unique_ptr<tablet::TabletBus> bus, const std::string& error) {
    m_service.reset(); // its readers stop first
    m_mappers.clear();
    m_pen_pressure.reset();
    m_last_message.clear();
    // glfwGetTime may be called from any thread: samples carry the mouse events' clock.
    m_service = std::make_unique<tablet::TabletService>(std::move(bus), error,
                                                        [] { return glfwGetTime(); });
    m_service->start();
}

void TabletInput::set_settings(const tablet::PenMappingSettings& settings) {
    m_settings = settings;
    for (auto& [id, mapper] : m_mappers)
        mapper.set_settings(settings);
}

std::vector<std::pair<tablet::TabletDeviceInfo, tablet::PenCapabilities>>
TabletInput::active() const {
    return m_service ? m_service->active()
                     : std::vector<std::pair<tablet::TabletDeviceInfo, tablet::PenCapabilities>>{};
}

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
        const bool near = (ts.sample.in_range || ts.sample.tip) && !ts.sample.unplugged;
        m_pen_pressure = near ? std::optional<float>(ts.sample.pressure) : std::nullopt;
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
    std::optional<std::string> m = m_service ? m_service->take_message() : std::nullopt;
    if (m)
        m_last_message = *m;
    return m;
}

} // namespace capriccio::app
