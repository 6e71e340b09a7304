// Mesh files through assimp (docs/import.md lists what is read and the mapping rules).
#pragma once

#include "io/imported_mesh.h"

#include <filesystem>

namespace illum::io {

/// Loads a mesh file: PLY and OBJ (any case of the extension) with illum's own readers
/// (io/ply.h, io/obj.h: fast and lean on memory for large files; OBJ's smoothing groups are
/// honoured), every other format through assimp. Per-vertex normals from the file are kept
/// exactly; without them, normals are the average of the neighbouring face normals.
/// Degenerate triangles are dropped and counted. Throws IoError naming the path and assimp's
/// reason when the file is missing, unreadable or empty, and naming the path and the problem
/// (with the line, for OBJ and ASCII PLY) for malformed data, non-finite positions,
/// out-of-range indices or a file without triangles. Throws InputError (file:line:column) for
/// a file nested too deeply for assimp's parsers (io/nesting_guard.h), checked before assimp
/// reads it. With options.confine, throws IoError for a reference outside it.
ImportedMesh import_mesh(const std::filesystem::path& path, const MeshImportOptions& options = {});

}  // namespace illum::io
