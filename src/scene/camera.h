// The camera: gluLookAt + gluPerspective / glOrtho, as OpenGL defines them.
#pragma once

#include "core/enum_names.h"
#include "core/math.h"
#include "core/source_loc.h"

#include <string>

namespace illum::scene {

enum class Projection { Perspective, Orthographic };
inline constexpr EnumName<Projection> projection_names[] = {
    {"perspective", Projection::Perspective},
    {"orthographic", Projection::Orthographic},
};
constexpr EnumTable<Projection> names_of(Projection) { return projection_names; }
inline std::string to_string(Projection value) { return std::string(enum_name(value)); }

struct Camera {
    Vec3 eye{0.0f, 0.0f, 5.0f};
    Vec3 target{0.0f, 0.0f, 0.0f};
    Vec3 up{0.0f, 1.0f, 0.0f};
    float fov = 45.0f;   ///< vertical field of view in degrees, in (0, 180); perspective only
    float near = 0.1f;   ///< > 0
    float far = 100.0f;  ///< > near
    Projection projection = Projection::Perspective;
    /// Orthographic only: the height of the view volume in world units (width = height * aspect).
    float ortho_height = 2.0f;
    SourceLoc loc;

    /// gluLookAt(eye, target, up): world -> eye space, camera looking down -z.
    Mat4 view_from_world() const;
    /// gluPerspective(fov, aspect, near, far), or glOrtho over ortho_height x aspect.
    Mat4 clip_from_view(float aspect) const;
    /// Unit vector from the target towards the eye: OpenGL's infinite viewer (0, 0, 1) in eye
    /// space, expressed in world space.
    Vec3 backward() const;
    std::string to_string() const;
};

}  // namespace illum::scene
