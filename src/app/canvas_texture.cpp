#include "canvas_texture.h"

#include "capriccio/core/error.h"

#include <algorithm>
#include <string>
#include <utility>

namespace capriccio::app {

static_assert(sizeof(Rgba) == 4 * sizeof(float), "Rgba must be four packed floats for GL");

namespace {

/// Changed rectangles kept for the view beyond this are merged into their union.
constexpr std::size_t kMaxChanged = 256;

/// Sends rectangle `r` of `image` (rows of `image.width()` texels) to `level` of the bound
/// texture.
void send(const Plane<Rgba>& image, int level, Rect r) {
    glPixelStorei(GL_UNPACK_ROW_LENGTH, image.width());
    glPixelStorei(GL_UNPACK_SKIP_PIXELS, r.x0);
    glPixelStorei(GL_UNPACK_SKIP_ROWS, r.y0);
    glTexSubImage2D(GL_TEXTURE_2D, level, r.x0, r.y0, r.width(), r.height(), GL_RGBA, GL_FLOAT,
                    image.data());
}

/// Texels of `r` in `out` as the means of their 2 × 2 sources in `in` (twice out's size or one
/// more; a source beyond `in` repeats its last row or column, for levels of size 1).
void box_filter(const Plane<Rgba>& in, Plane<Rgba>& out, Rect r) {
    const int iw = in.width(), ih = in.height();
    for (int y = r.y0; y < r.y1; ++y) {
        const Rgba* a = in.row(std::min(2 * y, ih - 1)).data();
        const Rgba* b = in.row(std::min(2 * y + 1, ih - 1)).data();
        Rgba* o = out.row(y).data();
        for (int x = r.x0; x < r.x1; ++x) {
            const int x0 = std::min(2 * x, iw - 1), x1 = std::min(2 * x + 1, iw - 1);
            o[x] = {0.25f * (a[x0].r + a[x1].r + b[x0].r + b[x1].r),
                    0.25f * (a[x0].g + a[x1].g + b[x0].g + b[x1].g),
                    0.25f * (a[x0].b + a[x1].b + b[x0].b + b[x1].b),
                    0.25f * (a[x0].a + a[x1].a + b[x0].a + b[x1].a)};
        }
    }
}

} // namespace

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
        m_generation = other.m_generation;
        m_width = other.m_width;
        m_height = other.m_height;
        m_tiles_x = other.m_tiles_x;
        m_tiles_y = other.m_tiles_y;
        m_dirty = std::move(other.m_dirty);
        m_any_dirty = other.m_any_dirty;
        m_levels = std::move(other.m_levels);
        m_changed = std::move(other.m_changed);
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
    static std::uint64_t allocations = 0;
    m_generation = ++allocations;
    glBindTexture(GL_TEXTURE_2D, m_texture);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    // Every level is defined here, as GL's sizes halve (rounding down, at least 1).
    m_levels.clear();
    int level = 0;
    for (int w = width, h = height;; w = std::max(1, w / 2), h = std::max(1, h / 2), ++level) {
        glTexImage2D(GL_TEXTURE_2D, level, GL_RGBA32F, w, h, 0, GL_RGBA, GL_FLOAT, nullptr);
        if (level > 0)
            m_levels.emplace_back(w, h);
        if (w == 1 && h == 1)
            break;
    }
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, level);
    m_width = width;
    m_height = height;
    m_tiles_x = (width + kTileSize - 1) / kTileSize;
    m_tiles_y = (height + kTileSize - 1) / kTileSize;
    m_dirty.assign(std::size_t(m_tiles_x) * std::size_t(m_tiles_y), 0);
    m_changed.clear();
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
            const Rect r{tx * kTileSize, ty * kTileSize, std::min(end * kTileSize, m_width),
                         std::min((ty + 1) * kTileSize, m_height)};
            send(image, 0, r);
            update_mipmaps(image, r);
            m_uploaded_pixels += std::uint64_t(r.width()) * std::uint64_t(r.height());
            ++m_upload_calls;
            if (m_changed.size() < kMaxChanged) {
                m_changed.push_back(r);
            } else {
                Rect all = r;
                for (const Rect& c : m_changed)
                    all = all.united(c);
                m_changed.assign(1, all);
            }
            tx = end;
        }
    }
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    glPixelStorei(GL_UNPACK_SKIP_PIXELS, 0);
    glPixelStorei(GL_UNPACK_SKIP_ROWS, 0);
    m_any_dirty = false;
}

void CanvasTexture::update_mipmaps(const Plane<Rgba>& image, Rect r) {
    const Plane<Rgba>* below = &image;
    for (Plane<Rgba>& level : m_levels) {
        // The texels whose sources meet r: halved outwards.
        r = Rect{r.x0 / 2, r.y0 / 2, (r.x1 + 1) / 2, (r.y1 + 1) / 2}.intersected(
            Rect::of_size(level.width(), level.height()));
        if (r.empty())
            return;
        box_filter(*below, level, r);
        send(level, int(&level - m_levels.data()) + 1, r);
        below = &level;
    }
}

std::vector<Rect> CanvasTexture::take_changed() {
    return std::exchange(m_changed, {});
}

} // namespace capriccio::app
