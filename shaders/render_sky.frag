#version 330 core
// The sky behind the model: horizon to zenith by the elevation of each pixel's ray.
uniform vec4 u_intrinsics; // fx, fy, cx, cy in pixels
uniform vec2 u_size;
uniform mat3 u_camera_to_world;
uniform bool u_orthographic;
uniform vec3 u_zenith;
uniform vec3 u_horizon;
layout(location = 0) out vec4 o_colour;

void main() {
    vec2 pixel = vec2(gl_FragCoord.x, u_size.y - gl_FragCoord.y); // y down, as the EPix
    float t;
    if (u_orthographic) {
        t = 1.0 - pixel.y / u_size.y; // parallel rays: by height in the picture
    } else {
        vec3 d = vec3((pixel.x - u_intrinsics.z) / u_intrinsics.x,
                      -(pixel.y - u_intrinsics.w) / u_intrinsics.y, 1.0);
        t = normalize(u_camera_to_world * d).z;
    }
    o_colour = vec4(mix(u_horizon, u_zenith, sqrt(clamp(t, 0.0, 1.0))), 1.0);
}
