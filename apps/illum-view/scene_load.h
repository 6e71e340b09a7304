// Opening a file in the viewer: a scene file, or a model file as a whole scene.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"

namespace illum::view {

struct LoadedScene {
    scene::Scene scene;
    bool from_scene_file = false;  ///< .toml (else a model file through io::import_scene)
    std::vector<std::string> warnings;
};

/// Throws InputError or IoError (as illum render reports them).
LoadedScene load_any(const std::string& path);

}  // namespace illum::view
