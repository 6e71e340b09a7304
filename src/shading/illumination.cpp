#include "shading/illumination.h"

namespace illum::shading {

std::vector<PreparedLight> prepare_lights(std::span<const scene::Light> lights) {
    std::vector<PreparedLight> out;
    out.reserve(lights.size());
    for (const scene::Light& l : lights) out.push_back(prepare_light(l));
    return out;
}

Breakdown shade_explained(const LightingSettings& s, const Vec3& p, const Vec3& n, const Vec3& v,
                          const scene::Material& m, std::span<const PreparedLight> lights) {
    Breakdown b;
    b.emission = m.emission;
    b.global_ambient = s.global_ambient * m.ambient;
    b.unclamped = b.emission + b.global_ambient;
    for (const PreparedLight& light : lights) {
        b.lights.push_back(light_term(s.model, p, n, v, m, light));
        b.unclamped += b.lights.back().sum();
    }
    b.total = s.model == IlluminationModel::OpenGL ? clamp01(b.unclamped) : b.unclamped;
    return b;
}

}  // namespace illum::shading
