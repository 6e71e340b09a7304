// Vector math for illum: GLM with the GLSL/OpenGL conventions the lecture and the viewer use.
#pragma once

// GLM's own switch (not an illum macro): plain x, y, z, w members, simpler in a debugger.
#define GLM_FORCE_XYZW_ONLY  // NOLINT(readability-identifier-naming)
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <string>

namespace illum {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using Vec4 = glm::vec4;
using Mat3 = glm::mat3;
using Mat4 = glm::mat4;
using DVec3 = glm::dvec3;

inline constexpr float pi = 3.14159265358979323846f;
inline constexpr float inv_pi = 1.0f / pi;

inline float radians(float degrees) { return degrees * (pi / 180.0f); }
inline float degrees(float radians) { return radians * (180.0f / pi); }

/// True when every component is a finite number (no NaN, no infinity).
inline bool is_finite(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
inline bool is_finite(const Vec4& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

std::string to_string(const Vec2& v);
std::string to_string(const Vec3& v);
std::string to_string(const Vec4& v);
std::string to_string(const Mat4& m);

}  // namespace illum
