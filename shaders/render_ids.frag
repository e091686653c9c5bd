#version 330 core
uniform uint u_material;
uniform uint u_object;
uniform vec3 u_eye;
uniform vec3 u_forward;
uniform bool u_orthographic;
uniform vec2 u_depth_range; // near and far clip planes
in float v_depth;
in vec3 v_normal;
in vec3 v_world;
layout(location = 0) out float o_depth;
layout(location = 1) out uint o_material;
layout(location = 2) out uint o_object;
layout(location = 3) out vec4 o_normal;

void main() {
    vec3 view = u_orthographic ? u_forward : v_world - u_eye;
    vec3 n = normalize(v_normal);
    // Models are two-sided: the stored normal is the side the camera sees.
    if (dot(n, view) > 0.0)
        n = -n;
    // Depth tested linearly in camera z: a projective depth buffer loses the precision to tell
    // a ceiling from the floor above it when the near plane must be close (interiors).
    gl_FragDepth = (v_depth - u_depth_range.x) / (u_depth_range.y - u_depth_range.x);
    o_depth = v_depth;
    o_material = u_material;
    o_object = u_object;
    o_normal = vec4(n, 0.0);
}
