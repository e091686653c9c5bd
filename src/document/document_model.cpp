// The modelling operations of a document: cut-outs and the z-buffer brush change depth, material
// and normals, so the geometry is derived again there and the material table grows.
#include "capriccio/core/error.h"
#include "capriccio/document/document.h"
#include "capriccio/geometry/geometry.h"
#include "capriccio/model/cutout.h"
#include "capriccio/model/depth_brush.h"
#include "model_epix.h"

#include <algorithm>

namespace capriccio {
namespace {

/// About the bytes a geometry holds, for the history's budget.
std::size_t geometry_bytes(const Geometry& g) noexcept {
    const std::size_t n = std::size_t(g.width()) * std::size_t(g.height());
    return n * (sizeof(glm::vec3) + sizeof(float) + 3 + sizeof(std::uint32_t) +
                sizeof(std::uint16_t) + 1);
}

} // namespace

EPix Document::model_epix(bool with_canvas) const {
    return document_detail::model_epix(*m_input, {.colour = with_canvas ? &m_canvas : nullptr,
                                                  .depth = &m_depth,
                                                  .material = &m_material,
                                                  .normal = m_normal ? &*m_normal : nullptr,
                                                  .materials = &m_materials});
}

void Document::adopt_geometry(std::shared_ptr<const Geometry> geometry) {
    m_geometry = std::move(geometry);
    if (!m_geometry)
        return;
    const Geometry& g = *m_geometry;
    // Locks read 32-bit keys for every id kind; orientations are stored narrower.
    Plane<std::uint32_t> orientation(g.width(), g.height(), 0u);
    std::copy(g.orientation_id.pixels().begin(), g.orientation_id.pixels().end(),
              orientation.pixels().begin());
    m_plane_ids = g.plane_id;
    m_orientation_ids = std::move(orientation);
}

void Document::run_model(const Operation& op, Entry& entry) {
    IdTable materials_before = m_materials;
    std::vector<int> ids{int(DocumentPlane::Canvas), int(DocumentPlane::Depth),
                         int(DocumentPlane::Material)};
    if (m_normal)
        ids.push_back(int(DocumentPlane::Normal));
    TileRecorder recorder(planes_of(ids), ids, &m_tile_pool);
    model::ModelTarget target{.camera = m_input->camera,
                              .units = m_input->units,
                              .canvas = m_canvas,
                              .depth = m_depth,
                              .material = m_material,
                              .normal = m_normal ? &*m_normal : nullptr,
                              .geometry = m_geometry.get(),
                              .observer = &recorder};
    // Everything that can fail is checked before anything is written or named.
    std::string material_name;
    if (op.kind == OperationKind::PlaceCutout) {
        (void)model::cutout_frame(target.view(), op.cutout, op.placement);
        material_name = op.cutout.name.empty() ? std::string("Cut-out") : op.cutout.name;
    } else {
        if (op.depth_stroke.mode != model::DepthBrushMode::Background)
            (void)model::depth_stroke_plane(target.view(), op.depth_stroke, op.samples);
        material_name = model::depth_stroke_material(op.depth_stroke);
    }
    std::uint32_t material = 0;
    if (!material_name.empty()) {
        material = m_materials.find(material_name);
        if (material == 0)
            material = m_materials.add(material_name);
    }
    Rect changed;
    try {
        const Rgb tint{op.colour.flat.r, op.colour.flat.g, op.colour.flat.b};
        changed =
            op.kind == OperationKind::PlaceCutout
                ? model::place_cutout(target, op.cutout, op.placement, material, tint)
                : model::depth_stroke(target, *m_input, op.depth_stroke, op.samples, material);
    } catch (...) { // not expected after the checks; leave no trace all the same
        TileSnapshot partial = recorder.take();
        partial.swap_with(planes_of(partial.plane_ids));
        m_materials = std::move(materials_before);
        throw;
    }
    entry.tiles = recorder.take();
    entry.bytes = entry.tiles.bytes();
    std::shared_ptr<const Geometry> geometry_before = m_geometry;
    if (m_geometry && !changed.empty()) {
        auto g = std::make_shared<Geometry>(*m_geometry);
        update_geometry(*g, model_epix(), changed);
        adopt_geometry(std::move(g));
        entry.bytes += geometry_bytes(*m_geometry);
    }
    entry.model_other.emplace(std::move(materials_before), std::move(geometry_before));
    m_tile_pool_bytes = 0;
    for (const std::vector<std::byte>& d : m_tile_pool)
        m_tile_pool_bytes += d.capacity();
}

} // namespace capriccio
