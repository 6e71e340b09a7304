// Warps from the unit square to the domains Monte Carlo integration samples, each with its
// density. Area-preserving (or smooth) maps, so stratified input stays stratified.
#pragma once

#include "core/math.h"

#include <algorithm>
#include <cmath>

namespace illum {

inline constexpr float two_pi = 2.0f * pi;
inline constexpr float inv_two_pi = 1.0f / two_pi;
inline constexpr float inv_four_pi = 1.0f / (4.0f * pi);

/// sin and cos of an angle in [-pi/4, pi/4], by their Taylor series to the x^9 and x^8 terms
/// (truncation below 2.5e-8, under float rounding; tested against std::sin and std::cos): a
/// few multiply-adds instead of a libm call in the hot sampling warps.
inline Vec2 sin_cos_quarter(float x) {
    float x2 = x * x;
    float s =
        x * (1.0f + x2 * (-1.0f / 6.0f +
                          x2 * (1.0f / 120.0f + x2 * (-1.0f / 5040.0f + x2 * (1.0f / 362880.0f)))));
    float c =
        1.0f + x2 * (-0.5f + x2 * (1.0f / 24.0f + x2 * (-1.0f / 720.0f + x2 * (1.0f / 40320.0f))));
    return {s, c};
}

/// Shirley and Chiu's concentric map, square [0, 1)^2 -> unit disk, area-preserving.
inline Vec2 square_to_concentric_disk(Vec2 u) {
    float x = 2.0f * u.x - 1.0f;
    float y = 2.0f * u.y - 1.0f;
    if (x == 0.0f && y == 0.0f) return {0.0f, 0.0f};
    // phi = pi/4 * y/x in the wedges around the x axis, pi/2 - pi/4 * x/y around the y axis;
    // either way the angle handed to sin_cos_quarter lies in [-pi/4, pi/4].
    if (std::abs(x) > std::abs(y)) {
        Vec2 sc = sin_cos_quarter((pi / 4.0f) * (y / x));
        return {x * sc.y, x * sc.x};
    }
    Vec2 sc = sin_cos_quarter((pi / 4.0f) * (x / y));
    return {y * sc.x, y * sc.y};
}

/// Cosine-weighted hemisphere around +z (Malley's method): pdf = cos(theta) / pi.
inline Vec3 square_to_cosine_hemisphere(Vec2 u) {
    Vec2 d = square_to_concentric_disk(u);
    float z = std::sqrt(std::max(0.0f, 1.0f - d.x * d.x - d.y * d.y));
    return {d.x, d.y, z};
}
inline float cosine_hemisphere_pdf(float cos_theta) { return std::max(0.0f, cos_theta) * inv_pi; }

/// Uniform on the unit sphere: pdf = 1 / (4 pi).
inline Vec3 square_to_uniform_sphere(Vec2 u) {
    float z = 1.0f - 2.0f * u.x;
    float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    float phi = two_pi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

/// Directions around +z with density (s + 1) / (2 pi) cos^s(theta) over the hemisphere: the
/// Phong lobe's importance sampling, cos(theta) = u.x^(1 / (s + 1)).
inline Vec3 square_to_power_cosine(Vec2 u, float s) {
    float cos_theta = std::pow(u.x, 1.0f / (s + 1.0f));
    float sin_theta = std::sqrt(std::max(0.0f, 1.0f - cos_theta * cos_theta));
    float phi = two_pi * u.y;
    return {sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta};
}
inline float power_cosine_pdf(float cos_theta, float s) {
    return cos_theta > 0.0f ? (s + 1.0f) * inv_two_pi * std::pow(cos_theta, s) : 0.0f;
}

/// Uniform on a triangle, as barycentric weights (b0, b1) of its first two corners (Heitz 2019,
/// "A Low-Distortion Map Between Triangle and Square": area-preserving, keeps stratification).
inline Vec2 square_to_uniform_triangle(Vec2 u) {
    float b0, b1;
    if (u.y > u.x) {
        b0 = u.x / 2.0f;
        b1 = u.y - b0;
    } else {
        b1 = u.y / 2.0f;
        b0 = u.x - b1;
    }
    return {b0, b1};
}

}  // namespace illum
