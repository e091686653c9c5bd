#include "capriccio/document/tile_snapshot.h"

#include "capriccio/core/parallel_for.h"

#include <algorithm>
#include <cassert>
#include <cstring>

namespace capriccio {
namespace {

/// Fewer tiles than this per thread are swapped on one: starting a thread costs about as much
/// as swapping a few dozen tiles.
constexpr int kMinTilesPerThread = 32;

} // namespace

void copy_tile(std::span<const PlaneBytes> planes, const Rect& rect, std::byte* buffer,
               bool swap) noexcept {
    for (const PlaneBytes& p : planes) {
        const std::size_t row_bytes = std::size_t(rect.width()) * p.pixel_bytes;
        for (int y = rect.y0; y < rect.y1; ++y) {
            std::byte* px =
                p.data +
                (std::size_t(y) * std::size_t(p.width) + std::size_t(rect.x0)) * p.pixel_bytes;
            if (swap)
                std::swap_ranges(px, px + row_bytes, buffer);
            else
                std::memcpy(buffer, px, row_bytes);
            buffer += row_bytes;
        }
    }
}

std::size_t TileSnapshot::bytes() const noexcept {
    std::size_t sum = tiles.size() * sizeof(int);
    for (const auto& d : data)
        sum += d.size();
    return sum;
}

void TileSnapshot::swap_with(std::span<const PlaneBytes> planes) noexcept {
    if (planes.empty())
        return;
    const int w = planes.front().width, h = planes.front().height;
    const int tiles_x = (w + kTileSize - 1) / kTileSize;
    // The tiles are disjoint, so bands of them swap on threads of their own: an undo is a
    // memory-bound copy both ways, which one core does not carry at full speed here.
    parallel_for(
        0, int(tiles.size()),
        [&](int i0, int i1) {
            for (std::size_t i = std::size_t(i0); i < std::size_t(i1); ++i) {
                const int tx = tiles[i] % tiles_x, ty = tiles[i] / tiles_x;
                const Rect r =
                    Rect{tx * kTileSize, ty * kTileSize, (tx + 1) * kTileSize, (ty + 1) * kTileSize}
                        .intersected({0, 0, w, h});
                copy_tile(planes, r, data[i].data(), true);
            }
        },
        0, kMinTilesPerThread);
}

TileRecorder::TileRecorder(std::vector<PlaneBytes> planes, std::vector<int> plane_ids,
                           BufferPool* pool)
    : m_planes(std::move(planes)), m_plane_ids(std::move(plane_ids)), m_pool(pool) {
    assert(!m_planes.empty() && m_planes.size() == m_plane_ids.size());
    m_width = m_planes.front().width;
    m_height = m_planes.front().height;
    m_tiles_x = (m_width + kTileSize - 1) / kTileSize;
    m_tiles_y = (m_height + kTileSize - 1) / kTileSize;
    m_saved.resize(std::size_t(m_tiles_x) * std::size_t(m_tiles_y));
}

Rect TileRecorder::tile_rect(int index) const noexcept {
    const int tx = index % m_tiles_x, ty = index / m_tiles_x;
    return Rect{tx * kTileSize, ty * kTileSize, (tx + 1) * kTileSize, (ty + 1) * kTileSize}
        .intersected({0, 0, m_width, m_height});
}

void TileRecorder::before_write(const Rect& rect) {
    const Rect r = rect.intersected({0, 0, m_width, m_height});
    if (r.empty())
        return;
    std::size_t pixel_bytes = 0;
    for (const PlaneBytes& p : m_planes)
        pixel_bytes += p.pixel_bytes;
    for (int ty = r.y0 / kTileSize; ty <= (r.y1 - 1) / kTileSize; ++ty)
        for (int tx = r.x0 / kTileSize; tx <= (r.x1 - 1) / kTileSize; ++tx) {
            const int index = ty * m_tiles_x + tx;
            auto& saved = m_saved[std::size_t(index)];
            if (!saved.empty())
                continue;
            const Rect t = tile_rect(index);
            if (m_pool) {
                const std::lock_guard<std::mutex> guard(m_pool_mutex);
                if (!m_pool->empty()) {
                    saved = std::move(m_pool->back());
                    m_pool->pop_back();
                }
            }
            saved.resize(std::size_t(t.width()) * std::size_t(t.height()) * pixel_bytes);
            copy_tile(m_planes, t, saved.data(), false);
        }
}

std::vector<int> TileRecorder::touched_tiles() const {
    std::vector<int> out;
    for (std::size_t i = 0; i < m_saved.size(); ++i)
        if (!m_saved[i].empty())
            out.push_back(int(i));
    return out;
}

TileSnapshot TileRecorder::take() {
    TileSnapshot s;
    s.plane_ids = m_plane_ids;
    for (std::size_t i = 0; i < m_saved.size(); ++i)
        if (!m_saved[i].empty()) {
            s.tiles.push_back(int(i));
            s.data.push_back(std::move(m_saved[i]));
            m_saved[i] = {};
        }
    return s;
}

} // namespace capriccio
