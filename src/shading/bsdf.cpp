#include "shading/bsdf.h"

#include <algorithm>

namespace illum::shading {

Bsdf& Bsdf::finalize() {
    Color ks = glossy_ks();
    float w_d = std::max(0.0f, channel_mean(diffuse.albedo));
    float w_g = glossy_model == GlossyModel::None ? 0.0f : std::max(0.0f, channel_mean(ks));
    float w_m = std::max(0.0f, channel_mean(mirror));
    float w_t = std::max(0.0f, channel_mean(transmission));
    float total = w_d + w_g + w_m + w_t;
    if (!(total > 0.0f)) {
        p_diffuse = p_glossy = p_mirror = p_dielectric = 0.0f;
        return *this;
    }
    p_diffuse = w_d / total;
    p_glossy = w_g / total;
    p_mirror = w_m / total;
    p_dielectric = w_t / total;
    return *this;
}

Bsdf Bsdf::lambert(const Color& kd) {
    Bsdf b;
    b.diffuse.albedo = kd;
    return b.finalize();
}

Bsdf Bsdf::phong_model(const Color& kd, const Color& ks, float shininess) {
    Bsdf b;
    b.diffuse.albedo = kd;
    b.glossy_model = GlossyModel::Phong;
    b.phong = {ks, shininess};
    return b.finalize();
}

Bsdf Bsdf::blinn_phong_model(const Color& kd, const Color& ks, float shininess) {
    Bsdf b;
    b.diffuse.albedo = kd;
    b.glossy_model = GlossyModel::BlinnPhong;
    b.blinn_phong = {ks, shininess};
    return b.finalize();
}

Bsdf Bsdf::pbr_model(const Color& base, float metallic, float roughness) {
    Bsdf b;
    b.glossy_model = GlossyModel::Pbr;
    b.pbr = {Color(1.0f), base, metallic, pbr_alpha(roughness)};
    return b.finalize();
}

Bsdf Bsdf::perfect_mirror(const Color& r) {
    Bsdf b;
    b.mirror = r;
    return b.finalize();
}

Bsdf Bsdf::dielectric(float ior, const Color& tint) {
    Bsdf b;
    b.transmission = tint;
    b.ior = ior;
    return b.finalize();
}

Bsdf bsdf_from_material(const scene::Material& m, scene::IlluminationModel model,
                        const Color& texel) {
    if (m.pbr) {
        // The mirror and the dielectric first; the glTF BRDF takes what they leave.
        Color r = glm::max(m.reflectivity, Color(0.0f));
        Color t = glm::max(m.transmission, Color(0.0f));
        Color sum = r + t;
        float largest = std::max({sum.x, sum.y, sum.z});
        if (largest > 1.0f) {
            r /= largest;
            t /= largest;
        }
        Bsdf b;
        b.glossy_model = GlossyModel::Pbr;
        b.pbr = {glm::max(Color(1.0f) - r - t, Color(0.0f)),
                 glm::clamp(m.pbr->base_color * texel, Color(0.0f), Color(1.0f)),
                 std::clamp(m.pbr->metallic, 0.0f, 1.0f), pbr_alpha(m.pbr->roughness)};
        b.mirror = r;
        b.transmission = t;
        b.ior = m.ior > 0.0f ? m.ior : 1.0f;
        return b.finalize();
    }
    Color kd = glm::max(m.diffuse * texel, Color(0.0f));
    Color ks = glm::max(m.specular, Color(0.0f));
    Color r = glm::max(m.reflectivity, Color(0.0f));
    Color t = glm::max(m.transmission, Color(0.0f));
    GlossyModel glossy = GlossyModel::None;
    switch (model) {
        case scene::IlluminationModel::Phong: glossy = GlossyModel::Phong; break;
        case scene::IlluminationModel::BlinnPhong:
        case scene::IlluminationModel::OpenGL: glossy = GlossyModel::BlinnPhong; break;
        case scene::IlluminationModel::Lambert: glossy = GlossyModel::None; break;
    }
    if (glossy == GlossyModel::None || channel_mean(ks) <= 0.0f) {
        glossy = GlossyModel::None;
        ks = Color(0.0f);
    }
    // Energy conservation: kd + ks + r + t <= 1 in every channel.
    Color sum = kd + ks + r + t;
    float largest = std::max({sum.x, sum.y, sum.z});
    if (largest > 1.0f) {
        float scale = 1.0f / largest;
        kd *= scale;
        ks *= scale;
        r *= scale;
        t *= scale;
    }
    Bsdf b;
    b.diffuse.albedo = kd;
    b.glossy_model = glossy;
    b.phong = {ks, m.shininess};
    b.blinn_phong = {ks, m.shininess};
    b.mirror = r;
    b.transmission = t;
    b.ior = m.ior > 0.0f ? m.ior : 1.0f;
    return b.finalize();
}

}  // namespace illum::shading
