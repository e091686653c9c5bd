#pragma once
/// Draws a CanvasTexture into the canvas viewport through the display shader.
#include <glm/vec2.hpp>

#include "canvas_texture.h"
#include "gl.h"
#include "shader_program.h"
#include "view_transform.h"

namespace capriccio::app {

/// The canvas renderer: clears the viewport to the desk colour and draws the image's quad. Needs
/// a current GL context for its whole life.
class CanvasView {
public:
    /// Compiles the embedded canvas shaders; throws Error when they do not build.
    CanvasView();
    ~CanvasView();
    CanvasView(const CanvasView&) = delete;
    CanvasView& operator=(const CanvasView&) = delete;

    /// Draws `texture` where `view` puts it. `window` is the window size in screen units and
    /// `framebuffer` its size in framebuffer pixels (they differ on high-DPI screens).
    /// `display_referred` skips the sRGB transfer (inspection pictures are already sRGB).
    void draw(const CanvasTexture& texture, const ViewTransform& view, glm::dvec2 window,
              glm::ivec2 framebuffer, bool display_referred);

    /// The desk colour around the image (sRGB, as glClearColor takes it).
    static constexpr float kDesk[3] = {0.20f, 0.20f, 0.21f};

private:
    ShaderProgram m_program;
    GLuint m_vao = 0;
    GLint m_rect = -1, m_window = -1, m_image = -1, m_display_referred = -1, m_checker = -1;
};

} // namespace capriccio::app
