// The window a long job shows over the top of the canvas (a fill, a model import): the job does
// not say how far it is, so the bar sweeps while the seconds count.
#include "panels.h"

#include <cmath>

#include <imgui.h>

namespace capriccio::app {

bool progress_overlay(UiState& ui, const ScreenRect& canvas, const ProgressOverlay& o) {
    ImGui::SetNextWindowPos(ImVec2(float(canvas.x + canvas.width / 2), float(canvas.y + 40)),
                            ImGuiCond_Always, ImVec2(0.5f, 0));
    const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                   ImGuiWindowFlags_AlwaysAutoResize |
                                   ImGuiWindowFlags_NoSavedSettings;
    bool cancel = false;
    if (ImGui::Begin(o.id, nullptr, flags)) {
        ImGui::TextUnformatted(o.title.c_str());
        if (!o.detail.empty())
            ImGui::TextDisabled("%s", o.detail.c_str());
        const float sweep = float(0.5 + 0.5 * std::sin(o.seconds * 3.0));
        ImGui::ProgressBar(sweep, ImVec2(240, 0), "");
        ImGui::SameLine();
        ImGui::BeginDisabled(!o.can_cancel);
        cancel = ImGui::Button(o.cancel_label);
        ImGui::EndDisabled();
        note_widget(ui, o.widget);
    }
    ImGui::End();
    return cancel;
}

} // namespace capriccio::app
