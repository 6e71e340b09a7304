// Opening a file in the viewer: a scene file, or a model file as a whole scene.
#pragma once

#include "io/scene_toml.h"
#include "scene/memory.h"
#include "scene/scene.h"

#include <string>
#include <vector>

namespace illum::view {

struct LoadedScene {
    scene::Scene scene;
    bool from_scene_file = false;  ///< .toml (else a model file through io::import_scene)
    std::vector<std::string> warnings;
};

/// Throws InputError or IoError (as illum render reports them), and scene::MemoryLimitError,
/// before the meshes are built, when drawing the scene would exceed `budget` (the same estimate
/// and limits as `illum render`). `overrides` are set as io::load_any_scene sets them.
LoadedScene load_any(const std::string& path,
                     const scene::MemoryBudget& budget = scene::memory_budget(std::nullopt),
                     const std::vector<io::KeyOverride>& overrides = {});

}  // namespace illum::view
