// Mesh files through assimp.
#pragma once

#include <filesystem>
#include <optional>

#include "scene/material.h"
#include "scene/mesh.h"

namespace illum::io {

struct ImportedMesh {
    scene::Mesh mesh;  ///< all of the file's meshes merged, triangles in file order
    /// The file's first material (OBJ: from its MTL), if it has one.
    std::optional<scene::Material> material;
};

/// Loads a mesh file. Per-vertex normals from the file are kept exactly; without them, normals
/// are the average of the neighbouring face normals. Throws IoError naming the path and
/// assimp's reason when the file is missing, unreadable or empty.
ImportedMesh import_mesh(const std::filesystem::path& path);

}  // namespace illum::io
