// An orthonormal frame around a unit normal: local z = n. For BSDFs (local shading frame) and
// sampling warps.
#pragma once

#include "core/math.h"

#include <cmath>

namespace illum {

struct Frame {
    Vec3 s{1.0f, 0.0f, 0.0f};  ///< local x
    Vec3 t{0.0f, 1.0f, 0.0f};  ///< local y
    Vec3 n{0.0f, 0.0f, 1.0f};  ///< local z

    /// The frame with z = n (n unit length): Duff, Burgess, Christensen, Hery, Kensler, Liani,
    /// Villemin, "Building an Orthonormal Basis, Revisited", JCGT 6(1), 2017 (branchless, no
    /// singularity; right-handed: s x t = n).
    static Frame from_normal(const Vec3& n) {
        float sign = std::copysign(1.0f, n.z);
        float a = -1.0f / (sign + n.z);
        float b = n.x * n.y * a;
        Frame f;
        f.s = Vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
        f.t = Vec3(b, sign + n.y * n.y * a, -n.y);
        f.n = n;
        return f;
    }

    /// World -> local coordinates.
    Vec3 to_local(const Vec3& v) const { return {glm::dot(v, s), glm::dot(v, t), glm::dot(v, n)}; }
    /// Local -> world coordinates.
    Vec3 to_world(const Vec3& v) const { return v.x * s + v.y * t + v.z * n; }
};

}  // namespace illum
