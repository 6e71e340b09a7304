// The scene's vertex stage. SHADING (defined before this file): 0 flat with the `face` rule
// (lit by scene.geom), 1 flat with the `provoking` rule and 2 Gouraud (lit here, per vertex),
// 3 Phong (lit per fragment). As src/raster: positions and normals to world space (normals by
// the inverse transpose, renormalised as GL_NORMALIZE), then clip space. With SHADOWS the
// vertex-lit modes pass each light's terms apart (lit_apart), and the world position and
// normal the fragment looks its shadows up with.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;

uniform mat4 u_clip_from_world;
uniform mat4 u_world_from_object;
uniform mat3 u_normal_from_object;

#if SHADING == 0
out vec3 vg_position;
out vec2 vg_uv;
#elif SHADING == 3
out vec3 v_position;
out vec3 v_normal;
out vec2 v_uv;
#else
// GL_FLAT takes the provoking (last) vertex's colour; Gouraud interpolates.
#if SHADING == 1
#define LIT flat
#else
#define LIT smooth
#endif
#if SHADOWS
LIT out vec3 v_front_terms[TERMS];
LIT out vec3 v_back_terms[TERMS];
out vec3 v_position;
out vec3 v_normal;
#else
LIT out vec3 v_front_primary;
LIT out vec3 v_front_secondary;
LIT out vec3 v_back_primary;
LIT out vec3 v_back_secondary;
#endif
out vec2 v_uv;
#endif

void main() {
    vec3 p = vec3(u_world_from_object * vec4(a_position, 1.0));
    gl_Position = u_clip_from_world * vec4(p, 1.0);
#if SHADING == 0
    vg_position = p;
    vg_uv = a_uv;
#else
    vec3 n = normalize(u_normal_from_object * a_normal);
    v_uv = a_uv;
#if SHADING == 3
    v_position = p;
    v_normal = n;
#elif SHADOWS
    v_position = p;
    v_normal = n;
    lit_apart(p, n, u_front, v_front_terms);
    // back faces: lit with -n and the back material (read only with TWO_SIDED)
    if (TWO_SIDED) lit_apart(p, -n, u_back, v_back_terms);
#else
    lit(p, n, u_front, v_front_primary, v_front_secondary);
    if (TWO_SIDED) {
        // back faces: lit with -n and the back material
        lit(p, -n, u_back, v_back_primary, v_back_secondary);
    } else {
        v_back_primary = v_front_primary;
        v_back_secondary = v_front_secondary;
    }
#endif
#endif
}
