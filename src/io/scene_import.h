// Whole scenes from model files through assimp: `illum render model.gltf` (docs/import.md).
#pragma once

#include "scene/camera.h"
#include "scene/light.h"
#include "scene/scene.h"

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace illum::io {

struct ImportedScene {
    scene::Scene scene;
    bool default_camera = false;        ///< the file has no camera: one framing the model was made
    bool default_light = false;         ///< the file has no light: a headlight was added
    bool image_from_file = false;       ///< [image] height follows the file camera's aspect ratio
    size_t degenerate_triangles = 0;    ///< dropped while importing
    std::vector<std::string> warnings;  ///< what the file has and illum does not honour
};

/// Imports a model file (OBJ/MTL, glTF 2.0, PLY, STL, anything assimp reads) as a scene: one
/// object per (node, mesh) with the node transforms applied to its vertices, the file's
/// materials, its first camera and its lights. Without a camera, one frames the bounding
/// sphere (framing_camera); without lights, a headlight shines from the camera. Throws
/// IoError as import_mesh does; `confine`, when set, is MeshImportOptions::confine (the model
/// itself may be anywhere: it is what the user named, not a reference).
ImportedScene import_scene(const std::filesystem::path& path,
                           const std::filesystem::path& confine = {});

/// A camera looking at the sphere from the +y +z diagonal, 45° field of view, the sphere just
/// filling the image's height: eye = centre + d (0, 1, 1) / √2 with d = radius / sin(22.5°),
/// near = (d - radius) / 2, far = 2 (d + radius).
scene::Camera framing_camera(const Vec3& centre, float radius);

/// A white directional light from the camera's eye direction, with a little ambient (0.1).
scene::Light headlight(const scene::Camera& camera);

}  // namespace illum::io
