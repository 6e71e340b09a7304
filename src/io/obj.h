// Wavefront OBJ files and their MTL material libraries, read by illum itself rather than by
// assimp: assimp 5.2 drops OBJ's smoothing groups (`s`), and it holds a big mesh several times
// over while it converts it. This reader streams the file through one bounded buffer into the
// final arrays. What is read, and how, is in docs/import.md ("OBJ / MTL").
#pragma once

#include "io/imported_mesh.h"

#include <filesystem>

namespace illum::io {

/// Reads an OBJ file and the MTL libraries it names, filling ImportedMesh as import_mesh does
/// for every format: the merged mesh and/or one part per (o/g name, material), in the order
/// they first appear; materials[0] is illum's default (faces before any `usemtl`, or naming a
/// material no library has), then every MTL material in the order the libraries define them.
///
/// Geometry: one vertex per distinct (v, vt, vn) triple that a kept triangle uses; polygons are
/// fans (0, i, i + 1) in the file's order; `vn` and `vt` values are kept exactly. Faces without
/// `vn` get the average of the unit normals of the faces around each position, honouring
/// smoothing groups: faces in different groups, or in different `o` objects, never share a
/// normal, and `s off` faces, and faces before the first `s` line, are flat (as Blender's OBJ
/// importer and tinyobjloader read them). Degenerate triangles are dropped and counted.
///
/// Throws IoError naming the path: a missing or unreadable file; a malformed line (with its
/// line number: a bad number, a bad or out-of-range index); a non-finite position, normal or
/// texture coordinate that a triangle uses; a malformed line in an MTL library (its path and
/// line); no triangles. A missing MTL library, an unknown material, statements illum does not
/// read and faces with fewer than three vertices are warnings (ImportedMesh::warnings).
ImportedMesh read_obj(const std::filesystem::path& path, const MeshImportOptions& options = {});

}  // namespace illum::io
