// File > Save As and Export, and the two questions a Photoshop or Krita user expects: what to do
// with unsaved changes before quitting or opening another file, and whether to recover the work
// an autosave journal holds after a crash.
#include "panels.h"

#include <filesystem>
#include <system_error>

#include <imgui.h>
#include <imgui_stdlib.h>

namespace capriccio::app {
namespace {

bool key_pressed(ImGuiKey key) {
    return ImGui::IsKeyPressed(ImGui::GetKeyIndex(key));
}

enum class DialogAnswer { None, Chosen, Cancelled };

/// Under the path field: a file of that name is there and the button replaces it.
void replace_warning(const std::string& path) {
    std::error_code ec;
    if (!path.empty() && std::filesystem::is_regular_file(path, ec))
        ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.4f, 1.0f), "%s exists: it will be replaced",
                           std::filesystem::path(path).filename().c_str());
}

/// A modal with one path field, `label` and Cancel (Esc); `extra` draws options under the field.
template <class Extra>
DialogAnswer path_dialog(const char* title, const char* hint, std::string& path, const char* label,
                         Extra&& extra) {
    const ImVec2 centre = ImGui::GetMainViewport()->GetCenter();
    ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    DialogAnswer answer = DialogAnswer::None;
    if (ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::TextUnformatted(hint);
        if (ImGui::IsWindowAppearing())
            ImGui::SetKeyboardFocusHere();
        ImGui::SetNextItemWidth(560);
        // Typing replaces the suggested path; the arrow keys edit it.
        const bool entered = ImGui::InputText("##path", &path,
                                              ImGuiInputTextFlags_EnterReturnsTrue |
                                                  ImGuiInputTextFlags_AutoSelectAll);
        extra();
        if ((ImGui::Button(label) || entered) && !path.empty())
            answer = DialogAnswer::Chosen;
        ImGui::SameLine();
        if (ImGui::Button("Cancel") || key_pressed(ImGuiKey_Escape))
            answer = DialogAnswer::Cancelled;
        if (answer != DialogAnswer::None)
            ImGui::CloseCurrentPopup();
        ImGui::EndPopup();
    }
    return answer;
}

} // namespace

void draw_file_popups(UiState& ui, const PanelContext& /*context*/,
                      std::vector<Command>& commands) {
    if (ui.show_save_dialog) {
        ImGui::OpenPopup("Save as");
        ui.show_save_dialog = false;
    }
    if (ui.show_export_dialog) {
        ImGui::OpenPopup("Export");
        ui.show_export_dialog = false;
    }
    if (ui.show_import_dialog) {
        ImGui::OpenPopup("Import model");
        ui.show_import_dialog = false;
    }
    if (!ui.unsaved_question.empty() && !ImGui::IsPopupOpen("Unsaved changes"))
        ImGui::OpenPopup("Unsaved changes");
    if (!ui.recovery_question.empty() && !ImGui::IsPopupOpen("Recover unsaved work"))
        ImGui::OpenPopup("Recover unsaved work");
    ui.file_popup_open = ImGui::IsPopupOpen("Save as") || ImGui::IsPopupOpen("Export") ||
                         ImGui::IsPopupOpen("Import model") ||
                         ImGui::IsPopupOpen("Unsaved changes") ||
                         ImGui::IsPopupOpen("Recover unsaved work");

    const DialogAnswer save = path_dialog(
        "Save as", "A Capriccio document (.capriccio): the picture, its model and its history",
        ui.save_path, "Save", [&] { replace_warning(ui.save_path); });
    if (save == DialogAnswer::Chosen)
        commands.push_back({.kind = CommandKind::SaveAs, .argument = ui.save_path});
    // Cancelling also drops a quit or an open that was waiting for the save.
    if (save == DialogAnswer::Cancelled)
        commands.push_back({.kind = CommandKind::AnswerUnsaved, .argument = "cancel"});

    const DialogAnswer exported = path_dialog(
        "Export",
        "The format follows the extension: .png .tif .jpg .exr (with depth and materials) or\n"
        ".ora (layers for Krita, GIMP and MyPaint)",
        ui.export_path, "Export", [&] {
            replace_warning(ui.export_path);
            ImGui::RadioButton("8 bit", &ui.export_bits, 8);
            ImGui::SameLine();
            ImGui::RadioButton("16 bit (PNG, TIFF)", &ui.export_bits, 16);
        });
    if (exported == DialogAnswer::Chosen)
        commands.push_back({.kind = CommandKind::Export, .argument = ui.export_path});

    const DialogAnswer imported = path_dialog(
        "Import model",
        "A 3D model (OBJ, glTF, 3DS, DXF, COLLADA, FBX, PLY, STL, IFC), rendered by the converter\n"
        "(capriccio render) to MODEL.epix.exr beside it, framed automatically, then opened",
        ui.import_path, "Import", [&] {
            ImGui::SetNextItemWidth(200);
            ImGui::InputInt2("pixels", ui.import_size);
            ImGui::SameLine();
            ImGui::Checkbox("sun shadows", &ui.import_shadows);
        });
    if (imported == DialogAnswer::Chosen)
        commands.push_back({.kind = CommandKind::ImportModel, .argument = ui.import_path});

    const ImVec2 centre = ImGui::GetMainViewport()->GetCenter();
    // The questions' keys (Enter, N, Esc) come through App::file_event, from the event queue:
    // ImGui 1.86 misses a key pressed and released between two frames, as a fast typist does.
    ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::TextUnformatted(ui.unsaved_question.c_str());
        std::string answer;
        if (ImGui::Button("Save (Enter)"))
            answer = "save";
        note_widget(ui, "Save changes");
        ImGui::SameLine();
        if (ImGui::Button("Don't save (N)"))
            answer = "discard";
        note_widget(ui, "Discard changes");
        ImGui::SameLine();
        if (ImGui::Button("Cancel (Esc)"))
            answer = "cancel";
        note_widget(ui, "Cancel");
        if (!answer.empty() || ui.unsaved_question.empty()) {
            ui.unsaved_question.clear();
            ImGui::CloseCurrentPopup();
        }
        if (!answer.empty())
            commands.push_back({.kind = CommandKind::AnswerUnsaved, .argument = answer});
        ImGui::EndPopup();
    }

    ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    if (ImGui::BeginPopupModal("Recover unsaved work", nullptr,
                               ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::TextUnformatted(ui.recovery_question.c_str());
        std::string answer;
        if (ImGui::Button("Recover (Enter)"))
            answer = "recover";
        note_widget(ui, "Recover");
        ImGui::SameLine();
        if (ImGui::Button("Discard"))
            answer = "discard";
        note_widget(ui, "Discard recovery");
        if (!answer.empty() || ui.recovery_question.empty()) {
            ui.recovery_question.clear();
            ImGui::CloseCurrentPopup();
        }
        if (!answer.empty())
            commands.push_back({.kind = CommandKind::AnswerRecovery, .argument = answer});
        ImGui::EndPopup();
    }
}

} // namespace capriccio::app
