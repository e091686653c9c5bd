#pragma once
/// Before-images of the 64 × 64 tiles an operation touched, over any set of planes, so that one
/// mechanism undoes canvas, depth, material and whatever plane comes later.
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <span>
#include <vector>

#include "capriccio/core/plane.h"
#include "capriccio/paint/surface.h"

namespace capriccio {

/// The side of an undo tile, in pixels.
inline constexpr int kTileSize = 64;

/// A plane seen as bytes: pixel (x, y) is at data + (y·width + x)·pixel_bytes.
struct PlaneBytes {
    std::byte* data = nullptr;
    int width = 0, height = 0;
    std::size_t pixel_bytes = 0;
};

/// The bytes of `plane` (which must outlive the view).
template <class T>
PlaneBytes plane_bytes(Plane<T>& plane) noexcept {
    return {reinterpret_cast<std::byte*>(plane.data()), plane.width(), plane.height(), sizeof(T)};
}

/// Saved tiles of some planes. Undo and redo are both `swap_with`: afterwards the planes hold
/// what the snapshot held and the snapshot holds what the planes held.
struct TileSnapshot {
    std::vector<int> plane_ids; ///< which planes, in the order their bytes are stored per tile
    std::vector<int> tiles;     ///< tile indices (ty · tiles_x + tx), ascending
    std::vector<std::vector<std::byte>> data; ///< one buffer per tile, all planes back to back
    /// Bytes held.
    std::size_t bytes() const noexcept;
    /// Exchanges the saved tiles with `planes` (given in `plane_ids` order).
    void swap_with(std::span<const PlaneBytes> planes) noexcept;
};

/// Records the before-image of each tile the first time a write touches it. `before_write` may
/// be called concurrently for rectangles that share no tile (as fills do).
class TileRecorder final : public paint::WriteObserver {
public:
    /// Spare tile buffers a recorder may reuse instead of allocating (and faulting in) new ones.
    using BufferPool = std::vector<std::vector<std::byte>>;
    /// `planes` all have the same size; `plane_ids` names them for the snapshot. `pool`, when
    /// given, must outlive the recorder; buffers are taken from its back.
    TileRecorder(std::vector<PlaneBytes> planes, std::vector<int> plane_ids,
                 BufferPool* pool = nullptr);
    void before_write(const Rect& rect) override;
    /// Tiles recorded so far, ascending.
    std::vector<int> touched_tiles() const;
    /// The rectangle of tile `index`, clipped to the planes.
    Rect tile_rect(int index) const noexcept;
    /// Moves the recorded tiles out; the recorder starts afresh.
    TileSnapshot take();

private:
    std::vector<PlaneBytes> m_planes;
    std::vector<int> m_plane_ids;
    int m_width = 0, m_height = 0, m_tiles_x = 0, m_tiles_y = 0;
    std::vector<std::vector<std::byte>> m_saved; ///< per tile; empty until recorded
    BufferPool* m_pool = nullptr;
    std::mutex m_pool_mutex; ///< fills record tiles from several threads
};

/// Copies (or, with `swap`, exchanges) the bytes of tile rectangle `rect` of every plane with
/// `buffer`, planes back to back, rows top-down.
void copy_tile(std::span<const PlaneBytes> planes, const Rect& rect, std::byte* buffer,
               bool swap) noexcept;

} // namespace capriccio
