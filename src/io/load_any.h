// The one "scene file or model file" dispatch: `illum render`, `illum explain`, the viewer and
// the library all open a path through load_any_scene.
#pragma once

#include "core/error.h"
#include "io/scene_toml.h"
#include "scene/scene.h"

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace illum::io {

struct LoadedScene {
    scene::Scene scene;
    bool from_scene_file = false;  ///< a .toml scene file; else a model file as a whole scene
    /// The scene file's warnings (file:line:column), or the model file's, each as
    /// "PATH: warning: ..." (what the file has and illum does not honour, degenerate triangles).
    std::vector<Diagnostic> warnings;
    // A model file only (io/scene_import.h): what was made up for it.
    bool default_camera = false;
    bool default_light = false;
    bool image_from_file = false;
};

/// A .toml path (any case) is read as a scene file (load_scene, with `options`); any other as
/// a model file (OBJ, glTF, PLY, ...) through import_scene, one object per part, with its
/// camera and lights or default ones. For a model file, whose meshes are known only once it is
/// read, the memory budget is first checked against an estimate from the file's size (and the
/// render `options` describe), and `options.confine` applies to the files it names. Throws
/// InputError, IoError and scene::MemoryLimitError as load_scene and import_scene do. The
/// caller checks the loaded scene's estimate again (scene::estimate_render) once it has applied
/// its own changes (an image size, an anti-aliasing factor).
LoadedScene load_any_scene(const std::filesystem::path& path, const SceneLoadOptions& options = {});

}  // namespace illum::io
