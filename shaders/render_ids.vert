#version 330 core
// The geometry pass of `capriccio render`: planar depth, ids and world normals at pixel centres.
uniform mat4 u_world_to_clip;
uniform mat4 u_world_to_camera;
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
out float v_depth;
out vec3 v_normal;
out vec3 v_world;

void main() {
    // Camera-space z is affine in the world position, so its perspective-correct interpolation
    // is exact on every triangle: the planar depth of docs/epix-format.md.
    v_depth = (u_world_to_camera * vec4(a_position, 1.0)).z;
    v_normal = a_normal;
    v_world = a_position;
    gl_Position = u_world_to_clip * vec4(a_position, 1.0);
}
