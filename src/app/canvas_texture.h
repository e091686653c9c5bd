#pragma once
/// A float RGBA OpenGL texture that mirrors an image, with its mipmaps, updated tile by tile.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "capriccio/core/colour.h"
#include "capriccio/core/plane.h"
#include "capriccio/core/rect.h"
#include "gl.h"

namespace capriccio::app {

/// Owns a GL_RGBA32F texture of an image's size and its mipmap chain. Changed rectangles are
/// marked dirty; `upload` then sends only the dirty 64 × 64 tiles (runs of them per tile row, one
/// glTexSubImage2D per run, straight from the image's memory) and the mipmap texels above them,
/// box-filtered here from CPU copies of the levels: glGenerateMipmap would filter the whole
/// image again for each dab (with software OpenGL, longer than a frame at 3840 × 2160).
/// What each upload changed is kept for the canvas view, which redraws only there.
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
    /// Uploads the dirty tiles of `image` (of the allocated size) and the mipmap texels they
    /// change, and clears them.
    void upload(const Plane<Rgba>& image);
    /// The image rectangles uploaded since the last call (each a run of tiles), and clears them.
    std::vector<Rect> take_changed();

    GLuint id() const noexcept { return m_texture; }
    /// Changes with each allocation: a view of the texture made before is stale.
    std::uint64_t generation() const noexcept { return m_generation; }
    int width() const noexcept { return m_width; }
    int height() const noexcept { return m_height; }
    /// Pixels (of level 0) and glTexSubImage2D calls (of level 0) sent so far, to check that
    /// uploads stay local.
    std::uint64_t uploaded_pixels() const noexcept { return m_uploaded_pixels; }
    std::uint64_t upload_calls() const noexcept { return m_upload_calls; }

private:
    void release() noexcept;
    /// Box-filters the texels of levels 1 … above level-0 rectangle `r` and uploads them.
    void update_mipmaps(const Plane<Rgba>& image, Rect r);

    GLuint m_texture = 0;
    std::uint64_t m_generation = 0;
    int m_width = 0, m_height = 0, m_tiles_x = 0, m_tiles_y = 0;
    std::vector<std::uint8_t> m_dirty; ///< one flag per tile, row-major
    bool m_any_dirty = false;
    std::vector<Plane<Rgba>> m_levels; ///< mipmap levels 1, 2, … (level 0 is the image)
    std::vector<Rect> m_changed;
    std::uint64_t m_uploaded_pixels = 0, m_upload_calls = 0;
};

} // namespace capriccio::app
