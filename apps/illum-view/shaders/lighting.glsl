// The illumination models of src/shading/illumination.h in GLSL: the same equation, defaults
// and rules, term by term (keep the two in step; tests/viewer compares their images):
//
//   I = emission + global_ambient * ka
//       + sum_i att_i * spot_i * (La_i ka + Ld_i kd max(0, n.l_i) + Ls_i ks f_i spec_i^s)
//
//   phong: spec = max(0, r.v), r = 2 (n.l) n - l;  blinn-phong / opengl: spec = max(0, n.h);
//   lambert: no specular; opengl clamps each channel to [0, 1].
// Everything is in world space, as in illum. The lights come prepared by
// shading::prepare_light (unit spot direction, cos of the cut-off, w = 0 directions unit).
//
// Each program is specialised (gl_renderer.cpp, ProgramKey): the C++ side defines MODEL,
// LIGHT_COUNT, LIGHT_KINDS (per light, LIGHT_* bits), TEXTURED, TWO_SIDED, LOCAL_VIEWER and PBR
// (the object's material is glTF's metallic-roughness: shading/pbr.h's BRDF in place of the
// model's diffuse and specular terms, as shading::light_term) as
// constants before this file (and SHADOWS, SHADOW_FILTER, SHADOW_NORMAL_OFFSET_TEXELS,
// SHADOW_DEPTH_BIAS_TEXELS for render.shadows: raster/shadow_map.h's filter radius and bias rule;
// FRAGMENT_STAGE in the fragment shader alone, where the shadow lookups are), so the compiler
// unrolls the light loop and drops the branches not
// taken (llvmpipe runs uniform branches and dynamically indexed uniforms per fragment;
// docs/viewer.md has the measurement). It also defines the constants these are compared with,
// from their C++ definitions (shared_constants): MAX_LIGHTS; MODEL_PHONG, MODEL_BLINN_PHONG,
// MODEL_LAMBERT, MODEL_OPENGL (scene::IlluminationModel); LIGHT_DIRECTIONAL (w = 0),
// LIGHT_ATTENUATED (attenuation != (1, 0, 0)), LIGHT_SPOT (spot_cutoff != 180),
// LIGHT_SMOOTH_SPOT (a spot with spot_inner_cutoff: glTF's falloff) (shading::light_flags);
// MIN_PBR_N_DOT_V (shading::min_pbr_n_dot_v).

struct Light {
    vec3 position;  // point, or unit direction towards the light (directional)
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
    vec3 attenuation;  // kc, kl, kq
    vec3 spot_direction;  // unit
    float spot_exponent;
    float cos_cutoff;
    float spot_scale;   // glTF's smooth falloff (LIGHT_SMOOTH_SPOT): clamp(c scale + offset)^2
    float spot_offset;
};

uniform Light u_lights[MAX_LIGHTS];
uniform vec3 u_global_ambient;
uniform vec3 u_eye;
uniform vec3 u_backward;  // unit, target -> eye: the infinite viewer's v
// Per-term switches (1 = on): emission, ambient (global and per light), diffuse, specular.
uniform vec4 u_terms;
// One side's material (scene::FaceColors): ka, kd, ks, emission, s.
struct Material {
    vec3 ka;
    vec3 kd;
    vec3 ks;
    vec3 ke;
    float shininess;
};
// The front material, and the back one (scene::back_face_materials: the front's own colours
// unless the material has [material.NAME.back]), read only with TWO_SIDED.
uniform Material u_front;
uniform Material u_back;
// With PBR: glTF's metallic-roughness parameters (both sides), alpha = roughness^2.
uniform vec3 u_pbr_base_color;
uniform float u_pbr_metallic;
uniform float u_pbr_alpha;

// x^y with std::pow's (and OpenGL's) 0^0 = 1; GLSL leaves pow(0, 0) undefined.
float power(float x, float y) { return y == 0.0 ? 1.0 : pow(x, y); }

const float PI = 3.14159265358979;

