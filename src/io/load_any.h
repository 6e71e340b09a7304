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
///
/// `overrides` are set as load_scene_with sets them: on a scene file's TOML, and on a model
/// file's [image] and [render] settings (apply_setting_overrides; a key of another table is an
/// InputError there).
LoadedScene load_any_scene(const std::filesystem::path& path, const SceneLoadOptions& options = {},
                           const std::vector<KeyOverride>& overrides = {});

/// Sets `overrides` on `image` and `render` through the scene-file reader, so that each value
/// gets the checks and messages it gets in a file: the settings of a model file, which has no
/// scene file. Throws InputError for a bad value, or a key of a table other than [image] and
/// [render] (`source_name` names what the settings belong to).
void apply_setting_overrides(scene::ImageSettings& image, scene::RenderSettings& render,
                             const std::vector<KeyOverride>& overrides,
                             const std::string& source_name);

/// What is wrong with `overrides` as the settings of any scene (a value out of range or of the
/// wrong type, an unknown key, a key of a table other than [image] and [render]): one
/// "ORIGIN: message" line each; empty when nothing is. Command-line flags are checked so
/// before any file is read.
std::string check_setting_overrides(const std::vector<KeyOverride>& overrides);

}  // namespace illum::io
