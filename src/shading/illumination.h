// The local illumination models: Phong, Blinn-Phong, Lambert and OpenGL's fixed-function
// equation (OpenGL 2.1, section 2.14.1). This file is the one place these equations live; the
// rasterizer, `illum explain` and (later) the ray tracers and the viewer's GLSL all follow it.
//
// Every model is evaluated in world space at a point p with unit normal n and unit view vector
// v (from p towards the eye), and returns the colour split into its terms:
//
//   I = emission + global_ambient * ka
//       + sum_i att_i * spot_i * (La_i ka + Ld_i kd max(0, n.l_i) + Ls_i ks f_i spec_i^s)
//
// with, per model,
//   phong:        spec = max(0, r.v),  r = 2 (n.l) n - l          (the lecture's reflection vector)
//   blinn-phong:  spec = max(0, n.h),  h = (l + v) / |l + v|
//   opengl:       spec = max(0, n.h),  h as blinn-phong; each channel of I clamped to [0, 1]
//   lambert:      no specular term
//
// A material with `pbr` (glTF's metallic-roughness model) replaces the diffuse and specular
// terms in every model by the radiance of shading/pbr.h's BRDF f under a light of intensity
// pi Ld (the path tracer's delta light):
//   att_i spot_i pi Ld_i f(l_i, v) max(0, n.l_i),  f = base a + b,
// the part with the base colour as the diffuse term (what a texture modulates), b as the
// specular term; Ls_i is not read. Its ambient terms are the others' (ka: the base colour
// unless the material sets `ambient`).
//
// Rules shared by all models (they are OpenGL's, kept so the models differ only in the
// specular lobe):
//   - l_i is the unit vector from p to a w != 0 light, or normalize(position.xyz) for w = 0.
//   - att_i = 1 / (kc + kl d + kq d^2) for w != 0 lights, d = |light - p|; 1 for w = 0 lights.
//   - spot_i = 1 if spot_cutoff = 180; else, with c = max(0, -l_i . normalize(spot_direction)):
//     c^spot_exponent if c >= cos(spot_cutoff), else 0. Applied to w = 0 lights too, as OpenGL.
//     A light with spot_inner_cutoff has glTF's smooth falloff instead (spot_factor_of_cosine).
//   - f_i = 1 if n.l_i > 0, else 0: no highlight on a surface facing away from the light.
//   - x^0 = 1 (shininess 0 gives a constant specular term where f_i = 1, also for x = 0).
//   - Only `opengl` clamps; the other models return unclamped (HDR) colours, and the image
//     writers clamp when they encode 8-bit output.
#pragma once

#include "core/color.h"
#include "core/math.h"
#include "core/warp.h"
#include "scene/light.h"
#include "scene/material.h"
#include "scene/scene.h"
#include "shading/pbr.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace illum::shading {

using scene::IlluminationModel;

/// A light with its derived constants computed once (unit spot direction, cos of the cut-off),
/// so that per-pixel evaluation does no trigonometry.
struct PreparedLight {
    Vec3 position;     ///< point (w != 0 lights), or unit direction towards the light (w = 0)
    bool directional;  ///< w = 0
    Color ambient, diffuse, specular;
    Vec3 attenuation;     ///< kc, kl, kq
    bool attenuated;      ///< attenuation != (1, 0, 0)
    bool spot;            ///< spot_cutoff != 180
    Vec3 spot_direction;  ///< unit
    float spot_exponent;
    float cos_cutoff;
    /// glTF's smooth falloff (Light::spot_inner_cutoff given): the spot factor is
    /// clamp(c spot_scale + spot_offset, 0, 1)^2, with spot_scale = 1 / (cos inner - cos cutoff)
    /// (at most 1000, as KHR_lights_punctual's reference) and spot_offset = -cos cutoff
    /// spot_scale.
    bool smooth_spot;
    float spot_scale;
    float spot_offset;
};

