#include "capriccio/paint/paint_mode.h"
#include "history_panel.h"
#include "model_panels.h"
#include "panels.h"

#include <string>

#include <fmt/format.h>
#include <imgui.h>

namespace capriccio::app {

void note_widget(UiState& ui, const std::string& label) {
    const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
    ui.widgets[label] = {lo.x, lo.y, hi.x - lo.x, hi.y - lo.y};
}

namespace {

constexpr paint::PaintMode kBrushModes[] = {paint::PaintMode::Gouache,  paint::PaintMode::Ink,
                                            paint::PaintMode::Lighten,  paint::PaintMode::Darken,
                                            paint::PaintMode::Multiply, paint::PaintMode::Screen,
                                            paint::PaintMode::Restore};

void document_section(const PanelContext& context) {
    if (!context.document) {
        ImGui::TextUnformatted(context.opening ? "Opening..." : "No document");
        return;
    }
    const EPix& e = context.document->input();
    ImGui::TextWrapped("%s", context.document_label.c_str());
    ImGui::TextWrapped("%d x %d, %s camera, %u materials", e.width(), e.height(),
                       e.camera.kind() == ProjectionKind::Perspective ? "perspective"
                                                                      : "orthographic",
                       e.materials.size());
    if (context.deriving)
        ImGui::TextDisabled("Deriving geometry...");
    else if (context.geometry)
        ImGui::Text("%zu planes, %zu orientations", context.geometry->planes.size() - 1,
                    context.geometry->orientations.size() - 1);
}

void view_section(UiState& ui, const PanelContext& context, std::vector<Command>& commands) {
    const std::string current(view_mode_label(ui.view_mode));
    if (ImGui::BeginCombo("Show", current.c_str())) {
        for (ViewMode mode : kViewModes) {
            const bool available = !needs_geometry(mode) || context.geometry;
            std::string label(view_mode_label(mode));
            if (!available)
                label += context.deriving ? " (deriving...)" : " (no geometry)";
            ImGui::BeginDisabled(!available);
            if (ImGui::Selectable(label.c_str(), mode == ui.view_mode))
                ui.view_mode = mode;
            ImGui::EndDisabled();
        }
        ImGui::EndCombo();
    }
    ImGui::TextWrapped("%s", std::string(view_mode_legend(ui.view_mode)).c_str());
    if (context.document)
        ImGui::Text("Zoom %.1f%%", context.zoom * 100);
    else
        ImGui::TextDisabled("Zoom");
    ImGui::SameLine();
    if (ImGui::SmallButton("Fit"))
        commands.push_back({.kind = CommandKind::FitView});
    note_widget(ui, "Fit");
    ImGui::SameLine();
    if (ImGui::SmallButton("100%"))
        commands.push_back({.kind = CommandKind::ActualPixels});
    note_widget(ui, "100%");
    ImGui::SameLine();
    if (ImGui::SmallButton("-"))
        commands.push_back({.kind = CommandKind::ZoomOut});
    ImGui::SameLine();
    if (ImGui::SmallButton("+"))
        commands.push_back({.kind = CommandKind::ZoomIn});
    ImGui::SameLine();
    ImGui::TextDisabled("%.1f ms", context.frame_ms);
}

void brush_section(UiState& ui, std::vector<Command>& commands) {
    BrushState& b = ui.brush;
    if (ImGui::RadioButton("Brush (B)", b.tool == Tool::Brush))
        commands.push_back({.kind = CommandKind::SelectBrush});
    note_widget(ui, "Brush (B)");
    ImGui::SameLine();
    if (ImGui::RadioButton("Eraser (E)", b.tool == Tool::Eraser))
        commands.push_back({.kind = CommandKind::SelectEraser});
    note_widget(ui, "Eraser (E)");
    ImGui::SameLine();
    if (ImGui::RadioButton("Fill (F)", b.tool == Tool::Fill))
        commands.push_back({.kind = CommandKind::SelectFill});
    note_widget(ui, "Fill (F)");
    model_tool_buttons(ui, commands);
    if (b.tool == Tool::Cutout || b.tool == Tool::DepthBrush)
        return; // their own sections follow
    if (b.tool == Tool::PickPoint)
        ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "Click the picture to pick %s",
                           b.picking.c_str());
    if (b.tool == Tool::Fill)
        ImGui::SliderFloat("Fill opacity", &b.fill_opacity, 0, 1, "%.2f");
    ImGui::BeginDisabled(b.tool == Tool::Eraser);
    const std::string mode(paint::paint_mode_name(b.mode));
    if (ImGui::BeginCombo("Mode", mode.c_str())) {
        for (paint::PaintMode m : kBrushModes)
            if (ImGui::Selectable(std::string(paint::paint_mode_name(m)).c_str(), m == b.mode))
                b.mode = m;
        ImGui::EndCombo();
    }
    // The widget edits what the eye sees (sRGB); the brush keeps scene-linear colour.
    float srgb[3] = {linear_to_srgb(b.colour.r), linear_to_srgb(b.colour.g),
                     linear_to_srgb(b.colour.b)};
    if (ImGui::ColorEdit3("Colour", srgb))
        b.colour = {srgb_to_linear(srgb[0]), srgb_to_linear(srgb[1]), srgb_to_linear(srgb[2])};
    ImGui::EndDisabled();

