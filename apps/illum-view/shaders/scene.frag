// The scene's fragment stage: Phong shading lights here; every mode then applies the texture
// as OpenGL's GL_MODULATE with the separate specular colour (shading::modulate):
// primary * texel + secondary, clamped for opengl.
#if SHADING == 3
in vec3 v_position;
in vec3 v_normal;
#else
#if SHADING == 2
#define LIT smooth
#else
#define LIT flat
#endif
#if SHADOWS
// The terms apart (lit_apart), and where and with which normal to look the shadows up: the
// face normal with the `face` rule, else the interpolated one (as src/raster).
LIT in vec3 v_front_terms[TERMS];
LIT in vec3 v_back_terms[TERMS];
in vec3 v_position;
#if SHADING == 0
flat in vec3 v_face_normal;
#else
in vec3 v_normal;
#endif
#else
LIT in vec3 v_front_primary;
LIT in vec3 v_front_secondary;
LIT in vec3 v_back_primary;
LIT in vec3 v_back_secondary;
#endif
#endif
in vec2 v_uv;

uniform sampler2D u_texture;
uniform vec2 u_texture_size;  // level 0, texels
uniform vec2 u_texture_scale;
uniform vec2 u_texture_offset;
uniform vec2 u_texture_rotation;  // (cos, sin) of the texture matrix's rotation

out vec4 o_color;

void main() {
    // GL_LIGHT_MODEL_TWO_SIDE: back faces lit with -n and the back material.
    bool flip = TWO_SIDED && !gl_FrontFacing;
    vec3 primary, secondary;
#if SHADING == 3
    // Phong shading: the interpolated normal renormalised.
    vec3 n = normalize(v_normal);
    if (flip) {
        lit(v_position, -n, u_back, primary, secondary);
    } else {
        lit(v_position, n, u_front, primary, secondary);
    }
#elif SHADOWS
#if SHADING == 0
    vec3 n = v_face_normal;
#else
    vec3 n = normalize(v_normal);
#endif
    if (flip) {
        sum_apart(v_back_terms, v_position, -n, primary, secondary);
    } else {
        sum_apart(v_front_terms, v_position, n, primary, secondary);
    }
#else
    primary = flip ? v_back_primary : v_front_primary;
    secondary = flip ? v_back_secondary : v_front_secondary;
#endif
    vec3 color = primary;
    if (TEXTURED) {
        vec2 scaled = v_uv * u_texture_scale;
        vec2 st = vec2(u_texture_rotation.x * scaled.x - u_texture_rotation.y * scaled.y,
                       u_texture_rotation.y * scaled.x + u_texture_rotation.x * scaled.y) +
                  u_texture_offset;
        // OpenGL 2.1's lambda = log2(rho), rho the larger screen axis's texel footprint, as
        // scene::Texture::lod (here from the 2x2 quad's differences).
        vec2 dx = dFdx(st) * u_texture_size, dy = dFdy(st) * u_texture_size;
        float lambda = log2(max(length(dx), length(dy)));
        color = primary * textureLod(u_texture, st, lambda).rgb + secondary;
        if (MODEL == MODEL_OPENGL) color = clamp(color, 0.0, 1.0);
    }
    o_color = vec4(color, 1.0);
}
