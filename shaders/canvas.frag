#version 330 core
// Shows the canvas: scene-linear premultiplied RGBA over a checkerboard, through the sRGB
// transfer function (the same formula as capriccio::linear_to_srgb). Inspection pictures are
// already display-referred and skip the transfer.

uniform sampler2D u_image;     // row 0 is the image's top row
uniform bool u_display_referred;
uniform float u_checker_size;  // framebuffer pixels per checker square

in vec2 v_uv;
out vec4 o_colour;

float linear_to_srgb(float v) {
    return v <= 0.0031308 ? v * 12.92 : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}

void main() {
    vec4 c = texture(u_image, v_uv);
    if (u_display_referred) {
        o_colour = vec4(clamp(c.rgb, 0.0, 1.0), 1.0);
        return;
    }
    // Transparent pixels (background the modeler left empty) show a checkerboard, in linear.
    vec2 cell = floor(gl_FragCoord.xy / u_checker_size);
    float paper = mod(cell.x + cell.y, 2.0) < 1.0 ? 0.16 : 0.32;
    vec3 rgb = clamp(c.rgb + (1.0 - c.a) * vec3(paper), 0.0, 1.0);
    o_colour = vec4(linear_to_srgb(rgb.r), linear_to_srgb(rgb.g), linear_to_srgb(rgb.b), 1.0);
}
