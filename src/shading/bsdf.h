// Physically based BSDFs for the path tracer: pure values with eval / sample / pdf.
//
// Contract (every lobe and the Bsdf that combines them):
//   - Directions are in the LOCAL SHADING FRAME: z = the shading normal on the surface's FRONT
//     side (counter-clockwise winding), unit length, pointing AWAY from the surface (wo towards
//     the viewer, wi towards the light). Nothing is flipped towards the ray by the caller.
//   - eval(wo, wi) is the BSDF value f(wo, wi) WITHOUT the cosine factor |cos theta_i|.
//   - pdf(wo, wi) is the solid-angle density with which sample() produces wi (per steradian),
//     for the non-delta part; delta lobes have pdf 0 in eval/pdf.
//   - sample(wo, u_lobe, u) returns wi with f, pdf and the path weight f |cos theta_i| / pdf,
//     or nothing (a direction under the surface, a black BSDF). For a delta lobe (mirror,
//     dielectric) `delta` is set, pdf is the discrete probability of the choice and f is
//     defined so that weight = f |cos theta_i| / pdf.
//   - Opaque lobes (Lambert, Phong, Blinn-Phong, mirror) are TWO-SIDED: they reflect on the
//     side wo is on (z mirrored for wo.z < 0) and transmit nothing (f = 0 when wo and wi are on
//     opposite sides). The dielectric tells its sides apart: front = outside (index 1), back =
//     inside (index ior).
//   - Radiance transport (paths from the camera): refraction scales radiance by 1 / eta^2,
//     eta = n_t / n_i (Veach 1997, section 5.2: radiance is not symmetric across a refracting
//     boundary; the squeeze of the solid angle concentrates it).
//
// Lobes, as the lecture's material keeps its meaning (kd, ks, s):
//   Lambert         f = kd / pi                                          (albedo kd)
//   Phong           f = ks (s + 2) / (2 pi) cos^s(alpha),  alpha between wi and the mirror
//                   direction of wo: Lafortune and Willems 1994, "Using the modified Phong
//                   reflectance model for physically based rendering". Albedo ks at normal
//                   incidence and less elsewhere (part of the lobe falls under the horizon).
//   Blinn-Phong     f = ks (s + 2)(s + 4) / (8 pi (2^(-s/2) + s)) cos^s(theta_h), theta_h
//                   between the half vector and n: the exact normalisation for which the
//                   albedo at normal incidence is ks (F. Giesen, "Derivation of Phong and
//                   Blinn-Phong BRDF normalization factors", 2009); tested to be the largest
//                   albedo over all angles. (The common (s + 8) / (8 pi) approximates it.)
//   mirror          f = r delta(wi - reflect(wo)) / |cos theta_i|
//   dielectric      smooth boundary, exact unpolarised Fresnel F (shading/optics.h):
//                   reflect with probability F, refract (Snell) with 1 - F; tinted by t.
//   pbr             glTF's metallic-roughness BRDF (shading/pbr.h), for a material with
//                   `pbr` in place of the Lambert and glossy lobes.
//
// Sampling: pbr by visible GGX normals or the cosine (PbrLobe); Lambert by the cosine; Phong's lobe
// by cos^s(alpha) around the mirror direction (pdf (s + 1) / (2 pi) cos^s alpha); Blinn-Phong's by
// cos^s(theta_h) around n for the half vector (pdf_h (s + 1) / (2 pi) cos^s theta_h, pdf_wi = pdf_h
// / (4 wo.h)). A Bsdf picks one lobe with probability proportional to the lobe's weight (the mean
// of its colour's channels, an upper bound of its albedo) and, for the continuous lobes, returns
// the density of the whole mixture (one-sample MIS with the balance heuristic between diffuse and
// glossy sampling).
#pragma once

#include "core/color.h"
#include "core/enum_names.h"
#include "core/frame.h"
#include "core/math.h"
#include "core/warp.h"
#include "scene/material.h"
#include "scene/scene.h"
#include "shading/optics.h"
#include "shading/pbr.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

