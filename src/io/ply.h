// PLY files (Turk's polygon file format, the format of big scans) read straight into a
// scene::Mesh: ascii, binary_little_endian and binary_big_endian, version 1.0.
//
// Our own reader rather than assimp's: assimp builds a tree of every value of the file before
// anything is converted (several hundred bytes per triangle and seconds for a 10-million
// triangle scan); this one streams the file through one bounded buffer into the final arrays.
#pragma once

#include "scene/mesh.h"

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace illum::io {

struct PlyMesh {
    /// Positions, indices and, when the file has them, normals (only when nx, ny and nz all
    /// exist; kept exactly as written) and texture coordinates (s t, u v, texture_u texture_v or
    /// texture_s texture_t, as written: PLY writers use OpenGL's convention, (0, 0) at the
    /// bottom left). One vertex per vertex of the file: vertices are never joined or reordered.
    /// Polygons are fans (0, i, i + 1) in the file's order, keeping their orientation.
    scene::Mesh mesh;
    /// Zero-area triangles (two corners at one position, or three collinear corners: the cross
    /// product, exact in double, is zero) that were dropped, as io::import_mesh counts them.
    size_t degenerate_triangles = 0;
    std::string format;  ///< "PLY ascii 1.0", "PLY binary_little_endian 1.0", ...
    /// Things read but not used (faces with fewer than 3 vertices, a partial normal, data after
    /// the last element, ...), one line each.
    std::vector<std::string> warnings;
};

/// Reads a PLY file. Elements other than `vertex` and `face` are skipped, and so are vertex
/// properties other than the position, normal and texture coordinates, and face properties
/// other than `vertex_indices` (or `vertex_index`).
///
/// Throws IoError naming the path and the problem (with the line for ascii data, the element
/// and its index for binary data): a missing or unreadable file, not a PLY file, an unknown
/// format or type, counts that the file's size cannot hold (checked before anything is
/// allocated), truncated data, a non-finite position, normal or texture coordinate, an index
/// out of range, more than 2^32 - 1 vertices, or no triangles at all.
PlyMesh read_ply(const std::filesystem::path& path);

}  // namespace illum::io
