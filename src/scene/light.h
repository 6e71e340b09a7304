// A light with OpenGL's fields, names and defaults (OpenGL 2.1, section 2.14.1, table 2.10).
//
// OpenGL has one light record whose kind follows from its values: w = 0 in `position` makes a
// directional light, spot_cutoff != 180 makes a spot. We keep that single record rather than a
// variant because the fixed-function equation treats all kinds in one formula (a w = 0 light can
// be a spot too); `kind()` names the case for messages and for `illum explain`.
#pragma once

#include "core/color.h"
#include "core/enum_names.h"
#include "core/math.h"
#include "core/source_loc.h"

#include <string>

namespace illum::scene {

enum class LightKind { Point, Directional, Spot };
inline constexpr EnumName<LightKind> light_kind_names[] = {
    {"point", LightKind::Point},
    {"directional", LightKind::Directional},
    {"spot", LightKind::Spot},
};
constexpr EnumTable<LightKind> names_of(LightKind) { return light_kind_names; }
inline std::string to_string(LightKind value) { return std::string(enum_name(value)); }

struct Light {
    /// World space. w = 1: point light at xyz; w = 0: directional light shining from
    /// direction xyz (towards -xyz), as GL_POSITION. Other w: the point xyz / w.
    Vec4 position{0.0f, 0.0f, 1.0f, 0.0f};
    Color ambient{0.0f};   ///< La
    Color diffuse{1.0f};   ///< Ld
    Color specular{1.0f};  ///< Ls
    /// [constant, linear, quadratic]: f_att = 1 / (kc + kl d + kq d^2), for w != 0 lights only.
    Vec3 attenuation{1.0f, 0.0f, 0.0f};
    Vec3 spot_direction{0.0f, 0.0f, -1.0f};  ///< world space; normalised when used
    float spot_exponent = 0.0f;              ///< [0, 128]
    float spot_cutoff = 180.0f;              ///< degrees: [0, 90], or 180 = not a spot
    /// Degrees, [0, spot_cutoff], or < 0 = not given (OpenGL's c^spot_exponent). Given: the
    /// smooth falloff of glTF's KHR_lights_punctual in place of the exponent, 1 inside this
    /// inner cone and ((c - cos cutoff) / (cos inner - cos cutoff))^2 out to the cut-off.
    float spot_inner_cutoff = -1.0f;
    std::string name;  ///< optional, for messages and `explain`
    SourceLoc loc;

    bool is_directional() const { return position.w == 0.0f; }
    bool is_spot() const { return spot_cutoff != 180.0f; }
    bool has_smooth_spot() const { return is_spot() && spot_inner_cutoff >= 0.0f; }
    LightKind kind() const {
        if (is_spot()) return LightKind::Spot;
        return is_directional() ? LightKind::Directional : LightKind::Point;
    }
    std::string to_string() const;
};

}  // namespace illum::scene