namespace illum::shading {

struct BsdfSample {
    Vec3 wi{0.0f, 0.0f, 1.0f};
    Color f{0.0f};       ///< BSDF value (delta lobes: weight * pdf / |cos theta_i|)
    float pdf = 0.0f;    ///< solid-angle pdf; delta lobes: the discrete probability
    Color weight{0.0f};  ///< f |cos theta_i| / pdf: what the path throughput is multiplied by
    bool delta = false;
    /// n_t / n_i of a refraction (1 otherwise): the path tracer divides the throughput by its
    /// square before Russian roulette, which should not see the radiance scaling.
    float eta = 1.0f;
};

/// The mean of a colour's channels: the weight by which lobes are chosen.
inline float channel_mean(const Color& c) { return (c.x + c.y + c.z) * (1.0f / 3.0f); }

/// Mirror direction of wo about the local z axis.
inline Vec3 mirror_local(const Vec3& wo) { return {-wo.x, -wo.y, wo.z}; }

/// Lambert: f = albedo / pi on wo's side.
struct LambertLobe {
    Color albedo{0.0f};

    Color eval(const Vec3& wo, const Vec3& wi) const {
        return wo.z * wi.z > 0.0f ? albedo * inv_pi : Color(0.0f);
    }
    float pdf(const Vec3& wo, const Vec3& wi) const {
        return wo.z * wi.z > 0.0f ? std::abs(wi.z) * inv_pi : 0.0f;
    }
    /// A cosine-distributed direction on wo's side (no value: see Bsdf::sample).
    Vec3 sample_direction(const Vec3& wo, Vec2 u) const {
        Vec3 wi = square_to_cosine_hemisphere(u);
        if (wo.z < 0.0f) wi.z = -wi.z;
        return wi;
    }
};

/// Lafortune and Willems' modified Phong lobe: ks (s + 2) / (2 pi) cos^s(alpha).
struct PhongLobe {
    Color ks{0.0f};
    float shininess = 0.0f;

    float normalization() const { return (shininess + 2.0f) * inv_two_pi; }
    static float cos_alpha(const Vec3& wo, const Vec3& wi) {
        return std::max(0.0f, glm::dot(mirror_local(wo), wi));
    }
    Color eval(const Vec3& wo, const Vec3& wi) const {
        if (wo.z * wi.z <= 0.0f) return Color(0.0f);
        return ks * (normalization() * std::pow(cos_alpha(wo, wi), shininess));
    }
    float pdf(const Vec3& wo, const Vec3& wi) const {
        if (wo.z * wi.z <= 0.0f) return 0.0f;
        return power_cosine_pdf(cos_alpha(wo, wi), shininess);
    }
    /// A direction around the mirror direction; may lie under the surface (then rejected).
    Vec3 sample_direction(const Vec3& wo, Vec2 u) const {
        Frame frame = Frame::from_normal(mirror_local(wo));
        return frame.to_world(square_to_power_cosine(u, shininess));
    }
};

/// The Blinn-Phong counterpart: ks (s + 2)(s + 4) / (8 pi (2^(-s/2) + s)) cos^s(theta_h).
struct BlinnPhongLobe {
    Color ks{0.0f};
    float shininess = 0.0f;

    float normalization() const {
        float s = shininess;
        return (s + 2.0f) * (s + 4.0f) / (8.0f * pi * (std::exp2(-0.5f * s) + s));
    }
    /// The half vector on wo's side (z >= 0 after mirroring wo.z < 0 up).
    static Vec3 half_vector(const Vec3& wo, const Vec3& wi) {
        Vec3 h = wo + wi;
        float len = glm::length(h);
        return len > 0.0f ? h / len : Vec3(0.0f, 0.0f, 1.0f);
    }
    Color eval(const Vec3& wo, const Vec3& wi) const {
        if (wo.z * wi.z <= 0.0f) return Color(0.0f);
        float cos_h = std::abs(half_vector(wo, wi).z);
        return ks * (normalization() * std::pow(cos_h, shininess));
    }
    float pdf(const Vec3& wo, const Vec3& wi) const {
        if (wo.z * wi.z <= 0.0f) return 0.0f;
        Vec3 h = half_vector(wo, wi);
        float wo_dot_h = glm::dot(wo, h);
        if (wo_dot_h <= 0.0f) return 0.0f;
        return power_cosine_pdf(std::abs(h.z), shininess) / (4.0f * wo_dot_h);
    }
    /// A direction reflected about a sampled half vector; may lie under the surface.
    Vec3 sample_direction(const Vec3& wo, Vec2 u) const {
        Vec3 h = square_to_power_cosine(u, shininess);
        if (wo.z < 0.0f) h.z = -h.z;
        return 2.0f * glm::dot(wo, h) * h - wo;  // reflect(-wo, h)
    }
};

/// glTF's metallic-roughness BRDF (shading/pbr.h), scaled by `weight`: its own diffuse and
/// GGX specular parts. Sampled as a mixture of visible GGX normals (Heitz 2018, "Sampling the
/// GGX Distribution of Visible Normals", JCGT 7(4)) and the cosine, chosen with the
/// probability specular_probability(wo), which pdf() reads too (one-sample MIS, balance).
struct PbrLobe {
    Color weight{1.0f};
    Color base{1.0f};
    float metallic = 1.0f;
    float alpha = 1.0f;  ///< roughness^2, >= min_pbr_alpha

