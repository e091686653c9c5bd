#include "panels.h"

#include <algorithm>

#include <imgui.h>

namespace capriccio::app {

Layout layout_window(glm::dvec2 size, double line_height) noexcept {
    const double menu = line_height;
    const double info = line_height + 8;
    const double toolbox = std::min(kToolboxWidth, size.x / 2);
    const double middle = std::max(size.y - menu - info, 1.0);
    return {.menu_bar = {0, 0, size.x, menu},
            .toolbox = {0, menu, toolbox, middle},
            .canvas = {toolbox, menu, std::max(size.x - toolbox, 1.0), middle},
            .info_bar = {0, menu + middle, size.x, info}};
}

bool popup_open() noexcept {
    return ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel);
}

} // namespace capriccio::app
