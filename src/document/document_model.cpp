// The modelling operations of a document: cut-outs and the z-buffer brush change depth, material
// and normals, so the geometry is derived again there and the material table grows.
#include "capriccio/core/error.h"
#include "capriccio/core/parallel_for.h"
#include "capriccio/document/document.h"
#include "capriccio/geometry/geometry.h"
#include "capriccio/model/cutout.h"
#include "capriccio/model/depth_brush.h"
#include "model_epix.h"
#include "model_painting.h"

#include <algorithm>

namespace capriccio {
namespace {

/// A copy of `g` for the next step of the history, its big buffers copied on two threads at once:
/// fresh memory costs a page fault per page, and at 3840 × 2160 faulting in one copy of a
/// geometry took half a second on one thread.
std::shared_ptr<Geometry> copy_geometry(const Geometry& g) {
    auto copy = std::make_shared<Geometry>();
    copy->camera = g.camera;
    copy->options = g.options;
    copy->planes = g.planes;
    copy->orientations = g.orientations;
    copy->normal_check = g.normal_check;
    // Shared until the update of the copy takes its own: a copy of the kept runs is a fraction
    // of the segmentation of the whole image that their absence would cost.
    copy->segmentation = g.segmentation;
    parallel_for(
        0, 2,
        [&](int b0, int b1) {
            for (int b = b0; b < b1; ++b) {
                if (b == 0) {
                    copy->normal = g.normal; // half of the bytes
                    continue;
                }
                copy->curvature = g.curvature;
                copy->silhouette = g.silhouette;
                copy->crease = g.crease;
                copy->material_edge = g.material_edge;
                copy->plane_id = g.plane_id;
                copy->normal_disagrees = g.normal_disagrees;
            }
        },
        g.options.threads, 1);
    return copy;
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
    m_plane_ids = g.plane_id;
    m_orientation_ids = orientation_ids(g);
}

model::ModelTarget Document::model_target(paint::WriteObserver* observer) {
    return {.camera = m_input->camera,
            .units = m_input->units,
            .canvas = m_canvas,
            .depth = m_depth,
            .material = m_material,
            .normal = m_normal ? &*m_normal : nullptr,
            .geometry = m_geometry.get(),
            .observer = observer};
}

std::unique_ptr<Document::ModelPainting> Document::start_model(const Operation& op) {
    std::vector<int> ids{int(DocumentPlane::Canvas), int(DocumentPlane::Depth),
                         int(DocumentPlane::Material)};
    if (m_normal)
        ids.push_back(int(DocumentPlane::Normal));
    auto painting = std::make_unique<ModelPainting>(*this, ids);
    const model::ModelTarget target = model_target(nullptr);
    // Everything that can fail is checked (a z-buffer stroke: resolved) before anything is
    // written or named.
    std::string material_name;
    if (op.kind == OperationKind::PlaceCutout) {
        (void)model::cutout_frame(target.view(), op.cutout, op.placement);
        material_name = op.cutout.name.empty() ? std::string("Cut-out") : op.cutout.name;
    } else {
        painting->fill =
            model::resolve_depth_stroke(target, *m_input, op.depth_stroke, op.samples, 0);
        material_name = model::depth_stroke_material(op.depth_stroke);
    }
    if (!material_name.empty()) {
        painting->material = m_materials.find(material_name);
        if (painting->material == 0)
            painting->material = m_materials.add(material_name);
        painting->fill.material = painting->material; // else the one under the first pixel
    }
    return painting;
}

Rect Document::write_model(ModelPainting& painting, const Operation& op,
                           std::span<const paint::StrokeSample> samples) {
    model::ModelTarget target = model_target(&painting.recorder);
    const Rgb tint{op.colour.flat.r, op.colour.flat.g, op.colour.flat.b};
    const Rect changed =
        op.kind == OperationKind::PlaceCutout
            ? model::place_cutout(target, op.cutout, op.placement, painting.material, tint)
            : model::depth_stroke_piece(target, op.depth_stroke, painting.fill, samples);
    painting.changed = painting.changed.united(changed);
    return changed;
}

void Document::finish_model(ModelPainting& painting, Entry& entry, bool derive_geometry) {
    entry.tiles = painting.recorder.take();
    entry.bytes = entry.tiles.bytes();
    std::shared_ptr<const Geometry> geometry_before = m_geometry;
    if (derive_geometry && m_geometry && !painting.changed.empty()) {
        auto g = copy_geometry(*m_geometry);
        {
            // The document's planes are lent to the EPix the update reads, not copied as
            // model_epix does: at 3840 × 2160 the copy took most of a second.
            EPix lent;
            lent.camera = m_input->camera;
            lent.colour = std::move(m_canvas);
            lent.depth = std::move(m_depth);
            lent.material = std::move(m_material);
            if (m_normal)
                lent.normal = std::move(m_normal);
            const auto give_back = [&] {
                m_canvas = std::move(lent.colour);
                m_depth = std::move(lent.depth);
                m_material = std::move(lent.material);
                if (lent.normal)
                    m_normal = std::move(lent.normal);
            };
            try {
                update_geometry(*g, lent, painting.changed);
            } catch (...) {
                give_back();
                throw;
            }
            give_back();
        }
        adopt_geometry(std::move(g));
        entry.bytes += geometry_bytes(*m_geometry);
    }
    entry.model_other.emplace(std::move(painting.materials_before), std::move(geometry_before));
    m_tile_pool_bytes = 0;
    for (const std::vector<std::byte>& d : m_tile_pool)
        m_tile_pool_bytes += d.capacity();
}

void Document::run_model(const Operation& op, Entry& entry) {
    const std::unique_ptr<ModelPainting> painting = start_model(op);
    try {
        write_model(*painting, op, op.samples);
    } catch (...) { // not expected after the checks; leave no trace all the same
        TileSnapshot partial = painting->recorder.take();
        partial.swap_with(planes_of(partial.plane_ids));
        m_materials = std::move(painting->materials_before);
        throw;
    }
    finish_model(*painting, entry, true);
}

} // namespace capriccio
