#include "capriccio/samples/sample_scenes.h"
#include "panels.h"

#include <string>

#include <imgui.h>

namespace capriccio::app {

void draw_menu_bar(UiState& ui, const PanelContext& context, std::vector<Command>& commands) {
    if (!ImGui::BeginMainMenuBar())
        return;
    auto item = [&](const char* label, const char* shortcut, CommandKind kind,
                    bool enabled = true) {
        if (ImGui::MenuItem(label, shortcut, false, enabled))
            commands.push_back({.kind = kind});
    };
    if (ImGui::BeginMenu("File")) {
        item("Open...", "Ctrl+O", CommandKind::ShowOpenDialog, !context.opening);
        item("Import model...", "Ctrl+I", CommandKind::ShowImportDialog,
             !context.opening && !context.importing);
        if (ImGui::BeginMenu("Open sample", !context.opening)) {
            for (const std::string& name : sample_scene_names())
                if (ImGui::MenuItem(name.c_str()))
                    commands.push_back({.kind = CommandKind::OpenSample, .argument = name});
            ImGui::EndMenu();
        }
        ImGui::Separator();
        const bool can_save = context.document && !context.saving;
        item("Save", "Ctrl+S", CommandKind::Save, can_save);
        item("Save As...", "Ctrl+Shift+S", CommandKind::ShowSaveAsDialog, can_save);
        item("Export...", "Ctrl+Shift+E", CommandKind::ShowExportDialog, context.document);
        ImGui::Separator();
        item("Quit", "Ctrl+Q", CommandKind::Quit);
        ImGui::EndMenu();
    }
    const bool edit_open = ImGui::BeginMenu("Edit");
    if (!edit_open)
        note_widget(ui, "menu:Edit"); // while closed, the last item is the menu bar's entry
    if (edit_open) {
        const Document* d = context.document;
        item("Undo", "Ctrl+Z", CommandKind::Undo, d && d->can_undo());
        item("Redo", "Ctrl+Shift+Z", CommandKind::Redo, d && d->can_redo());
        ImGui::Separator();
        if (ImGui::MenuItem("Tablet...", nullptr, ui.show_tablet_panel))
            ui.show_tablet_panel = !ui.show_tablet_panel;
        note_widget(ui, "menu:Tablet...");
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
        item("Fit", "Ctrl+0", CommandKind::FitView);
        item("100%", "Ctrl+1", CommandKind::ActualPixels);
        item("Zoom in", "Ctrl+=", CommandKind::ZoomIn);
        item("Zoom out", "Ctrl+-", CommandKind::ZoomOut);
        ImGui::Separator();
        for (ViewMode mode : kViewModes) {
            const bool enabled = !needs_geometry(mode) || context.geometry;
            if (ImGui::MenuItem(std::string(view_mode_label(mode)).c_str(), nullptr,
                                ui.view_mode == mode, enabled))
                ui.view_mode = mode;
        }
        ImGui::EndMenu();
    }
    ImGui::EndMainMenuBar();
}

} // namespace capriccio::app
