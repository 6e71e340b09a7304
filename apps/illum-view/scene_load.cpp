#include "scene_load.h"

#include <cctype>
#include <filesystem>

#include "core/error.h"
#include "io/scene_import.h"
#include "io/scene_toml.h"

namespace illum::view {

LoadedScene load_any(const std::string& path) {
    std::filesystem::path p(path);
    std::string ext = p.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    LoadedScene out;
    if (ext == ".toml") {
        std::vector<Diagnostic> warnings;
        out.scene = io::load_scene(p, &warnings);
        for (const Diagnostic& w : warnings) out.warnings.push_back(w.to_string());
        out.from_scene_file = true;
        return out;
    }
    io::ImportedScene imported = io::import_scene(p);
    for (const std::string& w : imported.warnings) out.warnings.push_back(path + ": warning: " + w);
    out.scene = std::move(imported.scene);
    if (out.scene.source_file.empty()) out.scene.source_file = path;
    return out;
}

}  // namespace illum::view
