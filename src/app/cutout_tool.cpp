#include "cutout_tool.h"

#include "capriccio/core/error.h"
#include "capriccio/model/document_view.h"

#include <cmath>
#include <fstream>
#include <utility>

#include <nlohmann/json.hpp>

namespace capriccio::app {
namespace {

constexpr const char* kIndexName = "cutouts.json";
constexpr double kPi = 3.14159265358979323846;

CutoutEntry entry_of(const nlohmann::json& e, const std::filesystem::path& folder) {
    CutoutEntry c;
    c.file = folder / e.value("file", "");
    c.name = e.value("name", c.file.stem().string());
    c.height_m = e.value("height_m", 1.75);
    if (e.contains("origin") && e["origin"].is_array() && e["origin"].size() == 2)
        c.origin = {e["origin"][0].get<double>(), e["origin"][1].get<double>()};
    return c;
}

} // namespace

std::vector<CutoutEntry> read_cutout_index(const std::filesystem::path& folder) {
    const std::filesystem::path index = folder / kIndexName;
    std::ifstream in(index);
    if (!in)
        throw FileError(index.string(), "cannot read the cut-out index");
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("cutouts") || !j["cutouts"].is_array())
        throw FormatError(index.string(), "not a cut-out index (expected {\"cutouts\": [...]})");
    std::vector<CutoutEntry> entries;
    for (const auto& e : j["cutouts"])
        if (e.is_object() && e.contains("file"))
            entries.push_back(entry_of(e, folder));
    return entries;
}

model::Cutout load_cutout_file(const std::filesystem::path& path, double height_m) {
    // A picture from a folder with an index takes its real size from it.
    std::error_code ec;
    if (std::filesystem::exists(path.parent_path() / kIndexName, ec)) {
        try {
            for (const CutoutEntry& e : read_cutout_index(path.parent_path()))
                if (e.file.filename() == path.filename())
                    return model::load_cutout(path, e.name, e.height_m, e.origin);
        } catch (const FormatError&) {
            // A broken index beside the picture: the height given is used instead.
        }
    }
    return model::load_cutout(path, path.stem().string(), height_m);
}

model::CutoutPlacement cutout_placement(const CutoutSettings& s, glm::dvec2 at,
                                        const SceneUnits& units) {
    model::CutoutPlacement p;
    p.x = float(at.x);
    p.y = float(at.y);
    p.stance = s.stance;
    p.colour = s.colour;
    p.scale = s.scale;
    p.rotation_deg = s.rotation_deg;
    p.slide_m = s.stance == model::CutoutStance::Wall ? double(s.slide_m) : 0.0;
    p.lift_m = s.stance == model::CutoutStance::Upright ? 0.0 : double(s.lift_m);
    if (s.shadow && s.colour != model::CutoutColour::Transparent) {
        const double az = s.sun_azimuth_deg * kPi / 180, el = s.sun_elevation_deg * kPi / 180;
        const double h = std::cos(el);
        p.shadow_light = units.up_axis == 'Y'
                             ? glm::dvec3{h * std::cos(az), std::sin(el), -h * std::sin(az)}
                             : glm::dvec3{h * std::cos(az), h * std::sin(az), std::sin(el)};
        p.shadow_strength = s.shadow_strength;
    }
    return p;
}

void CutoutTool::set_cutout(model::Cutout cutout) {
    m_cutout = std::move(cutout);
    m_stale = true;
}

bool CutoutTool::begin(const Document& document, glm::dvec2 at, const CutoutSettings& settings,
                       std::string& error) {
    if (!m_cutout) {
        error = "Choose a cut-out first";
        return false;
    }
    try {
        model::cutout_frame(model::model_view(document), *m_cutout,
                            cutout_placement(settings, at, document.input().units));
    } catch (const Error& e) {
        error = e.what();
        return false;
    }
    m_anchor = at;
    m_active = true;
    m_stale = true;
    m_bounds = {};
    m_preview = document.canvas();
    return true;
}

Rect CutoutTool::update(const Document& document, const CutoutSettings& settings, Rgb tint,
                        std::string& error) {
    if (!m_active || !m_cutout)
        return {};
    model::CutoutPlacement p = cutout_placement(settings, m_anchor, document.input().units);
    if (!m_stale && p == m_shown && tint == m_shown_tint)
        return {};
    const model::ModelView view = model::model_view(document);
    model::CutoutFrame frame;
    try {
        frame = model::cutout_frame(view, *m_cutout, p);
    } catch (const Error& e) {
        // Dragged off every surface: stay where it last stood.
        error = e.what();
        m_anchor = {m_shown.x, m_shown.y};
        if (!m_stale)
            return {};
        p = m_shown;
        frame = model::cutout_frame(view, *m_cutout, p);
    }
    const Rect changed = frame.bounds.united(m_bounds);
    model::render_cutout_preview(view, *m_cutout, p, tint, m_preview, changed);
    m_bounds = frame.bounds;
    m_shown = p;
    m_shown_tint = tint;
    m_stale = false;
    return changed;
}

void CutoutTool::canvas_changed(const Document& document, Rect rect) {
    rect = rect.intersected(Rect::of_size(m_preview.width(), m_preview.height()));
    if (!m_active || rect.empty())
        return;
    for (int y = rect.y0; y < rect.y1; ++y)
        std::copy_n(document.canvas().row(y).data() + rect.x0, rect.width(),
                    m_preview.row(y).data() + rect.x0);
    m_stale = true;
}

Operation CutoutTool::commit(Rgb tint) {
    Operation op;
    op.kind = OperationKind::PlaceCutout;
    op.cutout = *m_cutout;
    op.placement = m_shown;
    op.colour.flat = {tint.r, tint.g, tint.b, 1};
    cancel();
    return op;
}

Rect CutoutTool::cancel() noexcept {
    m_active = false;
    m_stale = true;
    m_preview = {};
    return std::exchange(m_bounds, Rect{});
}

} // namespace capriccio::app