// glTF's BRDF as src/shading/pbr.h writes it, f = base * a + b: returns (a, b) for
// n.l > 0, n.v (kept >= MIN_PBR_N_DOT_V), n.h and v.h.
vec2 pbr_terms(float n_dot_l, float n_dot_v, float n_dot_h, float v_dot_h) {
    float a2 = u_pbr_alpha * u_pbr_alpha;
    float dd = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    float d = a2 / (PI * dd * dd);  // GGX
    float gv = n_dot_l * sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2);
    float gl = n_dot_v * sqrt(n_dot_l * n_dot_l * (1.0 - a2) + a2);
    float vis = gv + gl > 0.0 ? 0.5 / (gv + gl) : 0.0;  // Smith, height-correlated
    float x = clamp(1.0 - abs(v_dot_h), 0.0, 1.0);
    float s = x * x * x * x * x;  // Schlick
    float m = u_pbr_metallic;
    float f_dielectric = 0.04 + 0.96 * s;
    float dv = d * vis;
    return vec2((1.0 - m) * (1.0 - f_dielectric) / PI + m * (1.0 - s) * dv,
                ((1.0 - m) * f_dielectric + m * s) * dv);
}

#if SHADOWS
// Shadow maps (src/raster/shadow_map.h, ShadowMaps::visibility, line by line): the views'
// depths as layers of one R32F array texture, each view's map_from_world (4 columns) and
// (perspective, near, texel_scale, 0) as 5 texels of a row of u_shadow_views; per light its
// first view and its number of views (0, 1, or 6 cube faces +x, -x, +y, -y, +z, -z).
uniform sampler2DArray u_shadow_maps;
uniform sampler2D u_shadow_views;
uniform int u_shadow_first[MAX_LIGHTS];
uniform int u_shadow_count[MAX_LIGHTS];
uniform int u_shadow_size;

int cube_face(vec3 d) {
    vec3 a = abs(d);
    if (a.x >= a.y && a.x >= a.z) return d.x < 0.0 ? 1 : 0;
    if (a.y >= a.z) return d.y < 0.0 ? 3 : 2;
    return d.z < 0.0 ? 5 : 4;
}

float shadow_lit(float depth, int i, int j, int layer) {
    if (i < 0 || j < 0 || i >= u_shadow_size || j >= u_shadow_size) return 1.0;
    return depth <= texelFetch(u_shadow_maps, ivec3(i, j, layer), 0).r ? 1.0 : 0.0;
}

// The fraction of light i reaching p (unit normal n) through its shadow map.
float shadow_visibility(int i, vec3 p, vec3 n) {
    int count = u_shadow_count[i];
    if (count == 0) return 1.0;
    int view = u_shadow_first[i] + (count == 6 ? cube_face(p - u_lights[i].position) : 0);
    mat4 map_from_world = mat4(texelFetch(u_shadow_views, ivec2(0, view), 0),
                               texelFetch(u_shadow_views, ivec2(1, view), 0),
                               texelFetch(u_shadow_views, ivec2(2, view), 0),
                               texelFetch(u_shadow_views, ivec2(3, view), 0));
    vec4 params = texelFetch(u_shadow_views, ivec2(4, view), 0);
    bool perspective = params.x != 0.0;
    vec4 cp = map_from_world * vec4(p, 1.0);
    if (perspective && !(cp.w > params.y)) return 1.0;
    float tau = params.z * cp.w;
    bool directional = (LIGHT_KINDS[i] & LIGHT_DIRECTIONAL) != 0;
    vec3 to_light = directional ? u_lights[i].position : u_lights[i].position - p;
    float offset = SHADOW_NORMAL_OFFSET_TEXELS * tau;
    vec3 q = p + (dot(n, to_light) < 0.0 ? -offset : offset) * n;
    vec4 c = map_from_world * vec4(q, 1.0);
    if (perspective && !(c.w > params.y)) return 1.0;
    float depth = c.z - SHADOW_DEPTH_BIAS_TEXELS * tau;
    float size = float(u_shadow_size);
    float sx = (c.x / c.w * 0.5 + 0.5) * size - 0.5;
    float sy = (c.y / c.w * 0.5 + 0.5) * size - 0.5;
    float fx0 = floor(sx), fy0 = floor(sy);
    if (!(fx0 >= -2.0 * size && fx0 <= 3.0 * size && fy0 >= -2.0 * size && fy0 <= 3.0 * size))
        return 1.0;
    int i0 = int(fx0) - SHADOW_FILTER, j0 = int(fy0) - SHADOW_FILTER;
    float fx = sx - fx0, fy = sy - fy0;
    const int last = 2 * SHADOW_FILTER + 1;
    float sum = 0.0;
    for (int r = 0; r <= last; ++r) {
        float row = 0.0;
        for (int k = 0; k <= last; ++k) {
            float w = k == 0 ? 1.0 - fx : (k == last ? fx : 1.0);
            row += w * shadow_lit(depth, i0 + k, j0 + r, view);
        }
        sum += (r == 0 ? 1.0 - fy : (r == last ? fy : 1.0)) * row;
    }
    return sum / float(last * last);
}
#endif