/// Each kind of light is decided here, once: what follows (the equation, the path tracer's
/// radiometry, the viewer's flags) reads the prepared record.
inline PreparedLight prepare_light(const scene::Light& light) {
    PreparedLight p;
    p.directional = light.position.w == 0.0f;
    Vec3 xyz(light.position);
    // GL_POSITION is homogeneous: (x, y, z, w) with w != 0 is the point xyz / w.
    p.position = p.directional ? glm::normalize(xyz) : xyz / light.position.w;
    p.ambient = light.ambient;
    p.diffuse = light.diffuse;
    p.specular = light.specular;
    p.attenuation = light.attenuation;
    p.attenuated = light.attenuation != Vec3(1.0f, 0.0f, 0.0f);
    p.spot = light.spot_cutoff != 180.0f;
    p.spot_direction = glm::normalize(light.spot_direction);
    p.spot_exponent = light.spot_exponent;
    p.cos_cutoff = std::cos(radians(light.spot_cutoff));
    p.smooth_spot = light.has_smooth_spot();
    p.spot_scale = p.spot_offset = 0.0f;
    if (p.smooth_spot) {
        float cos_inner = std::cos(radians(std::min(light.spot_inner_cutoff, light.spot_cutoff)));
        p.spot_scale = 1.0f / std::max(1e-3f, cos_inner - p.cos_cutoff);
        p.spot_offset = -p.cos_cutoff * p.spot_scale;
    }
    return p;
}
std::vector<PreparedLight> prepare_lights(std::span<const scene::Light> lights);

/// What a prepared light is, as bits: the viewer's shaders are specialised on them.
inline constexpr int light_directional = 1;  ///< w = 0
inline constexpr int light_attenuated = 2;   ///< attenuation != (1, 0, 0)
inline constexpr int light_spot = 4;         ///< spot_cutoff != 180
inline constexpr int light_smooth_spot = 8;  ///< a spot with glTF's smooth falloff
inline int light_flags(const PreparedLight& light) {
    return (light.directional ? light_directional : 0) | (light.attenuated ? light_attenuated : 0) |
           (light.spot ? light_spot : 0) | (light.smooth_spot ? light_smooth_spot : 0);
}

/// A spot's factor from c, the cosine between its axis and the ray from the light to the
/// point: c^spot_exponent inside the cut-off (c >= cos cutoff), 0 outside; with glTF's smooth
/// falloff, clamp(c spot_scale + spot_offset, 0, 1)^2 inside the cut-off.
inline float spot_factor_of_cosine(const PreparedLight& light, float c) {
    if (!(c >= light.cos_cutoff)) return 0.0f;
    if (light.smooth_spot) {
        float t = std::clamp(c * light.spot_scale + light.spot_offset, 0.0f, 1.0f);
        return t * t;
    }
    return std::pow(c, light.spot_exponent);
}
/// OpenGL's spot factor for the unit vector l from the point towards the light: 1 for a light
/// that is not a spot; else spot_factor_of_cosine of c = max(0, -l . spot_direction).
/// Applied to w = 0 lights too, as OpenGL does.
inline float spot_factor(const PreparedLight& light, const Vec3& l) {
    if (!light.spot) return 1.0f;
    return spot_factor_of_cosine(light, glm::max(0.0f, -glm::dot(l, light.spot_direction)));
}

/// f_att = 1 / (kc + kl d + kq d^2) at distance d from a w != 0 light; exactly 1 for OpenGL's
/// default [1, 0, 0] and for w = 0 lights.
inline float distance_attenuation(const PreparedLight& light, float d) {
    if (light.directional || !light.attenuated) return 1.0f;
    return 1.0f / (light.attenuation.x + light.attenuation.y * d + light.attenuation.z * d * d);
}

// ---- The same lights as the path tracer sees them: delta lights with radiometric meaning ----
//
// Mapped so that a Lambertian surface lit by any light has the radiance of OpenGL's diffuse
// term kd * Ld * f_att * spot * cos, the same attenuation and spot factor as the local model:
//   point (w != 0):   intensity I = pi * Ld; irradiance I * f_att(d) * spot * cos, f_att =
//                     1 / (kc + kl d + kq d^2); the inverse-square law is attenuation [0, 0, 1]
//   directional:      irradiance E = pi * Ld * spot on a surface facing the light
// La and Ls have no place in this model (docs/path-tracing.md).

/// I (point, spot) or E (directional) of a light: pi * Ld, negative channels as 0.
inline Color delta_light_intensity(const scene::Light& light) {
    return pi * glm::max(light.diffuse, Color(0.0f));
}

/// The power by which the path tracer chooses among lights, for `mean` = the channel mean of
/// delta_light_intensity: 4 pi I for points, 2 pi (1 - cos cutoff) I for spots, pi R^2 E for
/// directional lights, R = the radius of the scene's bounding sphere.
inline float delta_light_power(const PreparedLight& light, float mean, float scene_radius) {
    return light.directional ? pi * scene_radius * scene_radius * mean
           : light.spot      ? two_pi * (1.0f - light.cos_cutoff) * mean
                             : 4.0f * pi * mean;
}

