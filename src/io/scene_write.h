// Scene files written: the writer beside the reader (scene_toml.cpp), so that what one reads
// the other writes. read -> write -> read gives the same scene for every key
// (tests/io/scene_write_test.cpp). Used by the viewer's "Save scene" and by `illum render
// model.gltf`, which prints the camera and lights it made up as TOML to paste.
#pragma once

#include "scene/camera.h"
#include "scene/light.h"
#include "scene/scene.h"

#include <filesystem>
#include <string>
#include <string_view>

namespace illum::io {

/// The scene as a scene file, `comment` as its first line (after "# "). Mesh and texture paths
/// are written absolute (resolved against scene.source_file's folder), so the file can be saved
/// anywhere. Every material is written, those from mesh files (MTL, glTF) too, so that edits to
/// them are kept; names are made unique. An object that is one part of a model file
/// (Object::part) is written with `part`. The one exception: a material whose texture is
/// embedded in its model file is left to that file (its object gets no `material` key), since no
/// scene-file key names an embedded image. Floats are written with the shortest text that reads
/// back to the same float. Keys that do not apply (a directional light's attenuation, the spot
/// keys of a light that is not a spot, a perspective camera's ortho_height) are left out.
std::string to_toml(const scene::Scene& scene, std::string_view comment = "Written by illum.");

/// to_toml, written atomically (io::write_file_atomically). Throws IoError.
void save_scene(const scene::Scene& scene, const std::filesystem::path& path,
                std::string_view comment = "Written by illum.");

/// The camera as a scene file's [camera] table.
std::string to_toml(const scene::Camera& camera);
/// The light as a scene file's [[light]] table.
std::string to_toml(const scene::Light& light);
/// The image settings as a scene file's [image] table.
std::string to_toml(const scene::ImageSettings& image);
/// The render settings as a scene file's [render] table.
std::string to_toml(const scene::RenderSettings& render);

}  // namespace illum::io
