// Geometric optics at a smooth surface: mirror reflection, refraction by Snell's law and the
// exact dielectric Fresnel reflectance. The one place these formulas live: the Whitted ray
// tracer and the path tracer's dielectric BSDF both call them.
//
// Conventions (every function):
//   - d is the unit direction of the INCOMING ray (pointing towards the surface);
//   - n is the unit normal on the side the ray comes from (dot(d, n) <= 0);
//   - eta = n_t / n_i, the index of the side the ray enters over the side it comes from
//     (1.5 for air -> glass, 1 / 1.5 for glass -> air);
//   - cos_i = dot(-d, n) in [0, 1], the cosine of the angle of incidence.
#pragma once

#include "core/math.h"

#include <cmath>
#include <optional>

namespace illum::shading {

/// Mirror reflection of the incoming direction: r = d - 2 (d.n) n (unit if d and n are).
inline Vec3 reflect(const Vec3& d, const Vec3& n) { return d - 2.0f * glm::dot(d, n) * n; }

/// The Fresnel reflectances of the two polarisations at a smooth dielectric boundary.
struct FresnelTerms {
    float rs = 1.0f;  ///< s (perpendicular) polarisation: ((n_i cos_i - n_t cos_t) / (n_i cos_i +
                      ///< n_t cos_t))^2
    float rp =
        1.0f;  ///< p (parallel) polarisation: ((n_t cos_i - n_i cos_t) / (n_t cos_i + n_i cos_t))^2
    float cos_t = 0.0f;  ///< cosine of the refraction angle; 0 under total internal reflection
    bool total_internal_reflection = true;

    /// Unpolarised reflectance: the mean of the two.
    float unpolarised() const { return 0.5f * (rs + rp); }
};

/// Fresnel's equations for a smooth dielectric boundary (no absorption). With
/// sin_t^2 = (1 - cos_i^2) / eta^2 >= 1 (total internal reflection) both reflectances are 1.
inline FresnelTerms fresnel_dielectric_terms(float cos_i, float eta) {
    cos_i = glm::clamp(cos_i, 0.0f, 1.0f);
    FresnelTerms f;
    float sin2_t = (1.0f - cos_i * cos_i) / (eta * eta);  // Snell: sin_t = sin_i / eta
    if (sin2_t >= 1.0f) return f;
    f.total_internal_reflection = false;
    f.cos_t = std::sqrt(1.0f - sin2_t);
    // Divided through by n_i: n_t / n_i = eta.
    float rs = (cos_i - eta * f.cos_t) / (cos_i + eta * f.cos_t);
    float rp = (eta * cos_i - f.cos_t) / (eta * cos_i + f.cos_t);
    f.rs = rs * rs;
    f.rp = rp * rp;
    return f;
}

/// The exact unpolarised Fresnel reflectance F = (Rs + Rp) / 2 of a smooth dielectric boundary;
/// 1 under total internal reflection. Equal to the closed form F = 1/2 (g - c)^2 / (g + c)^2
/// (1 + (c (g + c) - 1)^2 / (c (g - c) + 1)^2), c = cos_i, g = sqrt(eta^2 + c^2 - 1) (Cook and
/// Torrance 1982; ../shared/scenes/whitted/whitted.json). Normal incidence: ((eta - 1) /
/// (eta + 1))^2, 0.04 for eta = 1.5.
inline float fresnel_dielectric(float cos_i, float eta) {
    return fresnel_dielectric_terms(cos_i, eta).unpolarised();
}

/// The refracted direction by Snell's law n_i sin_i = n_t sin_t (Heckbert's vector form):
/// t = d / eta + (cos_i / eta - cos_t) n, unit length; nothing under total internal reflection.
inline std::optional<Vec3> refract(const Vec3& d, const Vec3& n, float eta) {
    float cos_i = glm::clamp(-glm::dot(d, n), 0.0f, 1.0f);
    float inv_eta = 1.0f / eta;
    float sin2_t = inv_eta * inv_eta * (1.0f - cos_i * cos_i);
    if (sin2_t >= 1.0f) return std::nullopt;
    float cos_t = std::sqrt(1.0f - sin2_t);
    return glm::normalize(inv_eta * d + (inv_eta * cos_i - cos_t) * n);
}

}  // namespace illum::shading