// Light i's terms at world-space p with unit normal n and view vector v, as
// shading::light_term: the ambient term, the diffuse term (for PBR the base colour's part) and
// the specular term (for PBR the untinted part), with the per-term switches applied.
void light_terms(int i, vec3 p, vec3 n, vec3 v, Material m, out vec3 ambient, out vec3 diffuse,
                 out vec3 specular) {
    vec3 l;
    float attenuation = 1.0;
    int kind = LIGHT_KINDS[i];
    diffuse = vec3(0.0);
    specular = vec3(0.0);
    if ((kind & LIGHT_DIRECTIONAL) != 0) {
        l = u_lights[i].position;
    } else {
        vec3 to_light = u_lights[i].position - p;
        float d = length(to_light);
        l = d > 0.0 ? to_light * (1.0 / d) : n;
        // f_att = 1 / (kc + kl d + kq d^2)
        if ((kind & LIGHT_ATTENUATED) != 0) {
            vec3 k = u_lights[i].attenuation;
            attenuation = 1.0 / (k.x + k.y * d + k.z * d * d);
        }
    }
    float spot = 1.0;
    if ((kind & LIGHT_SPOT) != 0) {
        float c = max(0.0, -dot(l, u_lights[i].spot_direction));
        if ((kind & LIGHT_SMOOTH_SPOT) != 0) {
            float t = clamp(c * u_lights[i].spot_scale + u_lights[i].spot_offset, 0.0, 1.0);
            spot = c >= u_lights[i].cos_cutoff ? t * t : 0.0;
        } else {
            spot = c >= u_lights[i].cos_cutoff ? power(c, u_lights[i].spot_exponent) : 0.0;
        }
    }
    float n_dot_l = dot(n, l);
    float scale = attenuation * spot;
    ambient = u_terms.y * (scale * u_lights[i].ambient * m.ka);
    if (PBR) {
        // pi Ld f n.l: the base colour's part as the diffuse term, the rest as specular.
        if (!(n_dot_l > 0.0)) return;
        vec3 l_plus_v = l + v;
        float len = length(l_plus_v);
        vec3 h = len > 0.0 ? l_plus_v / len : vec3(0.0);
        vec2 ab = pbr_terms(n_dot_l, max(dot(n, v), MIN_PBR_N_DOT_V), max(0.0, dot(n, h)), dot(v, h));
        vec3 radiance = (scale * PI * n_dot_l) * u_lights[i].diffuse;
        diffuse = u_terms.z * (radiance * u_pbr_base_color * ab.x);
        specular = u_terms.w * (radiance * ab.y);
        return;
    }
    diffuse = u_terms.z * (scale * max(0.0, n_dot_l) * u_lights[i].diffuse * m.kd);
    if (MODEL == MODEL_LAMBERT || !(n_dot_l > 0.0)) return;  // f_i = 0
    float spec_cos;
    if (MODEL == MODEL_PHONG) {
        vec3 r = 2.0 * n_dot_l * n - l;  // r = 2 (n.l) n - l
        spec_cos = max(0.0, dot(r, v));
    } else {
        vec3 l_plus_v = l + v;
        float len = length(l_plus_v);
        vec3 h = len > 0.0 ? l_plus_v / len : vec3(0.0);  // h = (l + v) / |l + v|
        spec_cos = max(0.0, dot(n, h));
    }
    specular = u_terms.w * (scale * power(spec_cos, m.shininess) * u_lights[i].specular * m.ks);
}

