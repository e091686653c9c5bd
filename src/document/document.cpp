#include "capriccio/document/document.h"

#include "capriccio/core/error.h"
#include "capriccio/effects/effect.h"
#include "capriccio/effects/grain.h"
#include "capriccio/geometry/geometry.h"
#include "capriccio/paint/canvas_surface.h"
#include "capriccio/paint/colour_source.h"
#include "model_painting.h"

#include <algorithm>
#include <atomic>
#include <memory>

namespace capriccio {
namespace {

/// The pixel column or row of an image coordinate; far outside any image (a recipe may say
/// 1e12) it stays far outside instead of overflowing int, which is undefined.
int pixel_of(float v) noexcept {
    return int(std::clamp(v, -1.0e9f, 1.0e9f));
}

/// A step's number, unique in the process (see Document::step_serials).
std::uint64_t next_serial() noexcept {
    static std::atomic<std::uint64_t> next{1};
    return next.fetch_add(1, std::memory_order_relaxed);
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

namespace {

/// Marks the tiles written since the last take, for a live stroke to report, and passes every
/// write on to the undo recorder.
class TileMarks final : public paint::WriteObserver {
public:
    TileMarks(TileRecorder& recorder, int width, int height)
        : m_recorder(recorder), m_width(width), m_height(height),
          m_tiles_x((width + kTileSize - 1) / kTileSize),
          m_marked(std::size_t(m_tiles_x) * std::size_t((height + kTileSize - 1) / kTileSize)) {}
    void before_write(const Rect& rect) override {
        m_recorder.before_write(rect);
        const Rect r = rect.intersected(Rect::of_size(m_width, m_height));
        if (r.empty())
            return;
        for (int ty = r.y0 / kTileSize; ty <= (r.y1 - 1) / kTileSize; ++ty)
            for (int tx = r.x0 / kTileSize; tx <= (r.x1 - 1) / kTileSize; ++tx) {
                const int index = ty * m_tiles_x + tx;
                if (!m_marked[std::size_t(index)]) {
                    m_marked[std::size_t(index)] = 1;
                    m_list.push_back(index);
                }
            }
    }
    /// The tiles written since the last call, as rectangles clipped to the image.
    std::vector<Rect> take() {
        std::vector<Rect> rects;
        rects.reserve(m_list.size());
        for (int index : m_list) {
            rects.push_back(m_recorder.tile_rect(index));
            m_marked[std::size_t(index)] = 0;
        }
        m_list.clear();
        return rects;
    }

private:
    TileRecorder& m_recorder;
    int m_width, m_height, m_tiles_x;
    std::vector<std::uint8_t> m_marked;
    std::vector<int> m_list;
};

} // namespace

struct Document::Painting {
    Painting(Document& d, const Operation& operation, std::unique_ptr<paint::ColourSource> c,
             const std::vector<int>& plane_ids, bool live_stroke)
        : colour(std::move(c)), accumulate(operation.paint.locks.accumulation),
          recorder(d.planes_of(plane_ids), plane_ids, &d.m_tile_pool),
          marks(recorder, d.m_canvas.width(), d.m_canvas.height()),
          surface(*d.m_input, d.lock_sources(), d.m_canvas,
                  accumulate ? d.m_accumulation : d.m_scratch, *colour, operation.paint,
                  // Fills record from several threads at once: they go to the recorder itself.
                  live_stroke ? static_cast<paint::WriteObserver*>(&marks) : &recorder),
          dabber(operation.brush, operation.seed) {
        surface.set_threads(d.m_settings.threads);
    }

    std::unique_ptr<paint::ColourSource> colour;
    bool accumulate;
    TileRecorder recorder;
    TileMarks marks;
    paint::CanvasSurface surface;
    paint::StrokeDabber dabber;
    bool started = false; ///< the surface has begun the stroke (captured its locks)
    std::vector<paint::Dab> dabs;
};

Document::Document(EPix input, DocumentSettings settings)
    : Document(std::make_shared<const EPix>(std::move(input)), settings) {}

Document::Document(std::shared_ptr<const EPix> input, DocumentSettings settings)
    : m_input(std::move(input)), m_settings(settings), m_canvas(m_input->colour),
      m_depth(m_input->depth), m_material(m_input->material),
      m_accumulation(m_input->width(), m_input->height(), 0.0f),
      m_scratch(m_input->width(), m_input->height(), 0.0f), m_materials(m_input->materials),
      m_normal(m_input->normal) {}

Document::~Document() = default;
Document::Document(Document&&) noexcept = default;
Document& Document::operator=(Document&&) noexcept = default;

void Document::set_plane_ids(std::optional<Plane<std::uint32_t>> ids) {
    check_ids(ids, *m_input, "plane");
    m_plane_ids = std::move(ids);
}

void Document::set_orientation_ids(std::optional<Plane<std::uint32_t>> ids) {
    check_ids(ids, *m_input, "orientation");
    m_orientation_ids = std::move(ids);
}

void Document::set_geometry(std::shared_ptr<const Geometry> geometry) {
    if (geometry &&
        (geometry->width() != m_input->width() || geometry->height() != m_input->height()))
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
            .input_colour = &m_input->colour,
            .material_coverage =
                m_input->material_coverage && !modelled ? &*m_input->material_coverage : nullptr,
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
            it->second = std::make_shared<const Plane<Rgba>>(m_canvas);
        } else {
            m_checkpoints.emplace(op.name, std::make_shared<const Plane<Rgba>>(m_canvas));
        }
        entry.bytes = entry.checkpoint_other ? entry.checkpoint_other->size() * sizeof(Rgba) : 0;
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
    const std::unique_ptr<Painting> painting = start_painting(op, false);
    if (op.kind == OperationKind::Stroke)
        paint_samples(*painting, op.samples);
    else
        painting->surface.fill(
            pixel_of(op.fill_x), pixel_of(op.fill_y), op.fill_opacity, m_settings.threads,
            painting->accumulate ? paint::FillAlpha::Accumulate : paint::FillAlpha::Discard);
    finish_painting(*painting, entry);
}

std::unique_ptr<paint::ColourSource> Document::colour_of(const Operation& op) {
    std::unique_ptr<paint::ColourSource> colour;
    switch (op.colour.kind) {
    case ColourKind::Flat:
        colour = std::make_unique<paint::FlatColour>(op.colour.flat);
        break;
    case ColourKind::PickUp:
        colour = std::make_unique<paint::ImageColour>(m_input->colour);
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
    return colour;
}

std::unique_ptr<Document::Painting> Document::start_painting(const Operation& op, bool live) {
    std::unique_ptr<paint::ColourSource> colour = colour_of(op);
    std::vector<int> ids{int(DocumentPlane::Canvas)};
    if (op.paint.locks.accumulation)
        ids.push_back(int(DocumentPlane::Accumulation));
    // Capture the locks before recording anything, so a missing source leaves no trace.
    (void)paint::capture_lock(op.paint.locks, lock_sources(),
                              pixel_of(op.kind == OperationKind::Fill ? op.fill_x
                                       : op.samples.empty()           ? 0.0f
                                                                      : op.samples.front().x),
                              pixel_of(op.kind == OperationKind::Fill ? op.fill_y
                                       : op.samples.empty()           ? 0.0f
                                                                      : op.samples.front().y));
    return std::make_unique<Painting>(*this, op, std::move(colour), ids, live);
}

void Document::paint_samples(Painting& p, std::span<const paint::StrokeSample> samples) {
    if (samples.empty())
        return;
    // As paint::paint_stroke does, a sample at a time: the dabs are those of the whole stroke.
    if (!p.started) {
        p.surface.begin_stroke(samples.front().x, samples.front().y);
        p.started = true;
    }
    // The dabs of all of them at once: the surface spreads a batch's rows over its threads.
    p.dabs.clear();
    for (const paint::StrokeSample& s : samples)
        p.dabber.add(s, p.surface, p.dabs);
    p.surface.draw_dabs(p.dabs);
}

void Document::finish_painting(Painting& p, Entry& entry) {
    if (p.started)
        p.surface.end_stroke();
    // Keep the scratch alpha zero between operations: only a stroke writes it (a fill without
    // the accumulation lock leaves it alone).
    if (!p.accumulate && p.started)
        for (int index : p.recorder.touched_tiles()) {
            const Rect t = p.recorder.tile_rect(index);
            for (int y = t.y0; y < t.y1; ++y)
                std::fill_n(m_scratch.row(y).data() + t.x0, t.width(), 0.0f);
        }
    entry.tiles = p.recorder.take();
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
        .input = *m_input,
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
    if (m_pending)
        commit();
    discard_redo();
    Entry entry;
    entry.op = op;
    entry.serial = next_serial();
    run(op, entry);
    push_entry(std::move(entry));
}

void Document::discard_redo() {
    // The redo steps go; their tile buffers are kept (up to a bound) for the next operations,
    // which then neither allocate nor fault in fresh pages.
    for (std::size_t i = m_cursor; i < m_entries.size(); ++i) {
        m_history_bytes -= i >= m_floor ? m_entries[i].bytes : 0;
        recycle(m_entries[i].tiles);
    }
    m_entries.erase(m_entries.begin() + std::ptrdiff_t(m_cursor), m_entries.end());
}

void Document::recycle(TileSnapshot& tiles) {
    constexpr std::size_t kPoolBytes = std::size_t(256) << 20;
    const std::size_t pool_cap = std::min(kPoolBytes, m_settings.memory_budget);
    for (std::vector<std::byte>& d : tiles.data)
        if (m_tile_pool_bytes + d.capacity() <= pool_cap) {
            m_tile_pool_bytes += d.capacity();
            m_tile_pool.push_back(std::move(d));
        }
    tiles = {};
}

void Document::push_entry(Entry entry) {
    m_entries.push_back(std::move(entry));
    m_history_bytes += m_entries.back().bytes;
    ++m_cursor;
    drop_to_budget();
}

std::vector<Rect> Document::written_rects(const Entry& entry) const {
    const int w = m_canvas.width(), h = m_canvas.height();
    if (entry.model_other)
        return {Rect::of_size(w, h)};
    const auto& ids = entry.tiles.plane_ids;
    if (std::find(ids.begin(), ids.end(), int(DocumentPlane::Canvas)) == ids.end())
        return {};
    const int tiles_x = (w + kTileSize - 1) / kTileSize;
    std::vector<Rect> rects;
    rects.reserve(entry.tiles.tiles.size());
    for (int index : entry.tiles.tiles) {
        const int tx = index % tiles_x, ty = index / tiles_x;
        rects.push_back(
            Rect{tx * kTileSize, ty * kTileSize, (tx + 1) * kTileSize, (ty + 1) * kTileSize}
                .intersected(Rect::of_size(w, h)));
    }
    return rects;
}

Document::Pending::Pending() = default;
Document::Pending::~Pending() = default;

std::vector<Rect> Document::begin(const Operation& op) {
    if (m_pending)
        commit();
    auto pending = std::make_unique<Pending>();
    pending->entry.op = op;
    pending->entry.serial = next_serial();
    std::vector<Rect> written;
    if (op.kind == OperationKind::Stroke) {
        pending->live = start_painting(pending->entry.op, true);
        paint_samples(*pending->live, op.samples);
        written = pending->live->marks.take();
    } else if (op.kind == OperationKind::DepthStroke) {
        // Written a piece at a time; the geometry is derived again once, when it is committed.
        pending->live_model = start_model(pending->entry.op);
        const Rect r = write_model(*pending->live_model, pending->entry.op, op.samples);
        if (!r.empty())
            written.push_back(r);
    } else {
        run(pending->entry.op, pending->entry);
        written = written_rects(pending->entry);
    }
    m_pending = std::move(pending);
    return written;
}

std::vector<Rect> Document::extend_stroke(std::span<const paint::StrokeSample> samples) {
    if (!m_pending || (!m_pending->live && !m_pending->live_model))
        throw ParameterError("no stroke is under way to extend");
    std::vector<paint::StrokeSample>& all = m_pending->entry.op.samples;
    if (m_pending->live_model) {
        if (samples.empty())
            return {};
        // The new segments start at the last sample painted.
        std::vector<paint::StrokeSample> piece{all.back()};
        piece.insert(piece.end(), samples.begin(), samples.end());
        const Rect r = write_model(*m_pending->live_model, m_pending->entry.op, piece);
        all.insert(all.end(), samples.begin(), samples.end());
        return r.empty() ? std::vector<Rect>{} : std::vector<Rect>{r};
    }
    Painting& p = *m_pending->live;
    all.insert(all.end(), samples.begin(), samples.end());
    paint_samples(p, samples);
    return p.marks.take();
}

void Document::commit() {
    if (!m_pending)
        return;
    const std::unique_ptr<Pending> pending = std::move(m_pending);
    if (pending->live) {
        finish_painting(*pending->live, pending->entry);
        pending->live.reset();
    }
    if (pending->live_model) {
        finish_model(*pending->live_model, pending->entry, true);
        pending->live_model.reset();
    }
    discard_redo();
    push_entry(std::move(pending->entry));
}

std::vector<Rect> Document::cancel() {
    if (!m_pending)
        return {};
    const std::unique_ptr<Pending> pending = std::move(m_pending);
    Entry& entry = pending->entry;
    if (pending->live) {
        finish_painting(*pending->live, entry); // zeroes the scratch alpha it wrote
        pending->live.reset();
    }
    if (pending->live_model) { // its geometry was never derived: there is nothing to undo there
        finish_model(*pending->live_model, entry, false);
        pending->live_model.reset();
    }
    std::vector<Rect> written = written_rects(entry);
    swap_entry(entry); // as undo does: every byte as it was
    recycle(entry.tiles);
    return written;
}

const Operation* Document::pending() const noexcept {
    return m_pending ? &m_pending->entry.op : nullptr;
}

void Document::drop_to_budget() {
    while (m_history_bytes > m_settings.memory_budget && m_floor < m_cursor) {
        Entry& e = m_entries[m_floor];
        m_history_bytes -= e.bytes;
        e.tiles = {};
        e.checkpoint_other = nullptr;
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
            entry.checkpoint_other = nullptr;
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
    commit();
    if (!can_undo())
        return false;
    --m_cursor;
    swap_entry(m_entries[m_cursor]);
    return true;
}

bool Document::redo() {
    commit();
    if (!can_redo())
        return false;
    swap_entry(m_entries[m_cursor]);
    ++m_cursor;
    return true;
}

std::vector<std::uint64_t> Document::step_serials() const {
    std::vector<std::uint64_t> serials;
    serials.reserve(m_entries.size());
    for (const Entry& e : m_entries)
        serials.push_back(e.serial);
    return serials;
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
    return it == m_checkpoints.end() ? nullptr : it->second.get();
}

std::shared_ptr<const Plane<Rgba>> Document::shared_checkpoint(const std::string& name) const {
    auto it = m_checkpoints.find(name);
    return it == m_checkpoints.end() ? nullptr : it->second;
}

} // namespace capriccio