/// What a delta light gives at p: the unit direction towards it, its distance (infinity for
/// directional lights), the point it is at, and the irradiance on a surface facing it.
struct DeltaIncidence {
    Vec3 wi{0.0f};
    float distance = 0.0f;
    Vec3 point{0.0f};
    Color irradiance{0.0f};
};

/// False when the light gives nothing at p (p at the light, or outside a spot's cone).
inline bool delta_incidence(const PreparedLight& light, const Color& intensity, const Vec3& p,
                            DeltaIncidence& out) {
    if (light.directional) {
        out.wi = light.position;
        out.distance = std::numeric_limits<float>::infinity();
        const float spot = spot_factor(light, out.wi);  // OpenGL applies it to w = 0 too
        if (!(spot > 0.0f)) return false;
        out.irradiance = intensity * spot;
        out.point = Vec3(0.0f);
        return true;
    }
    Vec3 to_light = light.position - p;
    float dist2 = glm::dot(to_light, to_light);
    if (!(dist2 > 0.0f)) return false;
    out.distance = std::sqrt(dist2);
    out.wi = to_light / out.distance;
    out.point = light.position;
    float spot = 1.0f;
    if (light.spot) {
        float c = std::max(0.0f, -glm::dot(out.wi, light.spot_direction));
        if (c < light.cos_cutoff) return false;  // outside the cone: nothing to trace
        spot = spot_factor_of_cosine(light, c);
    }
    const float attenuation = distance_attenuation(light, out.distance);
    if (!(attenuation > 0.0f)) return false;  // kc + kl d + kq d^2 infinite
    out.irradiance = intensity * (spot * attenuation);
    return true;
}

/// Where the viewer is: OpenGL's local viewer (v = normalize(eye - p)) or infinite viewer
/// (v = the camera's backward direction, (0, 0, 1) in eye space).
struct Viewer {
    Vec3 eye;
    Vec3 backward;  ///< unit
    bool local;

    Vec3 view_vector(const Vec3& p) const { return local ? glm::normalize(eye - p) : backward; }
};

/// One light's contribution at a point, with every intermediate value of the equation.
struct LightTerm {
    Vec3 l{0.0f};              ///< unit vector from the point towards the light
    Vec3 r_or_h{0.0f};         ///< r (phong) or h (blinn-phong, opengl); zero for lambert
    float n_dot_l = 0.0f;      ///< n.l, unclamped
    float spec_cos = 0.0f;     ///< max(0, r.v) or max(0, n.h): the base of the specular power
    float distance = 0.0f;     ///< |light - p|; 0 for w = 0 lights
    float attenuation = 1.0f;  ///< att_i
    float spot = 1.0f;         ///< spot_i
    bool highlight = false;    ///< f_i
    Color ambient{0.0f};       ///< att spot La ka
    Color diffuse{0.0f};       ///< att spot Ld kd max(0, n.l)
    Color specular{0.0f};      ///< att spot Ls ks f_i spec_cos^s
    /// A pbr material's BRDF terms (shading/pbr.h); diffuse is then att spot pi Ld base a n.l
    /// and specular att spot pi Ld b n.l (Ld for both: one light intensity, as the path
    /// tracer's), r_or_h is h and spec_cos n.h.
    PbrTerms pbr;

    Color sum() const { return ambient + diffuse + specular; }
};

/// n.v for the pbr BRDF, kept above 0: an interpolated normal may face a little away from the
/// viewer at a silhouette, where the BRDF would otherwise vanish.
inline constexpr float min_pbr_n_dot_v = 1e-4f;