    int space = b.brush.space == paint::BrushSpace::Paper ? 0 : 1;
    if (ImGui::Combo("Space", &space, "Paper\0Perspective\0")) {
        const auto s = space == 0 ? paint::BrushSpace::Paper : paint::BrushSpace::Perspective;
        if (s != b.brush.space) {
            b.brush.space = s;
            // A radius in pixels means nothing in metres: start each space from a usable size.
            b.brush.radius = s == paint::BrushSpace::Paper ? 12.0f : 0.25f;
        }
    }
    if (b.brush.space == paint::BrushSpace::Paper)
        ImGui::SliderFloat("Size", &b.brush.radius, kMinPaperRadius, 500, "%.1f px",
                           ImGuiSliderFlags_Logarithmic);
    else
        ImGui::SliderFloat("Size", &b.brush.radius, 0.01f, 10, "%.3f units",
                           ImGuiSliderFlags_Logarithmic);
    ImGui::SliderFloat("Opacity", &b.brush.opacity, 0, 1, "%.2f");
    // The settings changed less often fold away, so the toolbox fits without scrolling.
    if (ImGui::TreeNode("Hardness, flow, spacing")) {
        ImGui::SliderFloat("Hardness", &b.brush.hardness, 0, 1, "%.2f");
        ImGui::SliderFloat("Flow", &b.brush.flow, 0.01f, 1, "%.2f");
        ImGui::SliderFloat("Spacing", &b.brush.spacing, 0.02f, 2, "%.2f",
                           ImGuiSliderFlags_Logarithmic);
        ImGui::TreePop();
    }
}

void locks_section(paint::LockSpec& locks, const PanelContext& context,
                   std::vector<Command>& commands) {
    ImGui::Checkbox("Auto", &locks.automatic);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("The plane under the first pixel, else its material, else background");
    ImGui::SameLine();
    ImGui::Checkbox("Material", &locks.material);
    const bool has_planes = context.geometry != nullptr;
    ImGui::BeginDisabled(!has_planes);
    ImGui::Checkbox("Plane", &locks.plane);
    ImGui::SameLine();
    ImGui::Checkbox("Orientation", &locks.orientation);
    ImGui::EndDisabled();
    ImGui::Checkbox("Colour##lock", &locks.colour);
    ImGui::SameLine();
    ImGui::Checkbox("Background", &locks.background);
    if (locks.colour)
        ImGui::SliderFloat("Tolerance", &locks.colour_tolerance, 0.001f, 1, "%.3f",
                           ImGuiSliderFlags_Logarithmic);
    ImGui::Checkbox("Depth range", &locks.depth_range);
    if (locks.depth_range) {
        ImGui::SliderFloat("Nearer", &locks.depth_below, 0, 100, "%.2f",
                           ImGuiSliderFlags_Logarithmic);
        ImGui::SliderFloat("Farther", &locks.depth_above, 0, 100, "%.2f",
                           ImGuiSliderFlags_Logarithmic);
    }
    ImGui::Checkbox("Accumulation", &locks.accumulation);
    ImGui::SameLine();
    if (ImGui::SmallButton("Release"))
        commands.push_back({.kind = CommandKind::ReleaseAccumulation});
}

/// "Locks: auto, material" (the locks on, shown while the section is closed).
std::string locks_label(const paint::LockSpec& l) {
    std::string on;
    auto add = [&](bool set, const char* name) {
        if (set)
            on += (on.empty() ? ": " : ", ") + std::string(name);
    };
    add(l.automatic, "auto");
    add(l.material, "material");
    add(l.plane, "plane");
    add(l.orientation, "orientation");
    add(l.colour, "colour");
    add(l.background, "background");
    add(l.depth_range, "depth range");
    add(l.accumulation, "accumulation");
    return "Locks" + on + "###Locks";
}

void presets_section(UiState& ui) {
    ImGui::TextDisabled("%s", ui.palette_label.c_str());
    if (ui.palette.presets.empty())
        return;
    if (ImGui::BeginListBox("##presets", ImVec2(-1, 4 * ImGui::GetTextLineHeightWithSpacing()))) {
        for (const ToolPreset& p : ui.palette.presets) {
            if (ImGui::Selectable(p.name.c_str(), false))
                apply_preset(ui.brush, p);
            note_widget(ui, "preset:" + p.name);
            if (!p.help.empty() && ImGui::IsItemHovered())
                ImGui::SetTooltip("%s", p.help.c_str());
        }
        ImGui::EndListBox();
    }
}

} // namespace

