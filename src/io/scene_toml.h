// Scene files in TOML (toml++). The format and every key: docs/scene-format.md.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "scene/scene.h"

namespace illum::io {

/// Reads and validates a scene file. Mesh paths are relative to the file's folder.
/// Throws InputError listing every error found (file:line:column, the key, the source line),
/// or IoError when the file itself cannot be read. Warnings, if any, are appended to
/// `warnings` when it is given.
scene::Scene load_scene(const std::filesystem::path& path,
                        std::vector<Diagnostic>* warnings = nullptr);

/// The same from text in memory; `source_name` is used in messages, `base_dir` to resolve
/// mesh paths.
scene::Scene parse_scene(std::string_view text, const std::string& source_name,
                         const std::filesystem::path& base_dir,
                         std::vector<Diagnostic>* warnings = nullptr);

}  // namespace illum::io
