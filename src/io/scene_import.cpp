#include "io/scene_import.h"

#include "core/text.h"
#include "io/material_textures.h"
#include "io/mesh_import.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace illum::io {

namespace {

/// Width of the image for a file camera with an aspect ratio; the height follows from it.
constexpr int image_width_for_file_camera = 640;

}  // namespace

scene::Camera framing_camera(const Vec3& centre, float radius) {
    scene::Camera camera;
    camera.fov = 45.0f;
    float d = radius / std::sin(radians(camera.fov / 2.0f));
    camera.eye = centre + d * glm::normalize(Vec3(0.0f, 1.0f, 1.0f));
    camera.target = centre;
    camera.up = Vec3(0.0f, 1.0f, 0.0f);
    camera.near = (d - radius) / 2.0f;
    camera.far = 2.0f * (d + radius);
    return camera;
}

scene::Light headlight(const scene::Camera& camera) {
    scene::Light light;
    light.name = "headlight";
    light.position = Vec4(camera.backward(), 0.0f);
    light.ambient = Color(0.1f);
    light.diffuse = Color(1.0f);
    light.specular = Color(1.0f);
    return light;
}

ImportedScene import_scene(const std::filesystem::path& path,
                           const std::filesystem::path& confine) {
    MeshImportOptions options;
    options.confine = confine;
    options.merged = false;
    options.parts = true;
    ImportedMesh imported = import_mesh(path, options);

    ImportedScene out;
    out.degenerate_triangles = imported.degenerate_triangles;
    out.warnings = std::move(imported.warnings);
    scene::Scene& scene = out.scene;
    scene.source_file = path.string();
    scene.materials.assign(1, scene::Material{});  // [0]: "default", for parts without one

    // The file's materials, in the order the parts first use them.
    std::map<uint32_t, uint32_t> scene_material;  // file index -> index in scene.materials
    Vec3 lo(std::numeric_limits<float>::infinity());
    Vec3 hi(-std::numeric_limits<float>::infinity());
    for (MeshPart& part : imported.parts) {
        uint32_t material = 0;
        if (imported.is_file_material[part.material]) {
            auto [it, inserted] = scene_material.try_emplace(
                part.material, static_cast<uint32_t>(scene.materials.size()));
            if (inserted) {
                scene::Material m = imported.materials[part.material];
                if (m.texture.loaded()) {  // embedded in the file
                    scene.textures.push_back(
                        imported.textures[static_cast<size_t>(m.texture.index)]);
                    m.texture.index = static_cast<int32_t>(scene.textures.size() - 1);
                }
                scene.materials.push_back(std::move(m));
            }
            material = it->second;
        }
        for (const Vec3& p : part.mesh.positions) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        scene::Object object;
        object.name = std::move(part.name);
        object.shape = scene::ShapeKind::Mesh;
        object.file = path.string();
        object.part = static_cast<int>(scene.objects.size());
        object.mesh = std::move(part.mesh);
        object.material = material;
        object.loc.file = path.string();
        scene.objects.push_back(std::move(object));
    }

    // Models often come without the textures they name: a warning, and no texture.
    load_material_textures(scene, [&](size_t material, const IoError& e) {
        out.warnings.push_back(fmt::format("material \"{}\": {}; drawn without its texture",
                                           cut(scene.materials[material].name), e.what()));
    });
    for (const scene::Object& object : scene.objects) {
        if (!object.mesh.has_uvs() && scene.materials[object.material].texture.loaded()) {
            out.warnings.push_back(fmt::format(
                "mesh \"{}\" has no texture coordinates; material \"{}\" is drawn untextured",
                cut(object.name), cut(scene.materials[object.material].name)));
        }
    }

    // The bounding sphere about the box's centre, for the default camera and far planes.
    Vec3 centre = (lo + hi) * 0.5f;
    float radius = 0.0f;
    for (const scene::Object& object : scene.objects) {
        for (const Vec3& p : object.mesh.positions) {
            radius = std::max(radius, glm::length(p - centre));
        }
    }
    if (!(radius > 0.0f) || !std::isfinite(radius)) radius = 1.0f;  // a single point

    if (imported.camera) {
        scene.camera = *imported.camera;
        if (scene.camera.far == 0.0f) {  // glTF's infinite projection: far enough for the model
            scene.camera.far = std::max(2.0f * (glm::length(scene.camera.eye - centre) + radius),
                                        2.0f * scene.camera.near);
        }
        if (imported.camera_aspect > 0.0f) {
            scene.image.width = image_width_for_file_camera;
            scene.image.height = std::max(
                1, static_cast<int>(std::lround(static_cast<float>(image_width_for_file_camera) /
                                                imported.camera_aspect)));
            out.image_from_file = true;
        }
    } else {
        scene.camera = framing_camera(centre, radius);
        out.default_camera = true;
    }
    scene.camera.loc.file = path.string();

    scene.lights = std::move(imported.lights);
    if (scene.lights.empty()) {
        scene.lights.push_back(headlight(scene.camera));
        out.default_light = true;
    }
    for (scene::Light& light : scene.lights) light.loc.file = path.string();
    return out;
}

}  // namespace illum::io
