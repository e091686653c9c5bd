// The brush cursor: the dab's real footprint under the mouse. On the paper a circle; in
// perspective the disc the dab paints, lying on the surface, seen as an ellipse that shrinks
// with distance.
#include "brush_cursor.h"
#include "app.h"
#include "capriccio/geometry/geometry.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <imgui.h>

namespace capriccio::app {

std::vector<glm::dvec2> perspective_footprint(const Document& document, glm::dvec2 image_point,
                                              double radius, int segments) {
    const Plane<float>& depth = document.depth();
    const int x = int(std::floor(image_point.x)), y = int(std::floor(image_point.y));
    if (!depth.contains(x, y) || !std::isfinite(depth.at(x, y)) || !(radius > 0))
        return {};
    const Camera& camera = document.input().camera;
    const glm::dvec3 centre = camera.world_point(image_point, depth.at(x, y));
    // The surface normal: the derived geometry's, else the document's normal pass, else facing
    // the eye.
    glm::dvec3 n{0.0};
    if (const Geometry* g = document.geometry(); g && g->normal.contains(x, y))
        n = glm::dvec3(g->normal.at(x, y));
    else if (document.normal() && document.normal()->contains(x, y))
        n = glm::dvec3(document.normal()->at(x, y));
    if (!(glm::dot(n, n) > 1e-12))
        n = -camera.ray_direction(image_point);
    n = glm::normalize(n);
    // Two directions in the surface.
    const glm::dvec3 helper = std::abs(n.z) < 0.9 ? glm::dvec3{0, 0, 1} : glm::dvec3{1, 0, 0};
    const glm::dvec3 t1 = glm::normalize(glm::cross(n, helper));
    const glm::dvec3 t2 = glm::cross(n, t1);
    std::vector<glm::dvec2> outline;
    outline.reserve(std::size_t(segments));
    for (int i = 0; i < segments; ++i) {
        const double a = 2 * 3.14159265358979323846 * i / segments;
        const glm::dvec3 p = centre + radius * (std::cos(a) * t1 + std::sin(a) * t2);
        const glm::dvec3 q = camera.project(p);
        if (!(q.z > 0) || !std::isfinite(q.x) || !std::isfinite(q.y))
            return {};
        outline.push_back({q.x, q.y});
    }
    return outline;
}

void App::draw_brush_cursor() {
    const glm::dvec2 cursor = m_input.state().cursor;
    if (!m_document || !m_view.viewport().contains(cursor) || popup_open())
        return;
    if (m_tools.space_held() || m_tools.panning()) {
        ImGui::SetMouseCursor(ImGuiMouseCursor_Hand);
        return;
    }
    ImDrawList* draw = ImGui::GetBackgroundDrawList();
    const ImVec2 c(float(cursor.x), float(cursor.y));
    // Dark under light, so the outline shows on any picture.
    const ImU32 dark = IM_COL32(0, 0, 0, 160), light = IM_COL32(255, 255, 255, 220);
    auto cross = [&](float size) {
        draw->AddLine(ImVec2(c.x - size, c.y), ImVec2(c.x + size + 1, c.y), light);
        draw->AddLine(ImVec2(c.x, c.y - size), ImVec2(c.x, c.y + size + 1), light);
    };
    const Tool tool = m_ui.brush.tool;
    if (tool == Tool::Cutout || tool == Tool::PickPoint || tool == Tool::Fill) {
        cross(8);
        return;
    }
    const paint::Brush& b = m_ui.brush.brush;
    if (tool != Tool::DepthBrush && b.space == paint::BrushSpace::Perspective) {
        const std::vector<glm::dvec2> outline =
            perspective_footprint(*m_document, m_view.screen_to_image(cursor), b.radius, 48);
        if (!outline.empty()) {
            std::vector<ImVec2> points;
            for (const glm::dvec2& p : outline) {
                const glm::dvec2 s = m_view.image_to_screen(p);
                points.emplace_back(float(s.x), float(s.y));
            }
            draw->AddPolyline(points.data(), int(points.size()), dark, ImDrawFlags_Closed, 2.5f);
            draw->AddPolyline(points.data(), int(points.size()), light, ImDrawFlags_Closed, 1.0f);
        }
        cross(4);
        return;
    }
    const double radius =
        (tool == Tool::DepthBrush ? double(m_ui.brush.depth.radius) : double(b.radius)) *
        m_view.zoom();
    const float r = float(std::clamp(radius, 1.0, 4000.0));
    draw->AddCircle(c, r + 1, dark, 0, 1.5f);
    draw->AddCircle(c, r, light, 0, 1.0f);
    cross(4);
}

} // namespace capriccio::app