// The terms that need no light, as shading::unlit_terms: global ambient in the primary
// colour, the emission in the primary one (modulated by a GL_MODULATE texture) or, for PBR,
// in the secondary one (glTF's emission is not the base colour's).
void unlit_terms(Material m, out vec3 primary, out vec3 secondary) {
    primary = u_terms.y * (u_global_ambient * m.ka);
    secondary = vec3(0.0);
    if (PBR) {
        secondary += u_terms.x * m.ke;
    } else {
        primary += u_terms.x * m.ke;
    }
}

// The lit colour at world-space p with unit normal n and material m, split as
// shading::shade_split splits it: primary (what a GL_MODULATE texture multiplies: emission,
// ambient, diffuse; for PBR ambient and the base colour's part) and secondary (added after the
// texture: specular; for PBR emission and the untinted part). Unclamped. In the fragment stage
// with SHADOWS each light's diffuse and specular terms are scaled by its visibility, as
// shading::shade_split_shadowed.
void light_sum(vec3 p, vec3 n, Material m, out vec3 primary, out vec3 secondary) {
    vec3 v = LOCAL_VIEWER ? normalize(u_eye - p) : u_backward;
    unlit_terms(m, primary, secondary);
    for (int i = 0; i < LIGHT_COUNT; ++i) {
        vec3 ambient, diffuse, specular;
        light_terms(i, p, n, v, m, ambient, diffuse, specular);
        primary += ambient;
#if SHADOWS && defined(FRAGMENT_STAGE)
        if (diffuse == vec3(0.0) && specular == vec3(0.0)) continue;
        float f = shadow_visibility(i, p, n);
        diffuse *= f;
        specular *= f;
#endif
        primary += diffuse;
        secondary += specular;
    }
}

// What a renderer interpolates or uses: untextured, the one colour of shading::shade
// (primary + secondary, clamped for opengl) in `primary`; textured, the two colours of
// shade_split (each clamped for opengl).
void finish_lit(inout vec3 primary, inout vec3 secondary) {
    if (!TEXTURED) {
        primary += secondary;
        secondary = vec3(0.0);
    }
    if (MODEL == MODEL_OPENGL) {
        primary = clamp(primary, 0.0, 1.0);
        secondary = clamp(secondary, 0.0, 1.0);
    }
}

#if SHADOWS
// Vertex-lit shading with shadows: shading::shade_split_apart's terms, for the fragment stage
// to scale by each light's visibility (sum_apart). t[0], t[1]: the unlit terms and every
// light's ambient term (primary, secondary); t[2 + 2 i], t[3 + 2 i]: light i's diffuse and
// specular terms.
const int TERMS = 2 + 2 * LIGHT_COUNT;
void lit_apart(vec3 p, vec3 n, Material m, out vec3 t[TERMS]) {
    vec3 v = LOCAL_VIEWER ? normalize(u_eye - p) : u_backward;
    unlit_terms(m, t[0], t[1]);
    for (int i = 0; i < LIGHT_COUNT; ++i) {
        vec3 ambient;
        light_terms(i, p, n, v, m, ambient, t[2 + 2 * i], t[3 + 2 * i]);
        t[0] += ambient;
    }
}

#if defined(FRAGMENT_STAGE)
// The split colour of the terms apart at a fragment at p (normal n), as lit() returns it.
void sum_apart(vec3 t[TERMS], vec3 p, vec3 n, out vec3 primary, out vec3 secondary) {
    primary = t[0];
    secondary = t[1];
    for (int i = 0; i < LIGHT_COUNT; ++i) {
        vec3 diffuse = t[2 + 2 * i], specular = t[3 + 2 * i];
        if (diffuse == vec3(0.0) && specular == vec3(0.0)) continue;
        float f = shadow_visibility(i, p, n);
        primary += f * diffuse;
        secondary += f * specular;
    }
    finish_lit(primary, secondary);
}
#endif
#endif

void lit(vec3 p, vec3 n, Material m, out vec3 primary, out vec3 secondary) {
    light_sum(p, n, m, primary, secondary);
    finish_lit(primary, secondary);
}