void draw_toolbox(const ScreenRect& area, UiState& ui, const PanelContext& context,
                  std::vector<Command>& commands) {
    ImGui::SetNextWindowPos(ImVec2(float(area.x), float(area.y)));
    ImGui::SetNextWindowSize(ImVec2(float(area.width), float(area.height)));
    const ImGuiWindowFlags flags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                   ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoTitleBar |
                                   ImGuiWindowFlags_NoBringToFrontOnFocus;
    if (ImGui::Begin("Toolbox", nullptr, flags)) {
        // The history stays in view at the bottom; the tools above it scroll only when an
        // effect with many parameters needs it.
        const ImGuiStyle& style = ImGui::GetStyle();
        const float history_height = ImGui::GetFrameHeightWithSpacing() +
                                     kHistoryRows * ImGui::GetTextLineHeightWithSpacing() +
                                     2 * style.FramePadding.y + 3 * style.ItemSpacing.y;
        ImGui::BeginChild("##tools", ImVec2(0, -history_height));
        ImGui::PushItemWidth(-90);
        // Closed at first (the window title and the info bar say the same): with Locks closed
        // too the toolbox fits a 1280 x 800 window without scrolling.
        if (ImGui::CollapsingHeader("Document"))
            document_section(context);
        if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen))
            view_section(ui, context, commands);
        if (ImGui::CollapsingHeader("Presets", ImGuiTreeNodeFlags_DefaultOpen))
            presets_section(ui);
        if (ImGui::CollapsingHeader("Brush", ImGuiTreeNodeFlags_DefaultOpen))
            brush_section(ui, commands);
        if (ui.brush.tool == Tool::Cutout) {
            if (ImGui::CollapsingHeader("Cut-out", ImGuiTreeNodeFlags_DefaultOpen))
                cutout_section(ui, commands);
        } else if (ui.brush.tool == Tool::DepthBrush) {
            if (ImGui::CollapsingHeader("Z-buffer brush", ImGuiTreeNodeFlags_DefaultOpen))
                depth_brush_section(ui, context);
        } else {
            if (ImGui::CollapsingHeader("Effect", ImGuiTreeNodeFlags_DefaultOpen))
                effect_section(ui, commands);
            if (ImGui::CollapsingHeader(locks_label(ui.brush.locks).c_str()))
                locks_section(ui.brush.locks, context, commands);
        }
        ImGui::PopItemWidth();
        ui.toolbox_overflow = ImGui::GetScrollMaxY();
        ImGui::EndChild();
        ImGui::Separator();
        if (context.history)
            draw_history_list(ui, context.document, *context.history, commands);
    }
    ImGui::End();
}

} // namespace capriccio::app
