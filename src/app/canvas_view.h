#pragma once
/// Draws a CanvasTexture into the canvas viewport through the display shader.
#include <cstdint>

#include <glm/vec2.hpp>

#include "canvas_texture.h"
#include "gl.h"
#include "shader_program.h"
#include "view_transform.h"

namespace capriccio::app {

/// The canvas renderer: clears the viewport to the desk colour and draws the image's quad. The
/// result is kept in a view cache (an offscreen framebuffer of the window's size) and only the
/// screen area of what the texture changed is drawn again while the view stays; each frame then
/// copies the cache to the window. With software OpenGL, filtering the whole view from the
/// mipmaps each frame took longer than a frame. Needs a current GL context for its whole life.
class CanvasView {
public:
    /// Compiles the embedded canvas shaders; throws Error when they do not build.
    CanvasView();
    ~CanvasView();
    CanvasView(const CanvasView&) = delete;
    CanvasView& operator=(const CanvasView&) = delete;

    /// Draws `texture` where `view` puts it, taking the rectangles it changed. `window` is the
    /// window size in screen units and `framebuffer` its size in framebuffer pixels (they
    /// differ on high-DPI screens). `display_referred` skips the sRGB transfer (inspection
    /// pictures are already sRGB).
    void draw(CanvasTexture& texture, const ViewTransform& view, glm::dvec2 window,
              glm::ivec2 framebuffer, bool display_referred);
    /// Draws everything again on the next call (after the GL state was lost, or in tests).
    void invalidate() noexcept { m_valid = false; }
    /// Framebuffer pixels drawn from the texture so far (the cache's redraws), to check that
    /// painting redraws only near its dabs.
    std::uint64_t drawn_pixels() const noexcept { return m_drawn_pixels; }

    /// The desk colour around the image (sRGB, as glClearColor takes it).
    static constexpr float kDesk[3] = {0.20f, 0.20f, 0.21f};

private:
    /// What the cache shows; any change draws it all again.
    struct Key {
        GLuint texture = 0;
        std::uint64_t generation = 0;
        ScreenRect viewport, image;
        glm::dvec2 window{0.0};
        glm::ivec2 framebuffer{0};
        bool display_referred = false;
        bool operator==(const Key&) const = default;
    };
    /// A framebuffer-pixel rectangle, GL's way up (origin bottom-left).
    struct GlRect {
        GLint x = 0, y = 0;
        GLsizei width = 0, height = 0;
    };

    void resize_cache(glm::ivec2 framebuffer);
    /// Clears `area` to the desk and draws the texture's quad into it (the cache is bound).
    /// `scale`: framebuffer pixels per screen unit.
    void render(const CanvasTexture& texture, const ViewTransform& view, glm::dvec2 window,
                glm::dvec2 scale, GlRect area, bool display_referred);
    /// The cache area image rectangle `r` can change, within `viewport`.
    GlRect changed_area(const Rect& r, const ViewTransform& view, glm::dvec2 scale,
                        glm::ivec2 framebuffer, GlRect viewport) const;

    ShaderProgram m_program;
    GLuint m_vao = 0;
    GLint m_rect = -1, m_window = -1, m_image = -1, m_display_referred = -1, m_checker = -1;
    GLuint m_fbo = 0, m_colour = 0;
    glm::ivec2 m_cache_size{0};
    Key m_key;
    bool m_valid = false;
    std::uint64_t m_drawn_pixels = 0;
};

} // namespace capriccio::app
