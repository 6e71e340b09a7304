// Rules that every mesh reader of the io layer applies in the same way (the assimp path in
// mesh_import.cpp and illum's own OBJ reader, obj.cpp): one place for each, so that a model
// converted from one format to another imports the same. Internal to illum_io; the rules are
// documented for users in docs/import.md.
#pragma once

#include "core/color.h"
#include "core/math.h"
#include "scene/material.h"

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace illum::io::rules {

// ---- Triangles ---------------------------------------------------------------------------

/// Zero area: two corners at one position, or three collinear corners. The cross product is
/// taken in double, where the products of floats are exact, so "zero" means zero.
bool is_degenerate(const Vec3& a, const Vec3& b, const Vec3& c);

/// " (N degenerate triangles dropped)", or "" for none: the tail of "has no triangles".
std::string dropped_note(size_t degenerate);

// ---- Opening model files ------------------------------------------------------------------

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

/// Opens a mesh file for reading, unbuffered (the readers read large blocks themselves).
/// IoError naming the path: "cannot open mesh file "P": no such file", "...: is a directory",
/// or the system's reason.
File open_mesh_file(const std::filesystem::path& path);

// ---- Files named inside model files -------------------------------------------------------

/// A file named inside `model` (a texture, an MTL library) as the loader can open it:
/// relative names are resolved against the model's folder. Files written on Windows name
/// them with backslashes (".\wood.jpg"): where the name as written is not there, the
/// backslashes are read as the folder separators they are.
std::string resolve_model_file(std::string name, const std::filesystem::path& model);

/// Confinement (--confine DIR): throws IoError unless `file`, a reference to another file
/// (`what`: "mesh file", "texture", "material library", "buffer or image"; `file` relative to
/// the working directory or absolute) that `referrer` makes, resolves inside `root` once
/// symlinks are followed (std::filesystem::weakly_canonical), so that a scene or model file
/// cannot make illum read /etc/passwd or a sibling job's files. An empty `root` allows
/// anything (the default: a desktop user expects sibling folders to work).
void check_confined(const std::filesystem::path& file, std::string_view what,
                    const std::string& referrer, const std::filesystem::path& root);

/// Whether `file` resolves inside `root` (as check_confined; an empty root contains all).
bool is_confined(const std::filesystem::path& file, const std::filesystem::path& root);

// ---- Classic (Phong) materials ------------------------------------------------------------

/// What a format says about a classic material, each key only when the file gives it: MTL's
/// keys by their MTL names, or what assimp maps from other formats. Non-finite values count
/// as not given.
struct ClassicMaterialKeys {
    std::optional<Color> ambient;       ///< Ka
    std::optional<Color> diffuse;       ///< Kd
    std::optional<Color> specular;      ///< Ks
    std::optional<Color> emission;      ///< Ke
    std::optional<float> shininess;     ///< Ns: the Phong exponent itself, kept as it is (>= 0)
    std::optional<float> ior;           ///< Ni (> 0)
    std::optional<float> dissolve;      ///< d, or another format's opacity
    std::optional<float> transparency;  ///< Tr: opacity = 1 - Tr, only without a d
    std::optional<Color> transmission_filter;  ///< Tf, for illum 6 and 7 (1 1 1 when absent)
    std::optional<int> illum;                  ///< MTL illum 0..10
    std::string texture;  ///< map_Kd (or the format's diffuse texture), already resolved
    /// MTL's PBR extension (Exocortex's, which Blender writes and reads): Pr and Pm. Either
    /// makes the material glTF's metallic-roughness model (scene::PbrMaterial).
    std::optional<float> roughness;  ///< Pr
    std::optional<float> metallic;   ///< Pm
};

/// Sets `out`'s fields from the keys given; what the file leaves out keeps `out`'s value
/// (OpenGL's defaults for a fresh scene::Material). illum is applied after the colours
/// (apply_illum), then Pr / Pm: base colour Kd, metallic Pm (0 without), roughness Pr (without,
/// Blender's rule from Ns: 1 - sqrt(Ns / 1000), Ns in [0, 1000]; 1 without either), both
/// clamped to [0, 1]; ambient the base colour unless Ka is given. Not with illum 0 (unlit).
void apply_classic_material(const ClassicMaterialKeys& keys, scene::Material& out);

/// MTL's illum 0..10 (the MTL specification's table, docs/import.md), applied after the
/// colours and the opacity are set.
void apply_illum(int illum, scene::Material& out, Color transmission_filter);

}  // namespace illum::io::rules
