#version 330 core
// The colour pass of `capriccio render`, multisampled.
uniform mat4 u_world_to_clip;
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
out vec3 v_world;
out vec3 v_normal;
out vec2 v_uv;

void main() {
    v_world = a_position;
    v_normal = a_normal;
    v_uv = a_uv;
    gl_Position = u_world_to_clip * vec4(a_position, 1.0);
}