/// The colour of one light at p. n and v unit length. The core of every model.
inline LightTerm light_term(IlluminationModel model, const Vec3& p, const Vec3& n, const Vec3& v,
                            const scene::Material& m, const PreparedLight& light) {
    LightTerm t;
    if (light.directional) {
        t.l = light.position;
    } else {
        Vec3 to_light = light.position - p;
        t.distance = glm::length(to_light);
        // One division and three products rather than three divisions.
        t.l = t.distance > 0.0f ? to_light * (1.0f / t.distance) : n;
        t.attenuation = distance_attenuation(light, t.distance);
    }
    t.spot = spot_factor(light, t.l);
    t.n_dot_l = glm::dot(n, t.l);
    float scale = t.attenuation * t.spot;
    t.ambient = scale * light.ambient * m.ambient;
    if (m.pbr) {
        // The glTF BRDF for every model: radiance pi f Ld n.l (the delta light of intensity
        // pi Ld that the path tracer sees), split as base * a + b.
        t.diffuse = t.specular = Color(0.0f);
        Vec3 l_plus_v = t.l + v;
        float len = glm::length(l_plus_v);
        t.r_or_h = len > 0.0f ? l_plus_v / len : Vec3(0.0f);
        t.spec_cos = glm::max(0.0f, glm::dot(n, t.r_or_h));
        t.highlight = t.n_dot_l > 0.0f;
        if (!t.highlight) return t;
        const float n_dot_v = std::max(glm::dot(n, v), min_pbr_n_dot_v);
        t.pbr = pbr_terms(pbr_alpha(m.pbr->roughness), m.pbr->metallic, t.n_dot_l, n_dot_v,
                          t.spec_cos, glm::dot(v, t.r_or_h));
        const Color radiance = (scale * pi * t.n_dot_l) * light.diffuse;
        t.diffuse = radiance * m.pbr->base_color * t.pbr.a;
        t.specular = radiance * t.pbr.b;
        return t;
    }
    t.diffuse = scale * glm::max(0.0f, t.n_dot_l) * light.diffuse * m.diffuse;
    if (model == IlluminationModel::Lambert) return t;

    if (model == IlluminationModel::Phong) {
        t.r_or_h = 2.0f * t.n_dot_l * n - t.l;  // r = 2 (n.l) n - l
        t.spec_cos = glm::max(0.0f, glm::dot(t.r_or_h, v));
    } else {
        Vec3 l_plus_v = t.l + v;
        float len = glm::length(l_plus_v);
        t.r_or_h = len > 0.0f ? l_plus_v / len : Vec3(0.0f);  // h = (l + v) / |l + v|
        t.spec_cos = glm::max(0.0f, glm::dot(n, t.r_or_h));
    }
    t.highlight = t.n_dot_l > 0.0f;  // f_i
    if (t.highlight) {
        // std::pow(0, 0) = 1, as OpenGL's shininess 0 requires.
        t.specular = scale * std::pow(t.spec_cos, m.shininess) * light.specular * m.specular;
    }
    return t;
}

/// The settings the models read from the scene's [render] table.
struct LightingSettings {
    IlluminationModel model = IlluminationModel::Phong;
    Color global_ambient{0.2f};
};

/// The colour at p: emission + global ambient + every light, clamped for `opengl`.
inline Color shade(const LightingSettings& s, const Vec3& p, const Vec3& n, const Vec3& v,
                   const scene::Material& m, std::span<const PreparedLight> lights) {
    Color c = m.emission + s.global_ambient * m.ambient;
    for (const PreparedLight& light : lights) c += light_term(s.model, p, n, v, m, light).sum();
    return s.model == IlluminationModel::OpenGL ? clamp01(c) : c;
}

/// The colour split as OpenGL splits it for texturing with GL_SEPARATE_SPECULAR_COLOR:
/// `primary` is what a GL_MODULATE texture multiplies (emission, ambient and diffuse terms),
/// `secondary` the specular terms, added after the texture so highlights keep the light's
/// colour. For `opengl` each is clamped to [0, 1], as OpenGL clamps both lit colours.
struct SplitColor {
    Color primary{0.0f};
    Color secondary{0.0f};
};

/// OpenGL clamps both lit colours; the other models keep them unclamped.
inline SplitColor clamp_split(IlluminationModel model, SplitColor c) {
    if (model == IlluminationModel::OpenGL) {
        c.primary = clamp01(c.primary);
        c.secondary = clamp01(c.secondary);
    }
    return c;
}

/// The split colour's terms that need no light: the global ambient term in the primary colour,
/// and the emission in the primary colour (OpenGL: a GL_MODULATE texture modulates it) or, for
/// a pbr material, in the secondary one (glTF's emission is not the base colour's).
inline SplitColor unlit_terms(const LightingSettings& s, const scene::Material& m) {
    SplitColor c;
    c.primary = s.global_ambient * m.ambient;
    (m.pbr ? c.secondary : c.primary) += m.emission;
    return c;
}

inline SplitColor shade_split(const LightingSettings& s, const Vec3& p, const Vec3& n,
                              const Vec3& v, const scene::Material& m,
                              std::span<const PreparedLight> lights) {
    SplitColor c = unlit_terms(s, m);
    for (const PreparedLight& light : lights) {
        LightTerm t = light_term(s.model, p, n, v, m, light);
        c.primary += t.ambient + t.diffuse;
        c.secondary += t.specular;
    }
    return clamp_split(s.model, c);
}

