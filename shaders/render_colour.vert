#version 330 core
// The colour pass of `capriccio render`, multisampled.
uniform mat4 u_world_to_clip;
uniform mat4 u_world_to_camera;
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
out vec3 v_world;
out vec3 v_normal;
out vec2 v_uv;
out float v_depth;

void main() {
    v_world = a_position;
    v_normal = a_normal;
    v_uv = a_uv;
    v_depth = (u_world_to_camera * vec4(a_position, 1.0)).z;
    gl_Position = u_world_to_clip * vec4(a_position, 1.0);
}
