#include "curve_editor.h"
#include "panels.h"

#include <algorithm>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <imgui.h>

namespace capriccio::app {
namespace {

constexpr float kPlotSize = 240;
constexpr float kPlotMargin = 8;
constexpr float kWrapWidth = 430;
// The handles' colour is distinct from the curve's, so that tests find them in the framebuffer.
constexpr ImU32 kPlotBackground = IM_COL32(24, 24, 28, 255);
constexpr ImU32 kGrid = IM_COL32(70, 70, 78, 255);
constexpr ImU32 kCurve = IM_COL32(225, 225, 230, 255);
constexpr ImU32 kHandle = IM_COL32(255, 160, 40, 255);
constexpr ImU32 kHandleHot = IM_COL32(255, 230, 120, 255);
constexpr ImU32 kPen = IM_COL32(90, 200, 255, 255);

using tablet::PointerButton;

struct ButtonChoice {
    PointerButton button;
    const char* label;
};
constexpr ButtonChoice kButtonChoices[] = {
    {PointerButton::Right, "Train direction (right button)"},
    {PointerButton::Middle, "Pan (middle button)"},
    {PointerButton::Left, "Paint, as the tip (left button)"},
};

const char* button_label(PointerButton b) {
    for (const ButtonChoice& c : kButtonChoices)
        if (c.button == b)
            return c.label;
    return "";
}

std::string capabilities_line(const tablet::PenCapabilities& c) {
    std::string s = c.pressure ? fmt::format("{} pressure levels", c.pressure_max + 1)
                               : std::string("no pressure");
    if (c.tilt)
        s += ", tilt";
    if (c.twist)
        s += ", twist";
    if (c.eraser)
        s += ", eraser end";
    s += fmt::format(", {} side button{}", c.buttons, c.buttons == 1 ? "" : "s");
    if (c.width_mm > 0 && c.height_mm > 0)
        s += fmt::format(", {:.0f} x {:.0f} mm", c.width_mm, c.height_mm);
    return s;
}

void tablets_section(const TabletPanelInfo& info) {
    ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + kWrapWidth);
    if (info.tablets.empty()) {
        ImGui::TextUnformatted("No tablet in use: the mouse paints.");
        if (!info.situation.empty())
            ImGui::TextDisabled("%s", info.situation.c_str());
        ImGui::TextWrapped("A tablet that is plugged in but not used usually lacks permission: "
                           "install %s into /etc/udev/rules.d/ and replug it.",
                           info.udev_rule.c_str());
    }
    for (const auto& [device, caps] : info.tablets) {
        ImGui::Text("In use: %s (%04x:%04x, %s)", device.name.c_str(), device.vid, device.pid,
                    device.protocol.c_str());
        ImGui::TextDisabled("%s", capabilities_line(caps).c_str());
    }
    ImGui::PopTextWrapPos();
}

/// The plot and its mouse handling; what changed.
TabletEdit curve_editor(UiState& ui, const TabletPanelInfo& info, paint::Curve& curve) {
    // The button reaches a handle's radius beyond the plot, so that points on its edges can be
    // grabbed.
    const ImVec2 corner = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("##pressure curve",
                           ImVec2(kPlotSize + 2 * kPlotMargin, kPlotSize + 2 * kPlotMargin),
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
    const ImVec2 lo(corner.x + kPlotMargin, corner.y + kPlotMargin);
    const CurvePlot plot{{lo.x, lo.y, kPlotSize, kPlotSize}};
    ui.widgets["tablet:curve"] = plot.area; // the plot itself, 0..1 on both axes
    const ImVec2 m = ImGui::GetIO().MousePos;
    const glm::dvec2 mouse{m.x, m.y};
    const bool hovered = ImGui::IsItemHovered();
    const std::optional<std::size_t> near =
        hovered ? point_near(curve, plot, mouse) : std::optional<std::size_t>{};

    TabletEdit edit = TabletEdit::None;
    if (hovered && !near && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
        // The new point follows the mouse until the button is let go, as in Krita.
        if (const auto added = add_curve_point(curve, plot.to_curve(mouse))) {
            ui.tablet_curve_drag = added;
            edit = TabletEdit::Live;
        }
    } else if (ImGui::IsItemActivated() && ImGui::IsMouseClicked(ImGuiMouseButton_Left) && near) {
        ui.tablet_curve_drag = near;
    } else if (hovered && near && !ui.tablet_curve_drag &&
               ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
        if (remove_curve_point(curve, *near))
            edit = TabletEdit::Done;
    }
    if (ui.tablet_curve_drag && *ui.tablet_curve_drag >= curve.points.size())
        ui.tablet_curve_drag.reset();
    if (ui.tablet_curve_drag && ImGui::IsItemActive() &&
        ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
        const paint::CurvePoint before = curve.points[*ui.tablet_curve_drag];
        move_curve_point(curve, *ui.tablet_curve_drag, plot.to_curve(mouse));
        if (!(curve.points[*ui.tablet_curve_drag] == before))
            edit = TabletEdit::Live;
    } else if (ui.tablet_curve_drag) {
        ui.tablet_curve_drag.reset();
        edit = TabletEdit::Done;
    }

    ImDrawList* draw = ImGui::GetWindowDrawList();
    const auto at = [&](float x, float y) {
        const glm::dvec2 s = plot.to_screen({x, y});
        return ImVec2(float(s.x), float(s.y));
    };
    const ImVec2 hi(lo.x + kPlotSize, lo.y + kPlotSize);
    draw->AddRectFilled(lo, hi, kPlotBackground);
    for (int i = 1; i < 4; ++i) {
        const float f = float(i) / 4;
        draw->AddLine(at(f, 0), at(f, 1), kGrid);
        draw->AddLine(at(0, f), at(1, f), kGrid);
    }
    draw->AddLine(at(0, 0), at(1, 1), kGrid); // the identity, for comparison
    draw->AddRect(lo, hi, kGrid);
    // The curve is constant beyond its first and last points.
    std::vector<ImVec2> line;
    if (!curve.points.empty())
        line.push_back(at(0, curve.points.front().y));
    for (const paint::CurvePoint& p : curve.points)
        line.push_back(at(p.x, p.y));
    if (!curve.points.empty())
        line.push_back(at(1, curve.points.back().y));
    draw->AddPolyline(line.data(), int(line.size()), kCurve, ImDrawFlags_None, 2.0f);
    if (info.pen_pressure) {
        const float p = std::clamp(*info.pen_pressure, 0.0f, 1.0f);
        draw->AddLine(at(p, 0), at(p, 1), kPen, 1.5f);
        draw->AddCircleFilled(at(p, curve(p)), 5, kPen);
    }
    const std::optional<std::size_t> hot = ui.tablet_curve_drag ? ui.tablet_curve_drag : near;
    for (std::size_t i = 0; i < curve.points.size(); ++i) {
        const paint::CurvePoint& p = curve.points[i];
        draw->AddCircleFilled(at(p.x, p.y), hot == i ? 7.0f : 5.0f,
                              hot == i ? kHandleHot : kHandle);
    }

    if (hot && *hot < curve.points.size())
        ImGui::Text("Point: pressure %.2f gives %.2f", curve.points[*hot].x, curve.points[*hot].y);
    else if (info.pen_pressure)
        ImGui::Text("Pen: pressure %.2f gives %.2f", *info.pen_pressure, curve(*info.pen_pressure));
    else
        ImGui::TextDisabled("Pressure in (right), brush pressure out (up).");
    ImGui::TextDisabled("Drag a point; double-click adds one, right-click removes one.");
    return edit;
}

TabletEdit button_combo(UiState& ui, const char* label, const char* widget,
                        PointerButton& binding) {
    TabletEdit edit = TabletEdit::None;
    ImGui::SetNextItemWidth(260);
    if (ImGui::BeginCombo(label, button_label(binding))) {
        for (const ButtonChoice& c : kButtonChoices)
            if (ImGui::Selectable(c.label, c.button == binding)) {
                binding = c.button;
                edit = TabletEdit::Done;
            }
        ImGui::EndCombo();
    }
    note_widget(ui, widget);
    return edit;
}

} // namespace

TabletEdit draw_tablet_panel(UiState& ui, const TabletPanelInfo& info,
                             tablet::PenMappingSettings& settings) {
    if (!ui.show_tablet_panel) {
        ui.tablet_curve_drag.reset();
        ui.tablet_panel_rect = {};
        return TabletEdit::None;
    }
    ImGui::SetNextWindowPos(ImVec2(float(kToolboxWidth) + 24, 48), ImGuiCond_Appearing);
    bool open = true;
    TabletEdit edit = TabletEdit::None;
    const auto note = [&](TabletEdit e) {
        if (e != TabletEdit::None && edit != TabletEdit::Done)
            edit = e;
    };
    if (ImGui::Begin("Tablet", &open,
                     ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse)) {
        tablets_section(info);
        ImGui::Separator();
        ImGui::TextUnformatted("Pressure curve");
        note(curve_editor(ui, info, settings.pressure_curve));
        if (ImGui::Button("Reset")) {
            settings.pressure_curve = paint::Curve::identity();
            note(TabletEdit::Done);
        }
        note_widget(ui, "tablet:reset");
        ImGui::Separator();
        note(button_combo(ui, "Side button 1", "tablet:barrel1", settings.barrel1));
        note(button_combo(ui, "Side button 2", "tablet:barrel2", settings.barrel2));
        if (ImGui::Checkbox("Keep the tablet's aspect ratio", &settings.keep_aspect))
            note(TabletEdit::Done);
        note_widget(ui, "tablet:keep aspect");
        ImGui::Separator();
        ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + kWrapWidth);
        if (!info.settings_problem.empty())
            ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s",
                               info.settings_problem.c_str());
        if (info.settings_file.empty())
            ImGui::TextDisabled("Not saved: neither XDG_CONFIG_HOME nor HOME is set.");
        else
            ImGui::TextDisabled("Settings file: %s", info.settings_file.c_str());
        ImGui::PopTextWrapPos();
    }
    const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
    ui.tablet_panel_rect = {pos.x, pos.y, size.x, size.y};
    ImGui::End();
    if (!open) {
        ui.show_tablet_panel = false;
        ui.tablet_curve_drag.reset();
    }
    return edit;
}

bool over_tablet_panel(const UiState& ui, glm::dvec2 cursor) noexcept {
    return ui.show_tablet_panel && ui.tablet_panel_rect.contains(cursor);
}

} // namespace capriccio::app