    /// wo and wi mirrored to z > 0 when wo is on the back side (two-sided, as every opaque
    /// lobe); false when they are on opposite sides.
    static bool upper(Vec3& wo, Vec3& wi) {
        if (wo.z * wi.z <= 0.0f) return false;
        if (wo.z < 0.0f) {
            wo.z = -wo.z;
            wi.z = -wi.z;
        }
        return true;
    }
    Color eval(Vec3 wo, Vec3 wi) const {
        if (!upper(wo, wi)) return Color(0.0f);
        Vec3 h = glm::normalize(wo + wi);
        PbrTerms t = pbr_terms(alpha, metallic, wi.z, wo.z, h.z, glm::dot(wo, h));
        return weight * (base * t.a + Color(t.b));
    }
    /// The chance of sampling the specular part: its share of the albedo estimate at wo.
    float specular_probability(float cos_o) const {
        const float s = schlick_weight(cos_o);
        const float m = std::clamp(metallic, 0.0f, 1.0f);
        const float base_mean = std::max(0.0f, channel_mean(base));
        const float f_dielectric = dielectric_fresnel(s);
        const float specular = (1.0f - m) * f_dielectric + m * (base_mean + (1.0f - base_mean) * s);
        const float diffuse = (1.0f - m) * (1.0f - f_dielectric) * base_mean;
        return specular + diffuse > 0.0f ? specular / (specular + diffuse) : 1.0f;
    }
    /// The density of wi reflected about a visible normal h: G1(wo) D(h) / (4 wo.z).
    float specular_pdf(const Vec3& wo, const Vec3& h) const {
        return ggx_g1(alpha, wo.z) * ggx_d(alpha, h.z) / (4.0f * wo.z);
    }
    float pdf(Vec3 wo, Vec3 wi) const {
        if (!upper(wo, wi)) return 0.0f;
        const float p = specular_probability(wo.z);
        Vec3 h = glm::normalize(wo + wi);
        return p * specular_pdf(wo, h) + (1.0f - p) * wi.z * inv_pi;
    }
    /// u_choice picks the part (specular below specular_probability), u the direction; the
    /// result may lie under the surface (then rejected).
    Vec3 sample_direction(Vec3 wo, float u_choice, Vec2 u) const {
        const bool flip = wo.z < 0.0f;
        if (flip) wo.z = -wo.z;
        Vec3 wi;
        if (u_choice < specular_probability(wo.z)) {
            Vec3 h = sample_visible_normal(wo, u);
            wi = 2.0f * glm::dot(wo, h) * h - wo;
        } else {
            wi = square_to_cosine_hemisphere(u);
        }
        if (flip) wi.z = -wi.z;
        return wi;
    }
    /// Heitz 2018: a normal of the GGX distribution as seen from wo (wo.z > 0).
    Vec3 sample_visible_normal(const Vec3& wo, Vec2 u) const {
        // The view direction in the hemisphere configuration (alpha = 1).
        Vec3 vh = glm::normalize(Vec3(alpha * wo.x, alpha * wo.y, wo.z));
        float len2 = vh.x * vh.x + vh.y * vh.y;
        Vec3 t1 = len2 > 0.0f ? Vec3(-vh.y, vh.x, 0.0f) / std::sqrt(len2) : Vec3(1.0f, 0.0f, 0.0f);
        Vec3 t2 = glm::cross(vh, t1);
        // A point on the projected half disk.
        float r = std::sqrt(u.x);
        float phi = two_pi * u.y;
        float p1 = r * std::cos(phi), p2 = r * std::sin(phi);
        float s = 0.5f * (1.0f + vh.z);
        p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * p2;
        Vec3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2)) * vh;
        // Back to the ellipsoid configuration.
        return glm::normalize(Vec3(alpha * nh.x, alpha * nh.y, std::max(1e-7f, nh.z)));
    }
};

