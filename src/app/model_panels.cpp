#include "model_panels.h"

#include "panels.h"

#include <string>

#include <fmt/format.h>
#include <imgui.h>
#include <imgui_stdlib.h>

namespace capriccio::app {
namespace {

void tooltip(const char* text) {
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s", text);
}

} // namespace

std::size_t depth_points_needed(const BrushState& brush) noexcept {
    if (brush.depth.mode != model::DepthBrushMode::NewPlane)
        return 0;
    return brush.depth_vertical ? 2 : 3;
}

void model_tool_buttons(UiState& ui, std::vector<Command>& commands) {
    const Tool t = ui.brush.tool;
    if (ImGui::RadioButton("Cut-out (C)", t == Tool::Cutout))
        commands.push_back({.kind = CommandKind::SelectCutout});
    note_widget(ui, "Cut-out (C)");
    tooltip("Place a tree, a person, a lamp... at depth: it hides and is hidden");
    ImGui::SameLine();
    if (ImGui::RadioButton("Z-brush (D)", t == Tool::DepthBrush))
        commands.push_back({.kind = CommandKind::SelectDepthBrush});
    note_widget(ui, "Z-brush (D)");
    tooltip("Paint depth: extend a plane, lay in a new one, or demolish to the background");
}

void cutout_section(UiState& ui, std::vector<Command>& commands) {
    CutoutSettings& c = ui.cutout;
    if (c.library.empty()) {
        ImGui::TextDisabled("%s", c.library_label.c_str());
    } else {
        // The project's cut-outs, on one line.
        for (std::size_t i = 0; i < c.library.size(); ++i) {
            const CutoutEntry& e = c.library[i];
            if (i > 0)
                ImGui::SameLine();
            if (ImGui::RadioButton(e.name.c_str(), c.loaded == e.name))
                commands.push_back({.kind = CommandKind::LoadCutout, .argument = e.file.string()});
            note_widget(ui, "cutout:" + e.name);
        }
    }
    ImGui::SetNextItemWidth(-70);
    const bool entered =
        ImGui::InputTextWithHint("##cutout_path", "picture file (PNG with alpha)", &c.open_path,
                                 ImGuiInputTextFlags_EnterReturnsTrue);
    ImGui::SameLine();
    if ((ImGui::Button("Open##cutout") || entered) && !c.open_path.empty())
        commands.push_back({.kind = CommandKind::LoadCutout, .argument = c.open_path});
    tooltip("A picture with alpha, or a key colour at its top-left; its real height comes from "
            "a cutouts.json beside it, else from Height");
    if (!c.open_path.empty()) {
        ImGui::SliderFloat("Height", &c.open_height_m, 0.1f, 50, "%.2f m",
                           ImGuiSliderFlags_Logarithmic);
        tooltip("Real height of an opened picture that has no cutouts.json beside it");
    }

    int stance = int(c.stance);
    ImGui::RadioButton("Upright", &stance, int(model::CutoutStance::Upright));
    note_widget(ui, "Upright");
    ImGui::SameLine();
    ImGui::RadioButton("Flat", &stance, int(model::CutoutStance::Flat));
    note_widget(ui, "Flat");
    tooltip("Lying on the surface under the click: a poster, a creeper, a paving slab");
    ImGui::SameLine();
    ImGui::RadioButton("On wall", &stance, int(model::CutoutStance::Wall));
    note_widget(ui, "On wall");
    tooltip("Parallel to the wall under the click; slide it along with Slide or the arrow keys");
    c.stance = model::CutoutStance(stance);
    int colour = int(c.colour);
    ImGui::RadioButton("Own", &colour, int(model::CutoutColour::Own));
    note_widget(ui, "Own");
    ImGui::SameLine();
    ImGui::RadioButton("Tinted", &colour, int(model::CutoutColour::Tinted));
    note_widget(ui, "Tinted");
    tooltip("Its luminance times the brush colour (for greyscale cut-outs)");
    ImGui::SameLine();
    ImGui::RadioButton("Transparent", &colour, int(model::CutoutColour::Transparent));
    note_widget(ui, "Transparent");
    tooltip("Writes only the material: paint it later with a material lock");
    c.colour = model::CutoutColour(colour);
    if (c.colour != model::CutoutColour::Own) {
        // The brush colour is the tint (and the half-tone of a transparent paste's preview).
        Rgb& tint = ui.brush.colour;
        float srgb[3] = {linear_to_srgb(tint.r), linear_to_srgb(tint.g), linear_to_srgb(tint.b)};
        if (ImGui::ColorEdit3("Tint", srgb))
            tint = {srgb_to_linear(srgb[0]), srgb_to_linear(srgb[1]), srgb_to_linear(srgb[2])};
    }

    ImGui::SliderFloat("Scale", &c.scale, 0.05f, 20, "%.2f", ImGuiSliderFlags_Logarithmic);
    tooltip("Also the wheel over the preview");
    ImGui::SliderFloat("Rotate", &c.rotation_deg, -180, 180, "%.0f deg");
    tooltip("About the vertical (in the surface when flat); also R and Shift+R");
    if (c.stance == model::CutoutStance::Wall)
        ImGui::SliderFloat("Slide", &c.slide_m, -50, 50, "%.2f m");
    if (c.stance != model::CutoutStance::Upright)
        ImGui::SliderFloat("Lift", &c.lift_m, 0, 5, "%.2f m");
    ImGui::BeginDisabled(c.colour == model::CutoutColour::Transparent);
    ImGui::Checkbox("Shadow", &c.shadow);
    note_widget(ui, "Shadow");
    ImGui::EndDisabled();
    if (c.shadow && c.colour != model::CutoutColour::Transparent) {
        ImGui::SliderFloat("Sun azimuth", &c.sun_azimuth_deg, -180, 180, "%.0f deg");
        ImGui::SliderFloat("Sun height", &c.sun_elevation_deg, 5, 85, "%.0f deg");
        ImGui::SliderFloat("Darkness", &c.shadow_strength, 0, 1, "%.2f");
    }
    if (c.loaded.empty())
        ImGui::TextDisabled("Choose a cut-out, then click where it stands");
    else if (!c.previewing)
        ImGui::Text("Click where the %s stands", c.loaded.c_str());
    ImGui::BeginDisabled(!c.previewing);
    if (ImGui::Button("Commit (Enter)"))
        commands.push_back({.kind = CommandKind::CommitCutout});
    note_widget(ui, "Commit cut-out");
    ImGui::SameLine();
    if (ImGui::Button("Cancel (Esc)"))
        commands.push_back({.kind = CommandKind::CancelCutout});
    note_widget(ui, "Cancel cut-out");
    ImGui::EndDisabled();
    if (c.previewing)
        tooltip("Drag to move it, wheel to scale, R to rotate");
}

void depth_brush_section(UiState& ui, const PanelContext& context) {
    BrushState& b = ui.brush;
    model::DepthStrokeSpec& d = b.depth;
    int mode = int(d.mode);
    ImGui::RadioButton("Extend plane", &mode, int(model::DepthBrushMode::ExtendPlane));
    note_widget(ui, "Extend plane");
    tooltip("The plane under the stroke's first pixel, into every pixel the brush covers");
    ImGui::SameLine();
    ImGui::RadioButton("New plane", &mode, int(model::DepthBrushMode::NewPlane));
    note_widget(ui, "New plane");
    tooltip("The plane through three picked points, or the vertical plane through two on the "
            "ground");
    ImGui::RadioButton("Background (demolish)", &mode, int(model::DepthBrushMode::Background));
    note_widget(ui, "Background (demolish)");
    tooltip("Push the pixels back to the sky: a ruin");
    if (model::DepthBrushMode(mode) != d.mode) {
        d.mode = model::DepthBrushMode(mode);
        d.plane_points.clear();
    }
    ImGui::SliderFloat("Radius", &d.radius, 1, 200, "%.1f px", ImGuiSliderFlags_Logarithmic);
    if (d.mode == model::DepthBrushMode::NewPlane) {
        if (ImGui::Checkbox("Vertical, through 2 ground points", &b.depth_vertical))
            d.plane_points.clear();
        note_widget(ui, "Vertical plane");
        const std::size_t need = depth_points_needed(b);
        if (d.plane_points.size() < need)
            ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "Click point %zu of %zu",
                               d.plane_points.size() + 1, need);
        else
            ImGui::Text("Plane set by %zu points; paint it in", need);
        ImGui::SameLine();
        if (ImGui::SmallButton("Pick again"))
            d.plane_points.clear();
    }
    if (d.mode != model::DepthBrushMode::Background) {
        const std::string shown = d.material.empty() ? (d.mode == model::DepthBrushMode::ExtendPlane
                                                            ? std::string("(the extended plane's)")
                                                            : std::string("New plane"))
                                                     : d.material;
        if (ImGui::BeginCombo("Material", shown.c_str())) {
            if (ImGui::Selectable("(default)", d.material.empty()))
                d.material.clear();
            if (context.document)
                for (const IdEntry& e : context.document->materials().entries())
                    if (ImGui::Selectable(e.name.c_str(), e.name == d.material))
                        d.material = e.name;
            ImGui::EndCombo();
        }
    } else {
        bool sky = d.exposed == model::ExposedColour::Background;
        ImGui::Checkbox("Show the background colour", &sky);
        note_widget(ui, "Show the background colour");
        tooltip("Else the demolished pixels keep their paint, to be painted over");
        d.exposed = sky ? model::ExposedColour::Background : model::ExposedColour::Keep;
    }
}

} // namespace capriccio::app
