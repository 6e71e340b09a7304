#include "scene_load.h"

#include "core/error.h"
#include "io/load_any.h"

namespace illum::view {

LoadedScene load_any(const std::string& path, const scene::MemoryBudget& budget,
                     const std::vector<io::KeyOverride>& overrides) {
    io::SceneLoadOptions options;
    options.memory = budget;
    options.render = scene::RenderKind::Viewer;
    io::LoadedScene loaded = io::load_any_scene(path, options, overrides);
    LoadedScene out;
    out.scene = std::move(loaded.scene);
    out.from_scene_file = loaded.from_scene_file;
    for (const Diagnostic& w : loaded.warnings) out.warnings.push_back(w.to_string());
    if (!out.from_scene_file) {
        // A scene file's estimate is checked by the loader; a model's meshes only now.
        scene::check_memory(scene::estimate_render(out.scene, scene::RenderKind::Viewer), budget,
                            "opening " + path);
    }
    return out;
}

}  // namespace illum::view
