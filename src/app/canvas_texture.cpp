#include "canvas_texture.h"

#include "capriccio/core/error.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace capriccio::app {

static_assert(sizeof(Rgba) == 4 * sizeof(float), "Rgba must be four packed floats for GL");

CanvasTexture::~CanvasTexture() {
    release();
}

CanvasTexture::CanvasTexture(CanvasTexture&& other) noexcept {
    *this = std::move(other);
}

CanvasTexture& CanvasTexture::operator=(CanvasTexture&& other) noexcept {
    if (this != &other) {
        release();
        m_texture = std::exchange(other.m_texture, 0);
        m_width = other.m_width;
        m_height = other.m_height;
        m_tiles_x = other.m_tiles_x;
        m_tiles_y = other.m_tiles_y;
        m_dirty = std::move(other.m_dirty);
        m_any_dirty = other.m_any_dirty;
        m_mipmaps_stale = other.m_mipmaps_stale;
        m_uploaded_pixels = other.m_uploaded_pixels;
        m_upload_calls = other.m_upload_calls;
    }
    return *this;
}

void CanvasTexture::release() noexcept {
    if (m_texture)
        glDeleteTextures(1, &m_texture);
    m_texture = 0;
}

void CanvasTexture::allocate(int width, int height) {
    GLint max_size = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
    if (width > max_size || height > max_size)
        throw Error("the image (" + std::to_string(width) + "x" + std::to_string(height) +
                    ") is larger than this OpenGL's largest texture (" + std::to_string(max_size) +
                    ")");
    if (!m_texture)
        glGenTextures(1, &m_texture);
    glBindTexture(GL_TEXTURE_2D, m_texture);
    const int levels = 1 + int(std::log2(std::max(width, height)));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, levels - 1);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, nullptr);
    m_width = width;
    m_height = height;
    m_tiles_x = (width + kTileSize - 1) / kTileSize;
    m_tiles_y = (height + kTileSize - 1) / kTileSize;
    m_dirty.assign(std::size_t(m_tiles_x) * std::size_t(m_tiles_y), 0);
    mark_all_dirty();
}

void CanvasTexture::mark_dirty(const Rect& rect) noexcept {
    const Rect r = rect.intersected(Rect::of_size(m_width, m_height));
    if (r.empty())
        return;
    for (int ty = r.y0 / kTileSize; ty <= (r.y1 - 1) / kTileSize; ++ty)
        for (int tx = r.x0 / kTileSize; tx <= (r.x1 - 1) / kTileSize; ++tx)
            m_dirty[std::size_t(ty) * std::size_t(m_tiles_x) + std::size_t(tx)] = 1;
    m_any_dirty = true;
}

void CanvasTexture::mark_all_dirty() noexcept {
    mark_dirty(Rect::of_size(m_width, m_height));
}

void CanvasTexture::upload(const Plane<Rgba>& image) {
    if (!m_any_dirty || image.width() != m_width || image.height() != m_height)
        return;
    glBindTexture(GL_TEXTURE_2D, m_texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, m_width);
    for (int ty = 0; ty < m_tiles_y; ++ty) {
        std::uint8_t* row = m_dirty.data() + std::size_t(ty) * std::size_t(m_tiles_x);
        for (int tx = 0; tx < m_tiles_x;) {
            if (!row[tx]) {
                ++tx;
                continue;
            }
            int end = tx;
            while (end < m_tiles_x && row[end])
                row[end++] = 0;
            const int x0 = tx * kTileSize, x1 = std::min(end * kTileSize, m_width);
            const int y0 = ty * kTileSize, y1 = std::min(y0 + kTileSize, m_height);
            glPixelStorei(GL_UNPACK_SKIP_PIXELS, x0);
            glPixelStorei(GL_UNPACK_SKIP_ROWS, y0);
            glTexSubImage2D(GL_TEXTURE_2D, 0, x0, y0, x1 - x0, y1 - y0, GL_RGBA, GL_FLOAT,
                            image.data());
            m_uploaded_pixels += std::uint64_t(x1 - x0) * std::uint64_t(y1 - y0);
            ++m_upload_calls;
            tx = end;
        }
    }
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    glPixelStorei(GL_UNPACK_SKIP_PIXELS, 0);
    glPixelStorei(GL_UNPACK_SKIP_ROWS, 0);
    m_any_dirty = false;
    m_mipmaps_stale = true;
}

void CanvasTexture::update_mipmaps() {
    if (!m_mipmaps_stale || !m_texture)
        return;
    glBindTexture(GL_TEXTURE_2D, m_texture);
    glGenerateMipmap(GL_TEXTURE_2D);
    m_mipmaps_stale = false;
}

} // namespace capriccio::app
