// Rays and robust ray origins.
//
// API stability: this header is shared by the Whitted ray tracer and the path tracer. Additions
// are fine; any change to an existing declaration is announced here first.
#pragma once

#include "core/math.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace illum {

/// A ray origin + t direction for t in [tmin, tmax]. `direction` need not be unit length (t is
/// then in units of |direction|), but every renderer in illum passes unit directions, so that t
/// is a distance.
struct Ray {
    Vec3 origin{0.0f};
    Vec3 direction{0.0f, 0.0f, -1.0f};
    float tmin = 0.0f;
    float tmax = std::numeric_limits<float>::infinity();

    Vec3 at(float t) const { return origin + t * direction; }
};

namespace detail {
/// Wächter and Binder's constants (Ray Tracing Gems, ch. 6): below `offset_origin_threshold` in
/// a coordinate, float spacing is so fine that an absolute offset `offset_float_scale` * n is
/// used; above, `offset_int_scale` * n units in the last place (256 ulp along a unit normal).
inline constexpr float offset_origin_threshold = 1.0f / 32.0f;
inline constexpr float offset_float_scale = 1.0f / 65536.0f;
inline constexpr float offset_int_scale = 256.0f;

inline float offset_coordinate(float p, float n) {
    // Step the float's bit pattern: the step is a fixed number of ulps whatever the magnitude,
    // so the offset scales with the coordinate (and with its rounding error). Adding to the
    // magnitude's bits moves away from zero, hence the sign flip for negative p.
    // Unsigned arithmetic: wraps instead of overflowing for NaN or infinite input.
    auto of_i = static_cast<int32_t>(offset_int_scale * n);
    auto step = static_cast<uint32_t>(p < 0.0f ? -of_i : of_i);
    float p_i = std::bit_cast<float>(std::bit_cast<uint32_t>(p) + step);
    return std::fabs(p) < offset_origin_threshold ? p + offset_float_scale * n : p_i;
}
}  // namespace detail

/// A ray origin near the surface point `p` that cannot hit the same surface again
/// (self-intersection, "shadow acne"), whatever the scene's scale: Wächter and Binder, "A Fast
/// and Robust Method for Avoiding Self-Intersection", Ray Tracing Gems (2019), ch. 6. The point
/// is moved along the unit geometric normal, turned to the side that `direction` leaves through
/// (so reflected rays start above and refracted/transmitted rays below the surface), by 256 ulps
/// of each coordinate, or by 2^-16 in a coordinate closer than 1/32 to zero.
///
/// `p` should be computed accurately (barycentric interpolation of the vertices, or an analytic
/// surface point reprojected onto the surface), not as origin + t * direction: the offset covers
/// the error of a few ulps, not that of a long ray. Use the result with tmin = 0.
inline Vec3 offset_ray_origin(const Vec3& p, const Vec3& geometric_normal, const Vec3& direction) {
    Vec3 n = glm::dot(geometric_normal, direction) < 0.0f ? -geometric_normal : geometric_normal;
    return {detail::offset_coordinate(p.x, n.x), detail::offset_coordinate(p.y, n.y),
            detail::offset_coordinate(p.z, n.z)};
}

}  // namespace illum
