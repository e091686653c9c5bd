#pragma once
/// A document: the input EPix, the painted canvas, and the history that made it.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "capriccio/core/epix.h"
#include "capriccio/core/rect.h"
#include "capriccio/document/operation.h"
#include "capriccio/document/tile_snapshot.h"
#include "capriccio/paint/lock.h"

namespace capriccio {

struct Geometry;

struct DocumentSettings {
    /// Most bytes the undo history keeps; the oldest steps are dropped beyond it.
    std::size_t memory_budget = std::size_t(1) << 30;
    /// Threads for painting: the dabs of strokes, fills and their colour sources (≤ 0: every
    /// core). The result does not depend on it.
    int threads = 1;
};

/// The planes a TileSnapshot may hold, by id.
enum class DocumentPlane : int {
    Canvas = 0,
    Depth = 1,
    Material = 2,
    Accumulation = 3,
    Normal = 4
};

/// Holds the input EPix and the scene-linear premultiplied RGBA canvas (initially the input
/// colour), the current depth and material (initially the input's), the accumulation buffer and
/// the named checkpoints. Every change is an Operation applied deterministically; undo keeps the
/// before-images of the 64 × 64 tiles each operation touched. Not thread-safe.
class Document {
public:
    explicit Document(EPix input, DocumentSettings settings = {});
    /// Shares `input` (never changed by the document), as a save's snapshot and replay do.
    explicit Document(std::shared_ptr<const EPix> input, DocumentSettings settings = {});
    ~Document();
    Document(Document&&) noexcept;
    Document& operator=(Document&&) noexcept;

    const EPix& input() const noexcept { return *m_input; }
    const std::shared_ptr<const EPix>& shared_input() const noexcept { return m_input; }
    const Plane<Rgba>& canvas() const noexcept { return m_canvas; }
    const Plane<float>& depth() const noexcept { return m_depth; }
    const Plane<std::uint32_t>& material() const noexcept { return m_material; }
    /// The material names: the input's, then those cut-outs and the z-buffer brush added.
    const IdTable& materials() const noexcept { return m_materials; }
    /// The current normals, when the input has a normal pass (modelling changes them).
    const std::optional<Plane<glm::vec3>>& normal() const noexcept { return m_normal; }
    /// The model as it now is: the input with the current depth, material (and table) and
    /// normals; `with_canvas` puts the canvas in as its colour.
    EPix model_epix(bool with_canvas = false) const;
    /// What each pixel has received under the accumulation lock, [0, 1].
    const Plane<float>& accumulation() const noexcept { return m_accumulation; }
    const DocumentSettings& settings() const noexcept { return m_settings; }

    /// Plane and orientation ids for the locks (from the geometry module; 0 = none). They must
    /// have the image's size; empty removes them.
    void set_plane_ids(std::optional<Plane<std::uint32_t>> ids);
    void set_orientation_ids(std::optional<Plane<std::uint32_t>> ids);
    /// The derived geometry the effects read (normals, planes, edges); null removes it. Its size
    /// must be the image's. See attach_geometry, which sets the ids with it. Modelling operations
    /// (PlaceCutout, DepthStroke) derive it again where they changed the depth, and set the ids
    /// from it; undo restores the one before.
    void set_geometry(std::shared_ptr<const Geometry> geometry);
    const Geometry* geometry() const noexcept { return m_geometry.get(); }
    /// The lock sources over the document's current planes.
    paint::LockSources lock_sources() const noexcept;

    /// Applies `op`, records it, and drops the redo steps. Throws ParameterError (leaving the
    /// document unchanged) for a missing checkpoint or a lock that lacks its source. A pending
    /// operation is committed first.
    void apply(const Operation& op);

    /// A pending operation is on the canvas but not yet in the history: the app shows a stroke
    /// as its samples arrive, and a fill that may still be cancelled. `begin` paints `op` (a
    /// stroke: the samples it has so far) and keeps the before-images of the tiles it writes;
    /// `extend_stroke` paints the dabs that more samples add to a pending stroke, and only those
    /// (the spacing runs on from the last dab), or writes the pixels near the new segments of a
    /// pending z-buffer stroke (DepthStroke, whose geometry is derived again only at commit);
    /// `commit` records the operation as one step with
    /// every sample, byte for byte what apply would have made of it, and drops the redo steps;
    /// `cancel` restores every byte and leaves the undo and redo lists as they were. They return
    /// the canvas rectangles they wrote, one per 64 × 64 tile (a z-buffer stroke's: the rectangle
    /// each piece wrote; the whole image for other modelling operations and for cancelling one).
    /// `begin` throws as apply does, leaving nothing pending; it commits an earlier pending
    /// operation first. The document must stay where it is while one is pending.
    std::vector<Rect> begin(const Operation& op);
    /// Throws ParameterError when no stroke is pending.
    std::vector<Rect> extend_stroke(std::span<const paint::StrokeSample> samples);
    void commit();
    std::vector<Rect> cancel();
    /// The pending operation, or null.
    const Operation* pending() const noexcept;

    bool can_undo() const noexcept { return m_cursor > m_floor || m_pending; }
    bool can_redo() const noexcept { return !m_pending && m_cursor < m_entries.size(); }
    /// Undoes the last operation; false when there is none (or it was dropped by the budget). A
    /// pending operation is committed first (and so is the one undone).
    bool undo();
    /// Redoes the last undone operation; false when there is none. A pending operation is
    /// committed first (so there is none).
    bool redo();

