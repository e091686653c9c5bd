#version 330 core
// The sun's view of the model, for the shadow map.
uniform mat4 u_world_to_light;
layout(location = 0) in vec3 a_position;

void main() {
    gl_Position = u_world_to_light * vec4(a_position, 1.0);
}
