// The scene's encoding, as io::write_image applies it: raw (clamped) or sRGB.
in vec2 v_uv;
uniform sampler2D u_frame;
uniform bool u_srgb;
out vec4 o_color;
vec3 srgb(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}
void main() {
    vec3 c = texture(u_frame, v_uv).rgb;
    o_color = vec4(u_srgb ? srgb(c) : clamp(c, 0.0, 1.0), 1.0);
}
