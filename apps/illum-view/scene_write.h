// The viewer's state back as a scene file: a Scene written as TOML that io::load_scene reads
// into the same scene (what `illum render` then reproduces). io has no writer for whole scenes;
// this one lives with the viewer, its only user.
#pragma once

#include <filesystem>
#include <string>

#include "scene/scene.h"

namespace illum::view {

/// The scene as a scene file. Mesh and texture paths are written absolute (resolved against
/// scene.source_file's folder), so the file can be saved anywhere. Every material is written,
/// those from mesh files (MTL, glTF) too, so that edits to them are kept; names are made unique.
/// An object that is one part of a model file (Object::part) is written with `part`. The one
/// exception: a material whose texture is embedded in its model file is left to that file (its
/// object gets no `material` key), since no scene-file key names an embedded image. Floats are
/// written with the shortest text that reads back to the same float.
std::string to_toml(const scene::Scene& scene);

/// to_toml, written atomically (io::write_file_atomically). Throws IoError.
void save_scene(const scene::Scene& scene, const std::filesystem::path& path);

}  // namespace illum::view
