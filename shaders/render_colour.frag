#version 330 core
// Sun and sky light of the model's colours and textures (sRGB textures decode to linear).
uniform sampler2D u_texture;
uniform sampler2DShadow u_shadow_map;
uniform vec3 u_base_colour;
uniform vec3 u_eye;
uniform vec3 u_forward;
uniform bool u_orthographic;
uniform vec3 u_sun_direction;
uniform vec3 u_sun;
uniform vec3 u_ambient;
uniform bool u_shadows;
uniform mat4 u_world_to_light;
uniform float u_shadow_texel; // world size of one shadow-map texel
uniform vec2 u_depth_range;   // near and far clip planes
in vec3 v_world;
in vec3 v_normal;
in vec2 v_uv;
in float v_depth;
layout(location = 0) out vec4 o_colour;

float sun_visibility(vec3 n) {
    if (!u_shadows)
        return 1.0;
    // Offset along the normal by a texel or two so a surface does not shadow itself.
    vec3 p = v_world + n * (1.5 * u_shadow_texel);
    vec4 s = u_world_to_light * vec4(p, 1.0);
    vec3 q = s.xyz / s.w * 0.5 + 0.5;
    // Four bilinear comparisons half a texel apart: a 3×3 tent filter for the price of four
    // fetches (the software renderer pays for each one).
    float h = 0.5 / float(textureSize(u_shadow_map, 0).x);
    float lit = texture(u_shadow_map, vec3(q.xy + vec2(-h, -h), q.z)) +
                texture(u_shadow_map, vec3(q.xy + vec2(h, -h), q.z)) +
                texture(u_shadow_map, vec3(q.xy + vec2(-h, h), q.z)) +
                texture(u_shadow_map, vec3(q.xy + vec2(h, h), q.z));
    return 0.25 * lit;
}

void main() {
    gl_FragDepth = (v_depth - u_depth_range.x) / (u_depth_range.y - u_depth_range.x);
    vec3 view = u_orthographic ? u_forward : v_world - u_eye;
    vec3 n = normalize(v_normal);
    if (dot(n, view) > 0.0)
        n = -n;
    vec3 albedo = u_base_colour * texture(u_texture, v_uv).rgb;
    float lambert = max(dot(n, u_sun_direction), 0.0);
    if (lambert > 0.0)
        lambert *= sun_visibility(n);
    float sky_view = 0.75 + 0.25 * n.z; // walls see half the sky, roofs all of it
    o_colour = vec4(albedo * (u_sun * lambert + u_ambient * sky_view), 1.0);
}
