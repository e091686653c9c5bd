#include "capriccio/document/document.h"

#include "capriccio/core/error.h"
#include "capriccio/effects/effect.h"
#include "capriccio/effects/grain.h"
#include "capriccio/geometry/geometry.h"
#include "capriccio/paint/canvas_surface.h"
#include "capriccio/paint/colour_source.h"

#include <algorithm>
#include <memory>

namespace capriccio {
namespace {

/// The pixel column or row of an image coordinate; far outside any image (a recipe may say
/// 1e12) it stays far outside instead of overflowing int, which is undefined.
int pixel_of(float v) noexcept {
    return int(std::clamp(v, -1.0e9f, 1.0e9f));
}

} // namespace

namespace {

void check_ids(const std::optional<Plane<std::uint32_t>>& ids, const EPix& input,
               const char* what) {
    if (ids && (ids->width() != input.width() || ids->height() != input.height()))
        throw ParameterError(std::string(what) + " ids do not have the image's size");
}

/// Forwards to a shared colour source (the document's cached effect), so that it can be wrapped
/// (grain) like any other.
class SharedColour final : public paint::ColourSource {
public:
    explicit SharedColour(std::shared_ptr<const paint::ColourSource> source)
        : m_source(std::move(source)) {}
    void colour_row(int y, int x0, int x1, Rgba* out) const noexcept override {
        m_source->colour_row(y, x0, x1, out);
    }

private:
    std::shared_ptr<const paint::ColourSource> m_source;
};

} // namespace

Document::Document(EPix input, DocumentSettings settings)
    : m_input(std::move(input)), m_settings(settings), m_canvas(m_input.colour),
      m_depth(m_input.depth), m_material(m_input.material),
      m_accumulation(m_input.width(), m_input.height(), 0.0f),
      m_scratch(m_input.width(), m_input.height(), 0.0f), m_materials(m_input.materials),
      m_normal(m_input.normal) {}

void Document::set_plane_ids(std::optional<Plane<std::uint32_t>> ids) {
    check_ids(ids, m_input, "plane");
    m_plane_ids = std::move(ids);
}

void Document::set_orientation_ids(std::optional<Plane<std::uint32_t>> ids) {
    check_ids(ids, m_input, "orientation");
    m_orientation_ids = std::move(ids);
}

void Document::set_geometry(std::shared_ptr<const Geometry> geometry) {
    if (geometry &&
        (geometry->width() != m_input.width() || geometry->height() != m_input.height()))
        throw ParameterError("the geometry does not have the image's size");
    m_input_geometry = geometry;
    m_geometry = std::move(geometry);
    m_effect_cache = {}; // effects made with the old geometry
}

paint::LockSources Document::lock_sources() const noexcept {
    // Cryptomatte coverage describes the input's materials: once modelling has changed them,
    // locks compare the ids themselves.
    bool modelled = false;
    for (std::size_t i = 0; i < m_cursor; ++i)
        modelled = modelled || m_entries[i].model_other.has_value();
    return {.material = &m_material,
            .plane = m_plane_ids ? &*m_plane_ids : nullptr,
            .orientation = m_orientation_ids ? &*m_orientation_ids : nullptr,
            .depth = &m_depth,
            .input_colour = &m_input.colour,
            .material_coverage =
                m_input.material_coverage && !modelled ? &*m_input.material_coverage : nullptr,
            .normal = m_normal ? &*m_normal : nullptr};
}

std::vector<PlaneBytes> Document::planes_of(const std::vector<int>& ids) {
    std::vector<PlaneBytes> planes;
    for (int id : ids)
        switch (DocumentPlane(id)) {
        case DocumentPlane::Canvas:
            planes.push_back(plane_bytes(m_canvas));
            break;
        case DocumentPlane::Depth:
            planes.push_back(plane_bytes(m_depth));
            break;
        case DocumentPlane::Material:
            planes.push_back(plane_bytes(m_material));
            break;
        case DocumentPlane::Accumulation:
            planes.push_back(plane_bytes(m_accumulation));
            break;
        case DocumentPlane::Normal:
            planes.push_back(plane_bytes(*m_normal));
            break;
        }
    return planes;
}

void Document::run(const Operation& op, Entry& entry) {
    if (op.kind == OperationKind::PlaceCutout || op.kind == OperationKind::DepthStroke) {
        run_model(op, entry);
        return;
    }
    if (op.kind == OperationKind::Checkpoint) {
        auto it = m_checkpoints.find(op.name);
        entry.checkpoint_existed = it != m_checkpoints.end();
        if (entry.checkpoint_existed) {
            entry.checkpoint_other = std::move(it->second);
            it->second = m_canvas;
        } else {
            m_checkpoints.emplace(op.name, m_canvas);
        }
        entry.bytes = entry.checkpoint_other.size() * sizeof(Rgba);
        return;
    }
    if (op.kind == OperationKind::ReleaseAccumulation) {
        const int id = int(DocumentPlane::Accumulation);
        TileRecorder recorder(planes_of({id}), {id});
        const int w = m_accumulation.width(), h = m_accumulation.height();
        for (int ty = 0; ty < h; ty += kTileSize)
            for (int tx = 0; tx < w; tx += kTileSize) {
                const Rect t =
                    Rect{tx, ty, tx + kTileSize, ty + kTileSize}.intersected({0, 0, w, h});
                bool any = false;
                for (int y = t.y0; y < t.y1 && !any; ++y)
                    for (int x = t.x0; x < t.x1; ++x)
                        any = any || m_accumulation.at(x, y) != 0.0f;
                if (!any)
                    continue;
                recorder.before_write(t);
                for (int y = t.y0; y < t.y1; ++y)
                    std::fill_n(m_accumulation.row(y).data() + t.x0, t.width(), 0.0f);
            }
        entry.tiles = recorder.take();
        entry.bytes = entry.tiles.bytes();
        return;
    }

    // Stroke or Fill.
    std::unique_ptr<paint::ColourSource> colour;
    switch (op.colour.kind) {
    case ColourKind::Flat:
        colour = std::make_unique<paint::FlatColour>(op.colour.flat);
        break;
    case ColourKind::PickUp:
        colour = std::make_unique<paint::ImageColour>(m_input.colour);
        break;
    case ColourKind::Checkpoint: {
        const Plane<Rgba>* source = checkpoint(op.colour.checkpoint);
        if (!source)
            throw ParameterError("no checkpoint named '" + op.colour.checkpoint + "'");
        colour = std::make_unique<paint::ImageColour>(*source);
        break;
    }
    case ColourKind::Effect: // made below, or taken from the cache
        break;
    }
    if (op.colour.kind == ColourKind::Effect)
        colour = std::make_unique<SharedColour>(effect_source(op));
    if (!op.colour.grain.empty() && op.colour.grain_strength != 0.0f)
        colour = effects::with_grain(std::move(colour), effects::find_texture(op.colour.grain),
                                     {.strength = op.colour.grain_strength,
                                      .scale = op.colour.grain_scale,
                                      .contrast = op.colour.grain_contrast});
    const paint::ColourSource& source = *colour;
    const bool accumulate = op.paint.locks.accumulation;
    std::vector<int> ids{int(DocumentPlane::Canvas)};
    if (accumulate)
        ids.push_back(int(DocumentPlane::Accumulation));
    TileRecorder recorder(planes_of(ids), ids, &m_tile_pool);
    const paint::LockSources sources = lock_sources();
    // Capture the locks before recording anything, so a missing source leaves no trace.
    (void)paint::capture_lock(op.paint.locks, sources,
                              pixel_of(op.kind == OperationKind::Fill ? op.fill_x
                                       : op.samples.empty()           ? 0.0f
                                                                      : op.samples.front().x),
                              pixel_of(op.kind == OperationKind::Fill ? op.fill_y
                                       : op.samples.empty()           ? 0.0f
                                                                      : op.samples.front().y));
    Plane<float>& alpha = accumulate ? m_accumulation : m_scratch;
    paint::CanvasSurface surface(m_input, sources, m_canvas, alpha, source, op.paint, &recorder);
    if (op.kind == OperationKind::Stroke)
        paint::paint_stroke(surface, op.brush, op.samples, op.seed);
    else
        surface.fill(pixel_of(op.fill_x), pixel_of(op.fill_y), op.fill_opacity, m_settings.threads);
    if (!accumulate) // keep the scratch alpha zero between operations
        for (int index : recorder.touched_tiles()) {
            const Rect t = recorder.tile_rect(index);
            for (int y = t.y0; y < t.y1; ++y)
                std::fill_n(m_scratch.row(y).data() + t.x0, t.width(), 0.0f);
        }
    entry.tiles = recorder.take();
    entry.bytes = entry.tiles.bytes();
    m_tile_pool_bytes = 0;
    for (const std::vector<std::byte>& d : m_tile_pool)
        m_tile_pool_bytes += d.capacity();
}

std::shared_ptr<const paint::ColourSource> Document::effect_source(const Operation& op) {
    const std::uint64_t state = m_cursor == 0 ? 0 : m_entries[m_cursor - 1].serial;
    EffectCache& c = m_effect_cache;
    if (c.source && c.state == state && c.seed == op.seed && c.colour == op.colour)
        return c.source;
    const effects::EffectContext context{
        .input = m_input,
        .canvas = m_canvas,
        .depth = m_depth,
        .material = m_material,
        .geometry = m_geometry.get(),
        .colour = {op.colour.flat.r, op.colour.flat.g, op.colour.flat.b},
        .seed = op.seed,
        .threads = m_settings.threads};
    c.source = effects::make_effect(op.colour.effect, context, op.colour.params);
    c.state = state;
    c.seed = op.seed;
    c.colour = op.colour;
    return c.source;
}

void Document::apply(const Operation& op) {
    // The redo steps go; their tile buffers are kept (up to a bound) for the next operations,
    // which then neither allocate nor fault in fresh pages.
    constexpr std::size_t kPoolBytes = std::size_t(256) << 20;
    const std::size_t pool_cap = std::min(kPoolBytes, m_settings.memory_budget);
    for (std::size_t i = m_cursor; i < m_entries.size(); ++i) {
        m_history_bytes -= i >= m_floor ? m_entries[i].bytes : 0;
        for (std::vector<std::byte>& d : m_entries[i].tiles.data)
            if (m_tile_pool_bytes + d.capacity() <= pool_cap) {
                m_tile_pool_bytes += d.capacity();
                m_tile_pool.push_back(std::move(d));
            }
    }
    m_entries.erase(m_entries.begin() + std::ptrdiff_t(m_cursor), m_entries.end());
    Entry entry;
    entry.op = op;
    entry.serial = m_next_serial++;
    run(op, entry);
    m_entries.push_back(std::move(entry));
    m_history_bytes += m_entries.back().bytes;
    ++m_cursor;
    drop_to_budget();
}

void Document::drop_to_budget() {
    while (m_history_bytes > m_settings.memory_budget && m_floor < m_cursor) {
        Entry& e = m_entries[m_floor];
        m_history_bytes -= e.bytes;
        e.tiles = {};
        e.checkpoint_other = {};
        if (e.model_other)
            e.model_other->second = nullptr;
        e.bytes = 0;
        ++m_floor;
    }
}

void Document::swap_entry(Entry& entry) {
    if (entry.op.kind == OperationKind::Checkpoint) {
        auto it = m_checkpoints.find(entry.op.name);
        if (entry.checkpoint_existed) {
            std::swap(it->second, entry.checkpoint_other);
        } else if (it != m_checkpoints.end()) { // undo: the checkpoint did not exist before
            entry.checkpoint_other = std::move(it->second);
            m_checkpoints.erase(it);
        } else { // redo
            m_checkpoints.emplace(entry.op.name, std::move(entry.checkpoint_other));
            entry.checkpoint_other = {};
        }
        return;
    }
    if (entry.model_other) {
        std::swap(m_materials, entry.model_other->first);
        std::shared_ptr<const Geometry> geometry = m_geometry;
        adopt_geometry(std::move(entry.model_other->second));
        entry.model_other->second = std::move(geometry);
    }
    const std::vector<PlaneBytes> planes = planes_of(entry.tiles.plane_ids);
    entry.tiles.swap_with(planes);
}

bool Document::undo() {
    if (!can_undo())
        return false;
    --m_cursor;
    swap_entry(m_entries[m_cursor]);
    return true;
}

bool Document::redo() {
    if (!can_redo())
        return false;
    swap_entry(m_entries[m_cursor]);
    ++m_cursor;
    return true;
}

std::vector<Operation> Document::operations() const {
    std::vector<Operation> ops;
    ops.reserve(m_cursor);
    for (std::size_t i = 0; i < m_cursor; ++i)
        ops.push_back(m_entries[i].op);
    return ops;
}

std::vector<Operation> Document::undone_operations() const {
    std::vector<Operation> ops;
    for (std::size_t i = m_cursor; i < m_entries.size(); ++i)
        ops.push_back(m_entries[i].op);
    return ops;
}

std::vector<std::string> Document::checkpoint_names() const {
    std::vector<std::string> names;
    for (const auto& [name, plane] : m_checkpoints)
        names.push_back(name);
    return names;
}

Document Document::replayed() const {
    Document doc(m_input, m_settings);
    doc.m_plane_ids = m_plane_ids;
    doc.m_orientation_ids = m_orientation_ids;
    doc.m_input_geometry = m_input_geometry;
    doc.adopt_geometry(m_input_geometry);
    for (const Operation& op : operations())
        doc.apply(op);
    return doc;
}

const Plane<Rgba>* Document::checkpoint(const std::string& name) const {
    auto it = m_checkpoints.find(name);
    return it == m_checkpoints.end() ? nullptr : &it->second;
}

} // namespace capriccio
