#include "shading/illumination.h"

namespace illum::shading {

PreparedLight prepare_light(const scene::Light& light) {
    PreparedLight p;
    p.directional = light.position.w == 0.0f;
    Vec3 xyz(light.position);
    // GL_POSITION is homogeneous: (x, y, z, w) with w != 0 is the point xyz / w.
    p.position = p.directional ? glm::normalize(xyz) : xyz / light.position.w;
    p.ambient = light.ambient;
    p.diffuse = light.diffuse;
    p.specular = light.specular;
    p.attenuation = light.attenuation;
    p.attenuated = light.attenuation != Vec3(1.0f, 0.0f, 0.0f);
    p.spot = light.spot_cutoff != 180.0f;
    p.spot_direction = glm::normalize(light.spot_direction);
    p.spot_exponent = light.spot_exponent;
    p.cos_cutoff = std::cos(radians(light.spot_cutoff));
    return p;
}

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
