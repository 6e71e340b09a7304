#include "scene/camera.h"

#include <fmt/format.h>

namespace illum::scene {

Mat4 Camera::view_from_world() const { return glm::lookAt(eye, target, up); }

Mat4 Camera::clip_from_view(float aspect) const {
    if (projection == Projection::Orthographic) {
        float half_h = 0.5f * ortho_height;
        float half_w = half_h * aspect;
        return glm::ortho(-half_w, half_w, -half_h, half_h, near, far);
    }
    return glm::perspective(radians(fov), aspect, near, far);
}

Vec3 Camera::backward() const { return glm::normalize(eye - target); }

std::string Camera::to_string() const {
    return fmt::format(
        "Camera{{eye={} target={} up={} fov={:g} near={:g} far={:g} projection={} "
        "ortho_height={:g}}}",
        illum::to_string(eye), illum::to_string(target), illum::to_string(up), fov, near, far,
        scene::to_string(projection), ortho_height);
}

}  // namespace illum::scene
