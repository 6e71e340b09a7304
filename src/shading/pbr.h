// glTF 2.0's metallic-roughness BRDF (the glTF 2.0 specification, Appendix B): the one place
// its equation lives. The local model (illumination.h: rasterizer, `illum explain`, Whitted),
// the viewer's GLSL (lighting.glsl, kept in step) and the path tracer's lobe (bsdf.h) read it.
//
// With alpha = roughness^2, h the half vector of v and l, and S = (1 - |v.h|)^5:
//   D = alpha^2 / (pi ((n.h)^2 (alpha^2 - 1) + 1)^2)                 Trowbridge-Reitz / GGX
//   V = 1 / (2 (n.l sqrt((n.v)^2 (1 - alpha^2) + alpha^2)
//               + n.v sqrt((n.l)^2 (1 - alpha^2) + alpha^2)))        Smith, height-correlated
//   specular_brdf = D V
//   dielectric    = mix(base / pi, specular_brdf, F_d),  F_d = 0.04 + 0.96 S  (Schlick, ior 1.5)
//   metal         = specular_brdf (base + (1 - base) S)               (Schlick, f0 = base)
//   f             = mix(dielectric, metal, metallic)
// which is affine in the base colour, f = base * a + b with the scalars
//   a = (1 - metallic)(1 - F_d) / pi + metallic (1 - S) D V
//   b = ((1 - metallic) F_d + metallic S) D V
// so that a base colour texture modulates `a` exactly as OpenGL's GL_MODULATE modulates the
// primary colour, and `b` adds after it as the separate specular colour.
//
// alpha is kept >= min_pbr_alpha: roughness 0 would make D a delta that no light sample hits.
#pragma once

#include "core/color.h"
#include "core/math.h"
#include "core/warp.h"

#include <algorithm>
#include <cmath>

namespace illum::shading {

/// The smallest alpha (= roughness^2) the BRDF is evaluated with: roughness ~0.03.
inline constexpr float min_pbr_alpha = 1e-3f;

inline float pbr_alpha(float roughness) {
    float r = std::clamp(roughness, 0.0f, 1.0f);
    return std::max(r * r, min_pbr_alpha);
}

/// GGX normal distribution D(h) for cos_h = n.h.
inline float ggx_d(float alpha, float cos_h) {
    float a2 = alpha * alpha;
    float d = cos_h * cos_h * (a2 - 1.0f) + 1.0f;
    return a2 / (pi * d * d);
}

/// Smith's height-correlated visibility V = G2 / (4 n.l n.v) for n.l, n.v > 0.
inline float ggx_visibility(float alpha, float n_dot_l, float n_dot_v) {
    float a2 = alpha * alpha;
    float gv = n_dot_l * std::sqrt(n_dot_v * n_dot_v * (1.0f - a2) + a2);
    float gl = n_dot_v * std::sqrt(n_dot_l * n_dot_l * (1.0f - a2) + a2);
    float sum = gv + gl;
    return sum > 0.0f ? 0.5f / sum : 0.0f;
}

/// Smith's masking G1 for a direction with cos theta = c > 0 (the visible-normal pdf's factor).
inline float ggx_g1(float alpha, float c) {
    float a2 = alpha * alpha;
    return 2.0f * c / (c + std::sqrt(a2 + (1.0f - a2) * c * c));
}

/// Schlick's weight (1 - |v.h|)^5.
inline float schlick_weight(float v_dot_h) {
    float m = std::clamp(1.0f - std::abs(v_dot_h), 0.0f, 1.0f);
    float m2 = m * m;
    return m2 * m2 * m;
}

/// The dielectric's Fresnel reflectance F_d = 0.04 + 0.96 S (Schlick, ior 1.5) for S =
/// schlick_weight.
inline float dielectric_fresnel(float s) { return 0.04f + 0.96f * s; }

/// The BRDF's parts at one pair of directions: f = base * a + b (see the top of this file).
struct PbrTerms {
    float d = 0.0f;  ///< D(h)
    float v = 0.0f;  ///< V(l, v)
    float s = 0.0f;  ///< Schlick's (1 - |v.h|)^5
    float a = 0.0f;  ///< the factor of the base colour
    float b = 0.0f;  ///< the part the base colour does not multiply
};

/// The terms for n.l, n.v > 0 (callers return 0 otherwise), n.h and v.h.
inline PbrTerms pbr_terms(float alpha, float metallic, float n_dot_l, float n_dot_v, float n_dot_h,
                          float v_dot_h) {
    PbrTerms t;
    t.d = ggx_d(alpha, n_dot_h);
    t.v = ggx_visibility(alpha, n_dot_l, n_dot_v);
    t.s = schlick_weight(v_dot_h);
    const float m = std::clamp(metallic, 0.0f, 1.0f);
    const float f_dielectric = dielectric_fresnel(t.s);
    const float dv = t.d * t.v;
    t.a = (1.0f - m) * (1.0f - f_dielectric) * inv_pi + m * (1.0f - t.s) * dv;
    t.b = ((1.0f - m) * f_dielectric + m * t.s) * dv;
    return t;
}

/// An estimate of the BRDF's albedo (for choosing lobes, and the feature buffers): the
/// dielectric's diffuse 0.96 base plus its 0.04, or the metal's base, mixed by metallic.
inline Color pbr_albedo_estimate(const Color& base, float metallic) {
    const float m = std::clamp(metallic, 0.0f, 1.0f);
    return glm::max((1.0f - m) * (0.96f * base + Color(0.04f)) + m * base, Color(0.04f));
}

}  // namespace illum::shading
