#include "scene/scene.h"

#include "scene/primitives.h"

#include <fmt/format.h>

#include <algorithm>

namespace illum::scene {

std::string Light::to_string() const {
    return fmt::format(
        "Light{{{}name=\"{}\" position={} ambient={} diffuse={} specular={} attenuation={} "
        "spot_direction={} spot_exponent={:g} spot_cutoff={:g} spot_inner_cutoff={:g}}}",
        illum::scene::to_string(kind()) + " ", name, illum::to_string(position),
        illum::to_string(ambient), illum::to_string(diffuse), illum::to_string(specular),
        illum::to_string(attenuation), illum::to_string(spot_direction), spot_exponent, spot_cutoff,
        spot_inner_cutoff);
}

Material Material::back_face() const {
    Material m = *this;
    if (back) {
        m.ambient = back->ambient;
        m.diffuse = back->diffuse;
        m.specular = back->specular;
        m.emission = back->emission;
        m.shininess = back->shininess;
    }
    m.back.reset();
    return m;
}

std::string Material::to_string() const {
    std::string extra;  // the pbr and back parts, where set
    if (pbr) {
        extra += fmt::format(" pbr={{base_color={} metallic={:g} roughness={:g}}}",
                             illum::to_string(pbr->base_color), pbr->metallic, pbr->roughness);
    }
    if (back) {
        extra += fmt::format(
            " back={{ambient={} diffuse={} specular={} emission={} shininess={:g}}}",
            illum::to_string(back->ambient), illum::to_string(back->diffuse),
            illum::to_string(back->specular), illum::to_string(back->emission), back->shininess);
    }
    return fmt::format(
        "Material{{name=\"{}\" ambient={} diffuse={} specular={} emission={} shininess={:g} "
        "reflectivity={} transmission={} ior={:g} opacity={:g} texture=\"{}\" "
        "illum_model={}{}}}",
        name, illum::to_string(ambient), illum::to_string(diffuse), illum::to_string(specular),
        illum::to_string(emission), shininess, illum::to_string(reflectivity),
        illum::to_string(transmission), ior, opacity, texture.file, illum_model, extra);
}

std::vector<Material> back_face_materials(const Scene& scene) {
    std::vector<Material> out;
    out.reserve(scene.materials.size());
    for (const Material& m : scene.materials) {
        out.push_back(scene.render.two_sided ? m.back_face() : m);
    }
    return out;
}

Vec3 Mesh::face_normal(size_t t) const {
    const Vec3& a = positions[indices[3 * t]];
    const Vec3& b = positions[indices[3 * t + 1]];
    const Vec3& c = positions[indices[3 * t + 2]];
    Vec3 n = glm::cross(b - a, c - a);
    float len = glm::length(n);
    return len > 0.0f ? n / len : Vec3(0.0f);
}

std::string Mesh::to_string() const {
    return fmt::format("Mesh{{vertices={} triangles={} normals={} uvs={}}}", vertex_count(),
                       triangle_count(), normals.size(), uvs.size());
}

Mat4 Object::world_from_object() const {
    Mat4 m = glm::translate(Mat4(1.0f), translate);
    m = glm::rotate(m, radians(rotate.z), Vec3(0, 0, 1));
    m = glm::rotate(m, radians(rotate.y), Vec3(0, 1, 0));
    m = glm::rotate(m, radians(rotate.x), Vec3(1, 0, 0));
    return glm::scale(m, scale);
}

Mesh infinite_plane_standin(const Object& plane, const Camera& camera) {
    const Mat4 m = plane.world_from_object();
    // World length of one object-space unit along the plane's x and z axes, and along y.
    const float unit = std::min(glm::length(Vec3(m[0])), glm::length(Vec3(m[2])));
    const float unit_y = glm::length(Vec3(m[1]));
    const Vec3 eye = Vec3(glm::inverse(m) * Vec4(camera.eye, 1.0f));
    const float reach = 2.0f * camera.far / unit;
    const float height = std::abs(eye.y) * unit_y / unit;  // in x-z object units
    const float cell = std::clamp(0.25f * height, reach * 1e-9f, reach);
    if (!std::isfinite(reach) || !std::isfinite(cell) || !(cell > 0.0f) || !is_finite(eye))
        return make_plane();
    return make_plane_grid(eye.x, eye.z, cell, reach);
}

std::string Object::to_string() const {
    return fmt::format(
        "Object{{name=\"{}\" shape={} {} translate={} rotate={} scale={} material={}}}", name,
        illum::scene::to_string(shape), mesh.to_string(), illum::to_string(translate),
        illum::to_string(rotate), illum::to_string(scale), material);
}

std::string Scene::to_string() const {
    std::string s = fmt::format(
        "Scene{{file=\"{}\"\n  {}\n  image {}x{} background={} encoding={}\n"
        "  render shading={} model={} global_ambient={} local_viewer={} "
        "two_sided={} flat_rule={}\n",
        source_file, camera.to_string(), image.width, image.height,
        illum::to_string(image.background), illum::scene::to_string(image.encoding),
        illum::scene::to_string(render.shading), illum::scene::to_string(render.model),
        illum::to_string(render.global_ambient), render.local_viewer, render.two_sided,
        illum::scene::to_string(render.flat_rule));
    for (const Light& l : lights) s += "  " + l.to_string() + "\n";
    for (const Material& m : materials) s += "  " + m.to_string() + "\n";
    for (const Object& o : objects) s += "  " + o.to_string() + "\n";
    return s + "}";
}

}  // namespace illum::scene
