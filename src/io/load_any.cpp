#include "io/load_any.h"

#include "core/text.h"
#include "io/scene_import.h"
#include "io/scene_write.h"
#include "scene/memory.h"

#include <fmt/format.h>

#include <system_error>

namespace illum::io {

void apply_setting_overrides(scene::ImageSettings& image, scene::RenderSettings& render,
                             const std::vector<KeyOverride>& overrides,
                             const std::string& source_name) {
    if (overrides.empty()) return;
    std::vector<Diagnostic> refused;
    for (const KeyOverride& o : overrides) {
        std::string table = override_table(o.key);
        if (table.empty() || table == "image" || table == "render") continue;  // "": the reader's
        Diagnostic d;
        d.loc.file = o.origin;
        d.message = fmt::format("{}: only [image] and [render] keys can be set on {}, not [{}]",
                                o.key, source_name, table);
        d.source_line = fmt::format("{}={}", o.key, o.value);
        refused.push_back(std::move(d));
    }
    if (!refused.empty()) throw InputError(std::move(refused));
    SceneLoadOptions options;
    options.memory.limit = 0;  // two small tables
    scene::Scene s = parse_scene_with(to_toml(image) + to_toml(render), source_name, {}, overrides,
                                      nullptr, options);
    s.image.loc = image.loc;
    s.render.loc = render.loc;
    image = s.image;
    render = s.render;
}

std::string check_setting_overrides(const std::vector<KeyOverride>& overrides) {
    scene::ImageSettings image;
    scene::RenderSettings render;
    try {
        apply_setting_overrides(image, render, overrides, "a model file");
    } catch (const InputError& e) {
        std::string problems;
        for (const Diagnostic& d : e.diagnostics()) {
            problems +=
                fmt::format("{}{}: {}", problems.empty() ? "" : "\n", d.loc.file, d.message);
        }
        return problems;
    }
    return {};
}

LoadedScene load_any_scene(const std::filesystem::path& path, const SceneLoadOptions& options,
                           const std::vector<KeyOverride>& overrides) {
    LoadedScene out;
    if (ascii_lower(path.extension().string()) == ".toml") {
        out.scene = load_scene_with(path, overrides, &out.warnings, options);
        out.from_scene_file = true;
        return out;
    }
    // A model file has no scene file to set keys in: its settings are what can be set, checked
    // (on the defaults) before the file is read.
    scene::ImageSettings image;
    scene::RenderSettings render;
    apply_setting_overrides(image, render, overrides, path.string());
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
                                image.width, image.height, options.aa);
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
    apply_setting_overrides(out.scene.image, out.scene.render, overrides, path.string());
    return out;
}

}  // namespace illum::io
