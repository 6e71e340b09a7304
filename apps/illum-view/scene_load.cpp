#include "scene_load.h"

#include <cctype>
#include <filesystem>

#include "core/error.h"
#include "io/scene_import.h"
#include "io/scene_toml.h"

namespace illum::view {

LoadedScene load_any(const std::string& path, const scene::MemoryBudget& budget) {
    std::filesystem::path p(path);
    std::string ext = p.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    LoadedScene out;
    if (ext == ".toml") {
        std::vector<Diagnostic> warnings;
        io::SceneLoadOptions options;
        options.memory = budget;
        options.render = scene::RenderKind::Viewer;
        out.scene = io::load_scene(p, &warnings, options);
        for (const Diagnostic& w : warnings) out.warnings.push_back(w.to_string());
        out.from_scene_file = true;
        return out;
    }
    std::error_code ec;
    uint64_t file_bytes = std::filesystem::file_size(p, ec);
    if (!ec) {
        scene::MemoryEstimate estimate;
        estimate.add("model file \"" + p.filename().string() + "\"",
                     file_bytes * scene::mesh_file_bytes_per_byte);
        uint64_t triangles = file_bytes / scene::mesh_file_bytes_per_triangle;
        scene::add_render_items(estimate, scene::RenderKind::Viewer, {triangles / 2, triangles}, {},
                                1, 640, 480, 1);
        scene::check_memory(estimate, budget, "opening " + path);
    }
    io::ImportedScene imported = io::import_scene(p);
    for (const std::string& w : imported.warnings) out.warnings.push_back(path + ": warning: " + w);
    out.scene = std::move(imported.scene);
    if (out.scene.source_file.empty()) out.scene.source_file = path;
    scene::check_memory(scene::estimate_render(out.scene, scene::RenderKind::Viewer), budget,
                        "opening " + path);
    return out;
}

}  // namespace illum::view
