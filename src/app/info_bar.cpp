#include "panels.h"

#include <algorithm>

#include <imgui.h>

namespace capriccio::app {

void draw_info_bar(const ScreenRect& area, const PanelContext& context) {
    ImGui::SetNextWindowPos(ImVec2(float(area.x), float(area.y)));
    ImGui::SetNextWindowSize(ImVec2(float(area.width), float(area.height)));
    const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                   ImGuiWindowFlags_NoSavedSettings |
                                   ImGuiWindowFlags_NoBringToFrontOnFocus;
    if (ImGui::Begin("Info bar", nullptr, flags)) {
        ImGui::TextUnformatted(context.pixel_text.empty() ? "-" : context.pixel_text.c_str());
        if (!context.status.empty()) {
            // The status goes to the right, where it does not jump as the pixel text changes.
            const float w = ImGui::CalcTextSize(context.status.c_str()).x;
            ImGui::SameLine(std::max(ImGui::GetWindowWidth() - w - 12, 560.0f));
            if (context.status_is_error)
                ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", context.status.c_str());
            else
                ImGui::TextDisabled("%s", context.status.c_str());
        }
    }
    ImGui::End();
}

} // namespace capriccio::app
