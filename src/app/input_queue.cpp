#include "input_event.h"

#include <cstddef>
#include <utility>

namespace capriccio::app {

void InputQueue::push(InputEvent event) {
    if (event.kind == InputEventKind::CursorMove)
        m_state.cursor = event.cursor;
    else
        event.cursor = m_state.cursor;
    if (event.kind == InputEventKind::MouseButton) {
        const auto b = std::size_t(event.button);
        if (b < m_state.down.size()) {
            m_state.down[b] = event.action == KeyAction::Press;
            m_state.pressed[b] = m_state.pressed[b] || event.action == KeyAction::Press;
        }
    }
    if (event.kind == InputEventKind::MouseButton || event.kind == InputEventKind::Key)
        m_state.mods = event.mods;
    if (event.kind == InputEventKind::Focus && !event.focused)
        m_state.down = {};
    m_events.push_back(std::move(event));
}

std::vector<InputEvent> InputQueue::take() {
    return std::exchange(m_events, {});
}

} // namespace capriccio::app
