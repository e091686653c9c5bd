#include "canvas_view.h"

#include "capriccio/core/error.h"
#include "shader_sources.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace capriccio::app {

CanvasView::CanvasView()
    : m_program(shader_source("canvas.vert"), shader_source("canvas.frag"), "canvas") {
    // A core profile draws only with a vertex array bound, even one without attributes.
    glGenVertexArrays(1, &m_vao);
    m_rect = m_program.uniform("u_rect");
    m_window = m_program.uniform("u_window");
    m_image = m_program.uniform("u_image");
    m_display_referred = m_program.uniform("u_display_referred");
    m_checker = m_program.uniform("u_checker_size");
    glGenFramebuffers(1, &m_fbo);
    glGenRenderbuffers(1, &m_colour);
}

CanvasView::~CanvasView() {
    if (m_vao)
        glDeleteVertexArrays(1, &m_vao);
    if (m_fbo)
        glDeleteFramebuffers(1, &m_fbo);
    if (m_colour)
        glDeleteRenderbuffers(1, &m_colour);
}

void CanvasView::resize_cache(glm::ivec2 framebuffer) {
    if (framebuffer == m_cache_size)
        return;
    glBindRenderbuffer(GL_RENDERBUFFER, m_colour);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, std::max(framebuffer.x, 1),
                          std::max(framebuffer.y, 1));
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, m_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m_colour);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (status != GL_FRAMEBUFFER_COMPLETE)
        throw Error("the canvas view's offscreen framebuffer is incomplete (OpenGL status " +
                    std::to_string(status) + ")");
    m_cache_size = framebuffer;
    m_valid = false;
}

void CanvasView::draw(CanvasTexture& texture, const ViewTransform& view, glm::dvec2 window,
                      glm::ivec2 framebuffer, bool display_referred) {
    const std::vector<Rect> changed = texture.take_changed();
    resize_cache(framebuffer);
    const ScreenRect& vp = view.viewport();
    const glm::dvec2 scale{framebuffer.x / std::max(window.x, 1.0),
                           framebuffer.y / std::max(window.y, 1.0)};
    // GL's window origin is bottom-left; the viewport is given top-down.
    const GlRect viewport{GLint(std::lround(vp.x * scale.x)),
                          GLint(std::lround(framebuffer.y - (vp.y + vp.height) * scale.y)),
                          GLsizei(std::lround(vp.width * scale.x)),
                          GLsizei(std::lround(vp.height * scale.y))};
    const Key key{texture.id(), texture.generation(), vp, view.image_rect(), window,
                  framebuffer,  display_referred};
    glBindFramebuffer(GL_FRAMEBUFFER, m_fbo);
    glViewport(0, 0, framebuffer.x, framebuffer.y);
    if (!m_valid || !(key == m_key)) {
        render(texture, view, window, scale, viewport, display_referred);
        m_key = key;
        m_valid = true;
    } else {
        for (const Rect& r : changed)
            render(texture, view, window, scale,
                   changed_area(r, view, scale, framebuffer, viewport), display_referred);
    }
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    const GLint x1 = viewport.x + viewport.width, y1 = viewport.y + viewport.height;
    glBlitFramebuffer(viewport.x, viewport.y, x1, y1, viewport.x, viewport.y, x1, y1,
                      GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

CanvasView::GlRect CanvasView::changed_area(const Rect& r, const ViewTransform& view,
                                            glm::dvec2 scale, glm::ivec2 framebuffer,
                                            GlRect viewport) const {
    // Filtering reads beyond a changed texel: one texel of the mipmap level a reduced view
    // samples (and of the next, trilinear); one pixel when enlarged.
    const double zoom = view.zoom();
    const int level = zoom < 1.0 ? int(std::ceil(std::log2(1.0 / zoom))) + 1 : 0;
    const double margin = double(2 << level);
    const glm::dvec2 a = view.image_to_screen({r.x0 - margin, r.y0 - margin}) * scale;
    const glm::dvec2 b = view.image_to_screen({r.x1 + margin, r.y1 + margin}) * scale;
    const int x0 = std::max(viewport.x, int(std::floor(a.x)) - 1);
    const int x1 = std::min(viewport.x + viewport.width, int(std::ceil(b.x)) + 1);
    const int y0 = std::max(viewport.y, framebuffer.y - int(std::ceil(b.y)) - 1);
    const int y1 = std::min(viewport.y + viewport.height, framebuffer.y - int(std::floor(a.y)) + 1);
    return {x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)};
}

void CanvasView::render(const CanvasTexture& texture, const ViewTransform& view, glm::dvec2 window,
                        glm::dvec2 scale, GlRect area, bool display_referred) {
    if (area.width <= 0 || area.height <= 0)
        return;
    m_drawn_pixels += std::uint64_t(area.width) * std::uint64_t(area.height);
    glEnable(GL_SCISSOR_TEST);
    glScissor(area.x, area.y, area.width, area.height);
    glClearColor(kDesk[0], kDesk[1], kDesk[2], 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    if (texture.id()) {
        glDisable(GL_BLEND);
        glDisable(GL_FRAMEBUFFER_SRGB);
        glUseProgram(m_program.id());
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, texture.id());
        // Enlarged pixels stay sharp squares; reduced ones are averaged from the mipmaps.
        const bool magnified = view.zoom() >= 1.0;
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, magnified ? GL_NEAREST : GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                        magnified ? GL_NEAREST : GL_LINEAR_MIPMAP_LINEAR);
        const ScreenRect r = view.image_rect();
        glUniform4f(m_rect, float(r.x), float(r.y), float(r.width), float(r.height));
        glUniform2f(m_window, float(window.x), float(window.y));
        glUniform1i(m_image, 0);
        glUniform1i(m_display_referred, display_referred ? 1 : 0);
        glUniform1f(m_checker, float(8.0 * scale.x));
        glBindVertexArray(m_vao);
        glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
        glBindVertexArray(0);
        glUseProgram(0);
    }
    glDisable(GL_SCISSOR_TEST);
}

} // namespace capriccio::app
