#version 330 core
// The canvas quad: the image's rectangle on screen, drawn as a four-vertex triangle strip with no
// vertex buffer (the corner comes from gl_VertexID).

uniform vec4 u_rect;   // image on screen: x, y, width, height in window units (y down)
uniform vec2 u_window; // window size in the same units

out vec2 v_uv; // (0, 0) at the image's top-left corner, (1, 1) at its bottom-right

void main() {
    vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1));
    vec2 p = u_rect.xy + corner * u_rect.zw;
    v_uv = corner;
    gl_Position = vec4(p.x / u_window.x * 2.0 - 1.0, 1.0 - p.y / u_window.y * 2.0, 0.0, 1.0);
}
