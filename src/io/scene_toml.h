// Scene files in TOML (toml++). The format and every key: docs/scene-format.md.
#pragma once

#include "core/error.h"
#include "scene/memory.h"
#include "scene/scene.h"

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace illum::io {

/// How a scene file is read.
struct SceneLoadOptions {
    /// When set, every file that the scene names (`file` of a mesh object, `texture`) and
    /// every file that those name in turn (MeshImportOptions::confine) must resolve inside
    /// this folder, symlinks followed; one outside is an error naming the reference, the file
    /// that made it and the folder. The scene file itself may be anywhere. Empty: anything.
    std::filesystem::path confine;
    /// The memory budget (scene/memory.h): loading refuses, before it builds any mesh or decodes
    /// any texture, a scene whose render would exceed it. The default is 75 % of physical
    /// memory; limit 0: no check.
    scene::MemoryBudget memory = scene::memory_budget(std::nullopt);
    /// The renderer that will draw the scene: its structures and frame buffers count too.
    /// None: only what loading itself allocates.
    scene::RenderKind render = scene::RenderKind::None;
    int aa = 1;
};

/// Reads and validates a scene file. Mesh paths are relative to the file's folder.
/// Throws InputError listing every error found (file:line:column, the key, the source line),
/// or IoError when the file itself cannot be read. Warnings, if any, are appended to
/// `warnings` when it is given.
/// The file must be a regular file of at most scene::max_scene_file_bytes (IoError otherwise:
/// a FIFO, a device such as /dev/zero or a folder is refused before anything is read). Throws
/// scene::MemoryLimitError when the estimate of the render exceeds options.memory.
scene::Scene load_scene(const std::filesystem::path& path,
                        std::vector<Diagnostic>* warnings = nullptr,
                        const SceneLoadOptions& options = {});

/// The same from text in memory; `source_name` is used in messages, `base_dir` to resolve
/// mesh paths.
scene::Scene parse_scene(std::string_view text, const std::string& source_name,
                         const std::filesystem::path& base_dir,
                         std::vector<Diagnostic>* warnings = nullptr,
                         const SceneLoadOptions& options = {});

/// One `key = value` set on a scene file's TOML before the file is read (`illum compare
/// --vary`), so that the value goes through the same checks as one written in the file.
struct KeyOverride {
    /// A dotted path into the TOML ("render.shading", "material.red.shininess",
    /// "light[0].position", "object[1].subdivide") or a bare key, which is set everywhere it
    /// means something: shading, model, flat_rule, global_ambient, local_viewer, two_sided ->
    /// [render]; shininess, ambient, diffuse, specular, emission -> every [material.NAME] (or
    /// [material.default] when the file has none; materials from mesh files are not reached);
    /// width, height, encoding, background -> [image]; eye, target, up, fov, near, far,
    /// projection, ortho_height -> [camera].
    std::string key;
    /// A TOML value: `3`, `0.5`, `[1, 0, 0]`, `true`, `"flat"`; a bare word (`flat`,
    /// `blinn-phong`) is taken as a string.
    std::string value;
    /// Names the override in messages instead of the scene file, e.g. "--vary".
    std::string origin = "override";
};

/// Empty when `key` is a well-formed KeyOverride::key; otherwise what is wrong with it (an
/// unknown bare key lists the bare keys). Whether the path exists is only known with the file.
std::string check_override_key(std::string_view key);

/// The top-level table that a well-formed KeyOverride::key sets: "render" for "shading" and
/// for "render.shading", "material" for "shininess", "light" for "light[0].position".
std::string override_table(std::string_view key);

/// parse_scene with `overrides` applied, in order, to the parsed TOML first. Errors in an
/// override (a path that does not exist, such as a material or light the file lacks, a value
/// that is not TOML, or one that the scene checks reject) are reported like errors in the
/// file, with the override's origin and text in place of the file's position and line.
scene::Scene parse_scene_with(std::string_view text, const std::string& source_name,
                              const std::filesystem::path& base_dir,
                              const std::vector<KeyOverride>& overrides,
                              std::vector<Diagnostic>* warnings = nullptr,
                              const SceneLoadOptions& options = {});

/// load_scene with overrides, as parse_scene_with.
scene::Scene load_scene_with(const std::filesystem::path& path,
                             const std::vector<KeyOverride>& overrides,
                             std::vector<Diagnostic>* warnings = nullptr,
                             const SceneLoadOptions& options = {});

/// Each kind of table of a scene file with its keys, in the order the reader asks for them:
/// "" (the top level, whose keys are the tables), "camera", "image", "render", "light",
/// "material.texture", "material", "object". Found by reading, not kept as a list: each table's
/// parser records the keys it asks for (io/toml_reader.h), and a scene with every kind of table
/// is read once to collect them.
using TableKeys = std::vector<std::pair<std::string, std::vector<std::string>>>;
const TableKeys& scene_vocabulary();

/// Every key of the scene format, as "table.key": "camera.eye", "light.spot_cutoff",
/// "material.texture.wrap", "object.part" (docs/scene-format.md documents each).
std::vector<std::string> scene_format_keys();

/// The text of a scene file, with the checks load_scene makes (regular file, size cap). Throws
/// IoError naming the path and the reason.
std::string read_scene_text(const std::filesystem::path& path);

}  // namespace illum::io