/// shade_split with shadows: light i's ambient term always counts, its diffuse and specular
/// terms scaled by `visible(i, term)`, the fraction of the light that reaches p (a bool for a
/// ray tracer's shadow ray, a filtered shadow-map value for the rasterizer): the Whitted rule,
/// "diffuse and specular only where the light is visible, ambient always". `visible` is asked
/// only for the lights whose diffuse or specular term is non-zero, so a ray tracer traces no
/// shadow ray towards a light behind the surface. The equation is light_term's; only the sum
/// is masked.
template <class Visible>
inline SplitColor shade_split_shadowed(const LightingSettings& s, const Vec3& p, const Vec3& n,
                                       const Vec3& v, const scene::Material& m,
                                       std::span<const PreparedLight> lights, Visible&& visible) {
    SplitColor c = unlit_terms(s, m);
    for (size_t i = 0; i < lights.size(); ++i) {
        LightTerm t = light_term(s.model, p, n, v, m, lights[i]);
        c.primary += t.ambient;
        bool lit = t.diffuse != Color(0.0f) || t.specular != Color(0.0f);
        if (!lit) continue;
        // f = 1 (a tracer's visible light) scales exactly: x * 1 is x.
        const float f = static_cast<float>(visible(i, static_cast<const LightTerm&>(t)));
        if (f > 0.0f) {
            c.primary += f * t.diffuse;
            c.secondary += f * t.specular;
        }
    }
    return clamp_split(s.model, c);
}

/// shade_split's terms kept apart, for shading that scales each light by its visibility later
/// than it evaluates the model (vertex lighting with shadow maps: the visibility is a
/// fragment's). out[0]: the unlit terms and every light's ambient term; out[1 + i]: light i's
/// diffuse term (primary) and specular term (secondary). out.size() == lights.size() + 1.
inline void shade_split_apart(const LightingSettings& s, const Vec3& p, const Vec3& n,
                              const Vec3& v, const scene::Material& m,
                              std::span<const PreparedLight> lights, std::span<SplitColor> out) {
    out[0] = unlit_terms(s, m);
    for (size_t i = 0; i < lights.size(); ++i) {
        LightTerm t = light_term(s.model, p, n, v, m, lights[i]);
        out[0].primary += t.ambient;
        out[i + 1] = {t.diffuse, t.specular};
    }
}

/// The split colour of shade_split_apart's terms (interpolated or not), light i's scaled by
/// visible(i): shade_split_shadowed's sum. `visible` is asked only for non-zero terms.
template <class Visible>
inline SplitColor sum_apart(IlluminationModel model, std::span<const SplitColor> terms,
                            Visible&& visible) {
    SplitColor c = terms[0];
    for (size_t i = 1; i < terms.size(); ++i) {
        if (terms[i].primary == Color(0.0f) && terms[i].secondary == Color(0.0f)) continue;
        const float f = static_cast<float>(visible(i - 1));
        if (f > 0.0f) {
            c.primary += f * terms[i].primary;
            c.secondary += f * terms[i].secondary;
        }
    }
    return clamp_split(model, c);
}

/// shade_split_shadowed with a visibility mask: visible[i] for light i (visible.size() ==
/// lights.size()).
inline SplitColor shade_split_masked(const LightingSettings& s, const Vec3& p, const Vec3& n,
                                     const Vec3& v, const scene::Material& m,
                                     std::span<const PreparedLight> lights,
                                     std::span<const bool> visible) {
    return shade_split_shadowed(s, p, n, v, m, lights,
                                [&](size_t i, const LightTerm&) { return visible[i]; });
}

/// GL_MODULATE, then OpenGL's colour sum: primary * texel + secondary (clamped for `opengl`).
/// With a white texel this equals `shade` (for non-negative terms clamping each part first
/// changes nothing).
inline Color modulate(IlluminationModel model, const SplitColor& c, const Color& texel) {
    Color out = c.primary * texel + c.secondary;
    return model == IlluminationModel::OpenGL ? clamp01(out) : out;
}

/// The same evaluation as `shade`, keeping every term: what `illum explain` prints.
struct Breakdown {
    Color emission{0.0f};
    Color global_ambient{0.0f};  ///< global_ambient * ka
    std::vector<LightTerm> lights;
    Color unclamped{0.0f};  ///< the sum of all terms
    Color total{0.0f};      ///< what `shade` returns
};

Breakdown shade_explained(const LightingSettings& s, const Vec3& p, const Vec3& n, const Vec3& v,
                          const scene::Material& m, std::span<const PreparedLight> lights);

}  // namespace illum::shading
