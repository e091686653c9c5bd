#include "canvas_view.h"

#include "shader_sources.h"

#include <algorithm>
#include <cmath>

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
}

CanvasView::~CanvasView() {
    if (m_vao)
        glDeleteVertexArrays(1, &m_vao);
}

void CanvasView::draw(const CanvasTexture& texture, const ViewTransform& view, glm::dvec2 window,
                      glm::ivec2 framebuffer, bool display_referred) {
    const ScreenRect& vp = view.viewport();
    const double sx = framebuffer.x / std::max(window.x, 1.0);
    const double sy = framebuffer.y / std::max(window.y, 1.0);
    glViewport(0, 0, framebuffer.x, framebuffer.y);
    glEnable(GL_SCISSOR_TEST);
    // GL's window origin is bottom-left; the viewport is given top-down.
    glScissor(GLint(std::lround(vp.x * sx)),
              GLint(std::lround(framebuffer.y - (vp.y + vp.height) * sy)),
              GLsizei(std::lround(vp.width * sx)), GLsizei(std::lround(vp.height * sy)));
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
        glUniform1f(m_checker, float(8.0 * sx));
        glBindVertexArray(m_vao);
        glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
        glBindVertexArray(0);
        glUseProgram(0);
    }
    glDisable(GL_SCISSOR_TEST);
}

} // namespace capriccio::app
