// The scene's encoding, as io::write_image applies it: raw (clamped) or sRGB.
in vec2 v_uv;
uniform sampler2D u_frame;
uniform bool u_srgb;
out vec4 o_color;
// sRGB's 1.055 c^(1/2.4) - 0.055 (c >= 0.0031308) as a least-squares fit in c, c^(1/2), c^(1/4)
// and c^(1/8), within 0.02 of an 8-bit level everywhere (scripts/fit-srgb.py): on llvmpipe,
// pow here took a quarter of the frame, three square roots take little.
vec3 srgb(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    vec3 r2 = sqrt(c), r4 = sqrt(r2), r8 = sqrt(r4);
    vec3 curve = -0.019105552 * c + 0.647492097 * r2 + 0.704110522 * r4 - 0.331628756 * r8 -
                 0.000907958;
    return mix(12.92 * c, curve, step(0.0031308, c));
}
void main() {
    vec3 c = texture(u_frame, v_uv).rgb;
    o_color = vec4(u_srgb ? srgb(c) : clamp(c, 0.0, 1.0), 1.0);
}
