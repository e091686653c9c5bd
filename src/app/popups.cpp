#include "panels.h"

#include <imgui.h>
#include <imgui_stdlib.h>

namespace capriccio::app {

void draw_popups(UiState& ui, const PanelContext& context, std::vector<Command>& commands) {
    if (ui.show_open_dialog) {
        ImGui::OpenPopup("Open");
        ui.show_open_dialog = false;
    }
    const ImVec2 centre = ImGui::GetMainViewport()->GetCenter();
    ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    if (ImGui::BeginPopupModal("Open", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::TextUnformatted("A Capriccio document (.capriccio), an EPix, a Blender multilayer "
                               "EXR, a Cryptomatte EXR...");
        if (ImGui::IsWindowAppearing())
            ImGui::SetKeyboardFocusHere();
        ImGui::SetNextItemWidth(520);
        const bool entered =
            ImGui::InputText("##path", &ui.open_path, ImGuiInputTextFlags_EnterReturnsTrue);
        if ((ImGui::Button("Open") || entered) && !ui.open_path.empty()) {
            commands.push_back({.kind = CommandKind::Open, .argument = ui.open_path});
            ImGui::CloseCurrentPopup();
        }
        ImGui::SameLine();
        if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape)))
            ImGui::CloseCurrentPopup();
        ImGui::EndPopup();
    }

    // One popup for every failure; its title says what failed ("Could not save"...).
    const std::string title = ui.error_title + "###error";
    if (!ui.error_popup.empty() && !ImGui::IsPopupOpen(title.c_str()))
        ImGui::OpenPopup(title.c_str());
    ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    ui.error_popup_shown =
        ImGui::BeginPopupModal(title.c_str(), nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    if (ui.error_popup_shown) {
        // The message is the state: whoever clears it closes the popup.
        if (ui.error_popup.empty())
            ImGui::CloseCurrentPopup();
        ImGui::TextUnformatted(ui.error_popup.c_str());
        if (!ui.error_note.empty())
            ImGui::TextDisabled("%s", ui.error_note.c_str());
        else if (context.document)
            ImGui::TextDisabled("The current document is unchanged.");
        if (ImGui::Button("OK") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter)) ||
            ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
            ui.error_popup.clear();
            ui.error_title = "Could not open";
            ui.error_note.clear();
            ImGui::CloseCurrentPopup();
        }
        ImGui::EndPopup();
    }
}

} // namespace capriccio::app