    /// The operations that made the canvas from the input, in order (dropped undo data does not
    /// drop them; a pending operation is not among them).
    std::vector<Operation> operations() const;
    /// The undone operations redo() would apply again, the next one first.
    std::vector<Operation> undone_operations() const;
    /// The history's steps by number: the applied ones, then the undone ones in redo order. A
    /// step keeps its number when undone and redone; no two steps of any documents in the
    /// process share one, so comparing numbers tells whether two histories hold the same steps
    /// without comparing their operations (autosave does this after every change).
    std::vector<std::uint64_t> step_serials() const;
    /// The operation of step `i` of step_serials(). Throws std::out_of_range.
    const Operation& step_operation(std::size_t i) const { return m_entries.at(i).op; }
    /// How many of step_serials() are applied.
    std::size_t applied_steps() const noexcept { return m_cursor; }
    /// A new document with the same input, ids and settings, replaying operations().
    Document replayed() const;
    /// The named checkpoint's canvas, or null.
    const Plane<Rgba>* checkpoint(const std::string& name) const;
    /// The same, shared: a checkpoint's canvas never changes once taken.
    std::shared_ptr<const Plane<Rgba>> shared_checkpoint(const std::string& name) const;
    /// The checkpoints' names, sorted.
    std::vector<std::string> checkpoint_names() const;
    /// Bytes the undo history holds (tiles and replaced checkpoints).
    std::size_t history_bytes() const noexcept { return m_history_bytes; }

private:
    struct Entry {
        Operation op;
        std::uint64_t serial = 0; ///< unique among the entries ever applied
        TileSnapshot tiles;
        bool checkpoint_existed = false;
        /// The checkpoint's other version, for undo and redo.
        std::shared_ptr<const Plane<Rgba>> checkpoint_other;
        /// Modelling operations: the material table and geometry of the other side of the step.
        std::optional<std::pair<IdTable, std::shared_ptr<const Geometry>>> model_other;
        std::size_t bytes = 0;
    };
    struct Painting;      ///< a stroke or fill under way: its colour, surface and undo tiles
    struct ModelPainting; ///< a modelling operation under way (model_painting.h)
    struct Pending {
        Pending();
        ~Pending();
        Entry entry;
        std::unique_ptr<Painting> live; ///< a stroke still growing; null once the entry is whole
        std::unique_ptr<ModelPainting> live_model; ///< a z-buffer stroke still growing
    };
    void run(const Operation& op, Entry& entry);
    std::unique_ptr<paint::ColourSource> colour_of(const Operation& op);
    std::unique_ptr<Painting> start_painting(const Operation& op, bool live);
    void paint_samples(Painting& painting, std::span<const paint::StrokeSample> samples);
    void finish_painting(Painting& painting, Entry& entry);
    void discard_redo();
    void push_entry(Entry entry);
    void recycle(TileSnapshot& tiles);
    std::vector<Rect> written_rects(const Entry& entry) const;
    // Modelling operations (document_model.cpp): checked and resolved (throwing before anything
    // is written), written whole or a piece of a z-buffer stroke at a time, then finished into
    // the entry, with the geometry derived again where they wrote (unless cancelled).
    void run_model(const Operation& op, Entry& entry);
    std::unique_ptr<ModelPainting> start_model(const Operation& op);
    Rect write_model(ModelPainting& painting, const Operation& op,
                     std::span<const paint::StrokeSample> samples);
    void finish_model(ModelPainting& painting, Entry& entry, bool derive_geometry);
    model::ModelTarget model_target(paint::WriteObserver* observer);
    void adopt_geometry(std::shared_ptr<const Geometry> geometry);
    void swap_entry(Entry& entry);
    std::vector<PlaneBytes> planes_of(const std::vector<int>& ids);
    void drop_to_budget();
    std::shared_ptr<const paint::ColourSource> effect_source(const Operation& op);

    std::shared_ptr<const EPix> m_input; ///< never null
    DocumentSettings m_settings;
    Plane<Rgba> m_canvas;
    Plane<float> m_depth;
    Plane<std::uint32_t> m_material;
    Plane<float> m_accumulation;
    Plane<float> m_scratch; ///< stroke alpha of strokes without the accumulation lock; zero
    IdTable m_materials;
    std::optional<Plane<glm::vec3>> m_normal;
    std::optional<Plane<std::uint32_t>> m_plane_ids, m_orientation_ids;
    std::shared_ptr<const Geometry> m_geometry;
    /// The last effect made, for the state of the document it was made on: a stroke undone and
    /// applied again on the same state must not remake a blur or a light each time.
    struct EffectCache {
        std::uint64_t state = ~std::uint64_t(0); ///< serial of the entry below the operation
        ColourSpec colour;
        std::uint64_t seed = 0;
        std::shared_ptr<const paint::ColourSource> source;
    } m_effect_cache;
    std::shared_ptr<const Geometry> m_input_geometry; ///< as set_geometry gave it, for replay
    std::map<std::string, std::shared_ptr<const Plane<Rgba>>> m_checkpoints;
    std::deque<Entry> m_entries;
    std::unique_ptr<Pending> m_pending;
    std::size_t m_cursor = 0; ///< entries [0, m_cursor) are applied
    std::size_t m_floor = 0;  ///< entries below this have no undo data left
    std::size_t m_history_bytes = 0;
    /// Tile buffers of discarded redo steps, reused by the next operations (not history).
    TileRecorder::BufferPool m_tile_pool;
    std::size_t m_tile_pool_bytes = 0;
};

} // namespace capriccio
