#pragma once
/// A float RGBA OpenGL texture that mirrors an image, updated tile by tile.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "capriccio/core/colour.h"
#include "capriccio/core/plane.h"
#include "capriccio/core/rect.h"
#include "gl.h"

namespace capriccio::app {

/// Owns a GL_RGBA32F texture of an image's size. Changed rectangles are marked dirty; `upload`
/// then sends only the dirty 64 × 64 tiles (runs of them per tile row, one glTexSubImage2D per
/// run, straight from the image's memory), so a stroke does not re-upload the whole image.
/// Needs a current GL context for its whole life. Move-only.
class CanvasTexture {
public:
    static constexpr int kTileSize = 64;

    CanvasTexture() = default;
    ~CanvasTexture();
    CanvasTexture(CanvasTexture&&) noexcept;
    CanvasTexture& operator=(CanvasTexture&&) noexcept;
    CanvasTexture(const CanvasTexture&) = delete;
    CanvasTexture& operator=(const CanvasTexture&) = delete;

    /// (Re)allocates for a `width × height` image and marks everything dirty. Throws Error when
    /// the image exceeds GL_MAX_TEXTURE_SIZE.
    void allocate(int width, int height);
    void mark_dirty(const Rect& rect) noexcept;
    void mark_all_dirty() noexcept;
    bool dirty() const noexcept { return m_any_dirty; }
    /// Uploads the dirty tiles of `image` (of the allocated size) and clears them.
    void upload(const Plane<Rgba>& image);
    /// Regenerates the mipmaps when tiles changed since the last call (for zoomed-out views).
    void update_mipmaps();

    GLuint id() const noexcept { return m_texture; }
    int width() const noexcept { return m_width; }
    int height() const noexcept { return m_height; }
    /// Pixels and glTexSubImage2D calls sent so far, to check that uploads stay local.
    std::uint64_t uploaded_pixels() const noexcept { return m_uploaded_pixels; }
    std::uint64_t upload_calls() const noexcept { return m_upload_calls; }

private:
    void release() noexcept;

    GLuint m_texture = 0;
    int m_width = 0, m_height = 0, m_tiles_x = 0, m_tiles_y = 0;
    std::vector<std::uint8_t> m_dirty; ///< one flag per tile, row-major
    bool m_any_dirty = false;
    bool m_mipmaps_stale = true;
    std::uint64_t m_uploaded_pixels = 0, m_upload_calls = 0;
};

} // namespace capriccio::app
