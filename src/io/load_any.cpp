#include "io/load_any.h"

#include "core/text.h"
#include "io/scene_import.h"
#include "scene/memory.h"

#include <fmt/format.h>

#include <system_error>

namespace illum::io {

LoadedScene load_any_scene(const std::filesystem::path& path, const SceneLoadOptions& options) {
    LoadedScene out;
    if (ascii_lower(path.extension().string()) == ".toml") {
        out.scene = load_scene(path, &out.warnings, options);
        out.from_scene_file = true;
        return out;
    }
    const std::string doing = options.render == scene::RenderKind::None     ? "loading"
                              : options.render == scene::RenderKind::Viewer ? "opening"
                                                                            : "rendering";
    std::error_code ec;
    uint64_t file_bytes = std::filesystem::file_size(path, ec);
    if (!ec && options.memory.limit > 0) {
        scene::MemoryEstimate estimate;
        estimate.add(fmt::format("model file \"{}\" ({})", path.filename().string(),
                                 scene::format_bytes(file_bytes)),
                     file_bytes * scene::mesh_file_bytes_per_byte);
        uint64_t triangles = file_bytes / scene::mesh_file_bytes_per_triangle;
        scene::add_render_items(estimate, options.render, {triangles / 2, triangles}, {}, 1,
                                options.width.value_or(640), options.height.value_or(480),
                                options.aa);
        scene::check_memory(estimate, options.memory, doing + " " + path.string());
    }
    ImportedScene imported = import_scene(path, options.confine);
    for (const std::string& w : imported.warnings) {
        out.warnings.push_back(
            Diagnostic{Severity::Warning, SourceLoc{path.string(), 0, 0}, w, {}});
    }
    if (imported.degenerate_triangles > 0) {
        out.warnings.push_back(Diagnostic{
            Severity::Warning,
            SourceLoc{path.string(), 0, 0},
            fmt::format("{} degenerate triangles dropped", imported.degenerate_triangles),
            {}});
    }
    out.scene = std::move(imported.scene);
    if (out.scene.source_file.empty()) out.scene.source_file = path.string();
    out.default_camera = imported.default_camera;
    out.default_light = imported.default_light;
    out.image_from_file = imported.image_from_file;
    return out;
}

}  // namespace illum::io