/// The glossy lobe a material's `model` gives (Pbr: the material's `pbr`, whatever the model).
enum class GlossyModel { None, Phong, BlinnPhong, Pbr };
inline constexpr EnumName<GlossyModel> glossy_model_names[] = {
    {"none", GlossyModel::None},
    {"phong", GlossyModel::Phong},
    {"blinn-phong", GlossyModel::BlinnPhong},
    {"pbr", GlossyModel::Pbr},
};
constexpr EnumTable<GlossyModel> names_of(GlossyModel) { return glossy_model_names; }
inline std::string to_string(GlossyModel value) { return std::string(enum_name(value)); }

/// A material's BSDF: a linear mixture of a Lambert lobe (kd), a glossy lobe (ks, s), a mirror
/// (r) and a smooth dielectric (t, ior), each weight a colour, with kd + ks + r + t <= 1 per
/// channel (from_material enforces it). Build it with the factories or from_material.
struct Bsdf {
    LambertLobe diffuse;
    GlossyModel glossy_model = GlossyModel::None;
    PhongLobe phong;
    BlinnPhongLobe blinn_phong;
    PbrLobe pbr;
    Color mirror{0.0f};        ///< perfect mirror reflectance
    Color transmission{0.0f};  ///< weight of the smooth dielectric
    float ior = 1.0f;          ///< inside (back side) over outside (front side)

    // Lobe selection probabilities (sum 1 unless the BSDF is black), set by finalize().
    float p_diffuse = 0.0f, p_glossy = 0.0f, p_mirror = 0.0f, p_dielectric = 0.0f;

    static Bsdf lambert(const Color& kd);
    static Bsdf phong_model(const Color& kd, const Color& ks, float shininess);
    static Bsdf blinn_phong_model(const Color& kd, const Color& ks, float shininess);
    /// glTF's metallic-roughness BRDF alone (weight 1).
    static Bsdf pbr_model(const Color& base, float metallic, float roughness);
    static Bsdf perfect_mirror(const Color& r);
    static Bsdf dielectric(float ior, const Color& tint = Color(1.0f));

    /// Computes the lobe selection probabilities from the weights; the factories and
    /// from_material call it, and so must anyone who changes the weights.
    Bsdf& finalize();

    /// The glossy lobe's albedo estimate (its weight when lobes are chosen).
    Color glossy_ks() const {
        return glossy_model == GlossyModel::Phong        ? phong.ks
               : glossy_model == GlossyModel::BlinnPhong ? blinn_phong.ks
               : glossy_model == GlossyModel::Pbr
                   ? pbr.weight * pbr_albedo_estimate(pbr.base, pbr.metallic)
                   : Color(0.0f);
    }
    bool has_continuous() const { return p_diffuse + p_glossy > 0.0f; }
    bool has_delta() const { return p_mirror + p_dielectric > 0.0f; }
    bool is_black() const { return !has_continuous() && !has_delta(); }

    /// The continuous lobes' value (no cosine).
    Color eval(const Vec3& wo, const Vec3& wi) const {
        Color f = p_diffuse > 0.0f ? diffuse.eval(wo, wi) : Color(0.0f);
        if (glossy_model == GlossyModel::Phong) f += phong.eval(wo, wi);
        if (glossy_model == GlossyModel::BlinnPhong) f += blinn_phong.eval(wo, wi);
        if (glossy_model == GlossyModel::Pbr) f += pbr.eval(wo, wi);
        return f;
    }
    /// The density with which sample() produces wi through a continuous lobe. It integrates
    /// to p_diffuse + p_glossy (less where the glossy lobe falls under the surface).
    float pdf(const Vec3& wo, const Vec3& wi) const {
        float p = p_diffuse > 0.0f ? p_diffuse * diffuse.pdf(wo, wi) : 0.0f;
        if (glossy_model == GlossyModel::Phong) p += p_glossy * phong.pdf(wo, wi);
        if (glossy_model == GlossyModel::BlinnPhong) p += p_glossy * blinn_phong.pdf(wo, wi);
        if (glossy_model == GlossyModel::Pbr) p += p_glossy * pbr.pdf(wo, wi);
        return p;
    }

