#include "history_panel.h"

#include "capriccio/paint/paint_mode.h"
#include "panels.h"

#include <algorithm>
#include <utility>

#include <fmt/format.h>
#include <imgui.h>

namespace capriccio::app {
namespace {

std::string effect_label(const ColourSpec& colour) {
    switch (colour.kind) {
    case ColourKind::Flat:
        return "flat colour";
    case ColourKind::PickUp:
        return "restore";
    case ColourKind::Checkpoint:
        return "checkpoint " + colour.checkpoint;
    case ColourKind::Effect:
        return colour.effect;
    }
    return "";
}

const char* stance_label(model::CutoutStance s) {
    switch (s) {
    case model::CutoutStance::Upright:
        return "upright";
    case model::CutoutStance::Flat:
        return "flat";
    case model::CutoutStance::Wall:
        return "on the wall";
    }
    return "";
}

const char* depth_mode_label(model::DepthBrushMode m) {
    switch (m) {
    case model::DepthBrushMode::ExtendPlane:
        return "extend plane";
    case model::DepthBrushMode::NewPlane:
        return "new plane";
    case model::DepthBrushMode::Background:
        return "push back to background";
    }
    return "";
}

} // namespace

std::string describe_operation(const Operation& op) {
    switch (op.kind) {
    case OperationKind::Stroke: {
        const bool paper = op.brush.space == paint::BrushSpace::Paper;
        const std::string size = fmt::format("{:.3g} {}, {} samples", op.brush.radius,
                                             paper ? "px" : "units", op.samples.size());
        if (op.paint.mode == paint::PaintMode::Erase)
            return "Eraser: " + size;
        return fmt::format("Stroke: {}, {}, {}", effect_label(op.colour),
                           paint::paint_mode_name(op.paint.mode), size);
    }
    case OperationKind::Fill:
        return fmt::format("Fill: {}, {}, at {:.0f},{:.0f}", effect_label(op.colour),
                           paint::paint_mode_name(op.paint.mode), op.fill_x, op.fill_y);
    case OperationKind::Checkpoint:
        return "Checkpoint " + op.name;
    case OperationKind::ReleaseAccumulation:
        return "Release accumulation";
    case OperationKind::PlaceCutout: {
        const model::CutoutPlacement& p = op.placement;
        std::string extra;
        if (p.colour == model::CutoutColour::Transparent)
            extra += ", transparent";
        else if (p.colour == model::CutoutColour::Tinted)
            extra += ", tinted";
        if (p.rotation_deg != 0)
            extra += fmt::format(", {:.0f} deg", p.rotation_deg);
        if (p.shadow_light)
            extra += ", shadow";
        return fmt::format("Cut-out {}: {}, {:.2f} m, at {:.0f},{:.0f}{}", op.cutout.name,
                           stance_label(p.stance), op.cutout.height_m * p.scale, p.x, p.y, extra);
    }
    case OperationKind::DepthStroke:
        return fmt::format("Z-brush: {}, {:.3g} px, {} samples{}",
                           depth_mode_label(op.depth_stroke.mode), op.depth_stroke.radius,
                           op.samples.size(),
                           op.depth_stroke.material.empty() ? "" : ", " + op.depth_stroke.material);
    }
    return "Operation";
}

void HistoryList::sync(const Document* document, std::uint64_t revision) {
    if (document == m_document && revision == m_revision)
        return;
    std::vector<std::string> now;
    if (document)
        for (const Operation& op : document->operations())
            now.push_back(describe_operation(op));
    if (document != m_document || !document) {
        m_undone.clear();
    } else if (now.size() < m_applied.size()) {
        // Undone: they wait, newest undone first, for redo.
        for (std::size_t i = m_applied.size(); i-- > now.size();)
            m_undone.insert(m_undone.begin(), m_applied[i]);
    } else {
        const std::size_t redone = std::min(now.size() - m_applied.size(), m_undone.size());
        m_undone.erase(m_undone.begin(), m_undone.begin() + std::ptrdiff_t(redone));
    }
    // A new operation drops what was undone (the document drops its redo steps).
    if (!document || !document->can_redo())
        m_undone.clear();
    m_applied = std::move(now);
    m_document = document;
    m_revision = revision;
}

void draw_history_list(UiState& ui, const Document* d, const HistoryList& history,
                       std::vector<Command>& commands) {
    ImGui::BeginDisabled(!d || !d->can_undo());
    if (ImGui::Button("Undo"))
        commands.push_back({.kind = CommandKind::Undo});
    ImGui::EndDisabled();
    note_widget(ui, "Undo");
    ImGui::SameLine();
    ImGui::BeginDisabled(!d || !d->can_redo());
    if (ImGui::Button("Redo"))
        commands.push_back({.kind = CommandKind::Redo});
    ImGui::EndDisabled();
    note_widget(ui, "Redo");
    if (!d)
        return;
    ImGui::SameLine();
    ImGui::TextDisabled("History: %.1f MB of undo", double(d->history_bytes()) / (1024.0 * 1024.0));
    const std::size_t n = history.applied().size();
    const float rows = float(kHistoryRows);
    if (!ImGui::BeginListBox("##history", ImVec2(-1, rows * ImGui::GetTextLineHeightWithSpacing())))
        return;
    ImGuiStorage* storage = ImGui::GetStateStorage();
    const ImGuiID shown_key = ImGui::GetID("##shown");
    const bool scroll = storage->GetInt(shown_key, -1) != int(n);
    storage->SetInt(shown_key, int(n));
    auto line = [&](std::size_t keep, const std::string& label, bool undone) {
        if (undone)
            ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
        const std::string id = label + "##h" + std::to_string(keep);
        if (ImGui::Selectable(id.c_str(), keep == n && !undone) && keep != n)
            commands.push_back(
                {.kind = CommandKind::HistoryGoTo, .argument = std::to_string(keep)});
        if (keep == n && !undone && scroll)
            ImGui::SetScrollHereY(0.5f); // the current state in view after each change
        if (undone)
            ImGui::PopStyleColor();
        note_widget(ui, "history:" + std::to_string(keep));
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("%s", label.c_str());
    };
    line(0, "Opened (the input)", false);
    for (std::size_t i = 0; i < n; ++i)
        line(i + 1, history.applied()[i], false);
    for (std::size_t i = 0; i < history.undone().size(); ++i)
        line(n + i + 1, history.undone()[i], true);
    ImGui::EndListBox();
}

} // namespace capriccio::app
