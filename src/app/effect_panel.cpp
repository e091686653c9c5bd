// The toolbox's effect list and the controls of the chosen effect's parameters, all made from
// the effects' own declarations: a new effect needs no code here.
#include "capriccio/effects/effect.h"
#include "panels.h"

#include <algorithm>
#include <string>

#include <fmt/format.h>
#include <imgui.h>
#include <imgui_stdlib.h>

namespace capriccio::app {
namespace {

void help_tooltip(const std::string& help) {
    if (!help.empty() && ImGui::IsItemHovered())
        ImGui::SetTooltip("%s", help.c_str());
}

/// One parameter's control; writes into `params` only when the user changes it.
void param_control(const effects::ParamSpec& spec, effects::EffectParams& params,
                   std::vector<Command>& commands) {
    using effects::ParamType;
    const effects::ParamValue value =
        params.has(spec.key) ? params.values().find(spec.key)->second : spec.default_value;
    const std::string id = spec.label + "##" + spec.key;
    switch (spec.type) {
    case ParamType::Number: {
        float v = float(std::get<double>(value));
        const std::string format = spec.unit.empty() ? "%.3g" : "%.3g " + spec.unit;
        const ImGuiSliderFlags flags = spec.logarithmic ? ImGuiSliderFlags_Logarithmic : 0;
        // Ctrl+click types a value beyond the slider's range, within the accepted one.
        if (ImGui::SliderFloat(id.c_str(), &v, float(spec.ui_min), float(spec.ui_max),
                               format.c_str(), flags))
            params.set(spec.key, std::clamp(double(v), spec.min, spec.max));
        break;
    }
    case ParamType::Integer: {
        int v = int(std::get<double>(value));
        if (ImGui::SliderInt(id.c_str(), &v, int(spec.ui_min), int(spec.ui_max)))
            params.set(spec.key, std::clamp(double(v), spec.min, spec.max));
        break;
    }
    case ParamType::Toggle: {
        bool v = std::get<bool>(value);
        if (ImGui::Checkbox(id.c_str(), &v))
            params.set(spec.key, v);
        break;
    }
    case ParamType::Choice: {
        const std::string& v = std::get<std::string>(value);
        if (ImGui::BeginCombo(id.c_str(), v.c_str())) {
            for (const std::string& c : spec.choices)
                if (ImGui::Selectable(c.c_str(), c == v))
                    params.set(spec.key, c);
            ImGui::EndCombo();
        }
        break;
    }
    case ParamType::Colour: {
        // Edited as the eye sees it (sRGB); kept scene-linear.
        const Rgb c = std::get<Rgb>(value);
        float srgb[3] = {linear_to_srgb(c.r), linear_to_srgb(c.g), linear_to_srgb(c.b)};
        if (ImGui::ColorEdit3(id.c_str(), srgb))
            params.set(spec.key, Rgb{srgb_to_linear(srgb[0]), srgb_to_linear(srgb[1]),
                                     srgb_to_linear(srgb[2])});
        break;
    }
    case ParamType::Point: {
        const glm::dvec3 p = std::get<glm::dvec3>(value);
        if (ImGui::Button(("Pick##" + spec.key).c_str()))
            commands.push_back({.kind = CommandKind::PickPoint, .argument = spec.key});
        ImGui::SameLine();
        ImGui::Text("%s %.2f, %.2f, %.2f", spec.label.c_str(), p.x, p.y, p.z);
        break;
    }
    case ParamType::Texture: {
        std::string v = std::get<std::string>(value);
        if (ImGui::InputText(id.c_str(), &v, ImGuiInputTextFlags_EnterReturnsTrue))
            params.set(spec.key, v);
        break;
    }
    }
    help_tooltip(spec.help);
}

} // namespace

void effect_section(UiState& ui, std::vector<Command>& commands) {
    BrushState& b = ui.brush;
    // The scrolling list of the original, grouped by family.
    if (ImGui::BeginListBox("##effects", ImVec2(-1, 7 * ImGui::GetTextLineHeightWithSpacing()))) {
        std::string category;
        for (const effects::EffectInfo* e : effects::effect_registry()) {
            if (e->category != category) {
                category = e->category;
                ImGui::TextDisabled("%s", category.c_str());
            }
            if (ImGui::Selectable(("  " + e->label).c_str(), e->name == b.effect))
                b.effect = e->name;
            note_widget(ui, "effect:" + e->name);
            help_tooltip(e->help);
        }
        ImGui::EndListBox();
    }
    const effects::EffectInfo* effect = effects::find_effect(b.effect);
    if (!effect)
        return;
    effects::EffectParams& params = b.effect_params[effect->name];
    for (const effects::ParamSpec& spec : effect->params)
        param_control(spec, params, commands);
    if (!effect->params.empty() && ImGui::SmallButton("Defaults"))
        params = {};
}

} // namespace capriccio::app