    /// One sampled direction: u_lobe chooses the lobe (and, rescaled, the dielectric's
    /// reflection or refraction), u the direction.
    std::optional<BsdfSample> sample(const Vec3& wo, float u_lobe, Vec2 u) const {
        if (wo.z == 0.0f) return std::nullopt;
        float x = u_lobe;
        if (x < p_mirror) {
            BsdfSample s;
            s.wi = mirror_local(wo);
            s.delta = true;
            s.pdf = p_mirror;
            s.weight = mirror / p_mirror;
            s.f = mirror / std::abs(s.wi.z);
            return s;
        }
        x -= p_mirror;
        if (x < p_dielectric) return sample_dielectric(wo, x / p_dielectric);
        x -= p_dielectric;
        if (p_diffuse == 1.0f) {
            // Lambert alone (the commonest material): f = kd / pi and pdf = cos / pi, so the
            // weight f cos / pdf is kd itself.
            Vec3 wi = diffuse.sample_direction(wo, u);
            BsdfSample s;
            s.wi = wi;
            s.pdf = std::abs(wi.z) * inv_pi;
            if (!(s.pdf > 0.0f)) return std::nullopt;
            s.f = diffuse.albedo * inv_pi;
            s.weight = diffuse.albedo;
            return s;
        }
        float p_continuous = p_diffuse + p_glossy;
        if (p_continuous <= 0.0f) return std::nullopt;
        // x in [0, p_continuous): diffuse below p_diffuse, else glossy.
        Vec3 wi =
            x < p_diffuse || glossy_model == GlossyModel::None ? diffuse.sample_direction(wo, u)
            : glossy_model == GlossyModel::Phong               ? phong.sample_direction(wo, u)
            : glossy_model == GlossyModel::Pbr
                // The rest of the lobe choice, stretched to [0, 1), picks pbr's part.
                ? pbr.sample_direction(wo, std::min((x - p_diffuse) / p_glossy, 0x1.fffffep-1f), u)
                : blinn_phong.sample_direction(wo, u);
        if (wi.z * wo.z <= 0.0f) return std::nullopt;  // under the surface: no contribution
        BsdfSample s;
        s.wi = wi;
        s.pdf = pdf(wo, wi);
        if (!(s.pdf > 0.0f)) return std::nullopt;
        s.f = eval(wo, wi);
        s.weight = s.f * (std::abs(wi.z) / s.pdf);
        return s;
    }

private:
    std::optional<BsdfSample> sample_dielectric(const Vec3& wo, float u) const {
        bool outside = wo.z > 0.0f;
        float eta = outside ? ior : 1.0f / ior;  // n_t / n_i
        Vec3 n = outside ? Vec3(0.0f, 0.0f, 1.0f) : Vec3(0.0f, 0.0f, -1.0f);
        float f_r = fresnel_dielectric(std::abs(wo.z), eta);
        BsdfSample s;
        s.delta = true;
        if (u < f_r) {
            s.wi = mirror_local(wo);
            s.pdf = p_dielectric * f_r;
            s.weight = transmission / p_dielectric;
        } else {
            std::optional<Vec3> t = refract(-wo, n, eta);
            if (!t) return std::nullopt;  // rounding at the critical angle
            s.wi = *t;
            s.pdf = p_dielectric * (1.0f - f_r);
            s.weight = transmission / (p_dielectric * eta * eta);
            s.eta = eta;
        }
        s.f = s.weight * s.pdf / std::abs(s.wi.z);
        return s;
    }
};

/// How a scene material becomes a BSDF (docs/path-tracing.md):
///   kd = diffuse x texel (the texture modulates kd only), ks = specular, s = shininess,
///   the glossy lobe by `model`: phong -> Phong, blinn-phong and opengl -> Blinn-Phong,
///   lambert -> none (ks ignored); mirror = reflectivity; dielectric weight = transmission
///   with index ior. Energy: where kd + ks + r + t exceeds 1 in some channel, all four are
///   divided by the largest channel sum (the ratios and hue of the lobes are kept). ambient,
///   emission (a light, see trace/lights.h) and opacity are not part of the BSDF.
Bsdf bsdf_from_material(const scene::Material& material, scene::IlluminationModel model,
                        const Color& texel = Color(1.0f));

}  // namespace illum::shading
