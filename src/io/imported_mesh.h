// What a model file import gives: the merged mesh and/or its parts, the file's materials,
// embedded textures, camera and lights (import_mesh in io/mesh_import.h, and the readers it
// dispatches to: io/obj.h, io/ply.h, assimp).
#pragma once

#include "scene/camera.h"
#include "scene/light.h"
#include "scene/material.h"
#include "scene/mesh.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace illum::io {

/// One assimp mesh as placed by one node (OBJ: one (o/g name, material) of the file): one
/// material, positions and normals in world space (the node transforms applied, normals by the
/// inverse transpose and renormalised).
struct MeshPart {
    std::string name;       ///< the node's name; "node/mesh" when the node holds several meshes
    scene::Mesh mesh;       ///< world space, triangles in file order
    uint32_t material = 0;  ///< index into ImportedMesh::materials
};

/// What import_mesh builds. Both layouts by default would hold the geometry twice, so the
/// merged mesh is on and the parts are off unless asked for.
struct MeshImportOptions {
    bool merged = true;  ///< fill ImportedMesh::mesh and triangle_material
    bool parts = false;  ///< fill ImportedMesh::parts
    /// False when the caller recomputes every normal (a scene's `normals` key): OBJ's smoothing
    /// groups then split no vertices (faces without `vn` are read as one smooth surface).
    bool file_normals = true;
    /// When set, every file that the model names (glTF buffers and images, OBJ mtllib, MTL
    /// and other texture maps, anything assimp opens besides the model itself) must resolve
    /// inside this folder, symlinks followed; one outside is refused with an IoError naming
    /// it, the model and the folder (rules::check_confined). Empty: no confinement.
    std::filesystem::path confine;
};

struct ImportedMesh {
    scene::Mesh mesh;  ///< all of the file's meshes merged, triangles in file order
    /// The file's first material used by a triangle (OBJ: from its MTL), if it has one.
    std::optional<scene::Material> material;
    /// Every material of the file, in the file's order (assimp's index). Formats without
    /// materials (PLY, STL) and assimp's stand-in for faces without one get illum's default
    /// scene::Material{} here, with `is_file_material` false.
    std::vector<scene::Material> materials;
    std::vector<bool> is_file_material;  ///< per entry of `materials`
    /// Textures embedded in the file (glTF's GLB buffers and data URIs, FBX), decoded as sRGB;
    /// a material's TextureMap::index refers here. Textures in separate files are only named
    /// (TextureMap::file, resolved against the model's folder) and loaded by the caller.
    std::vector<scene::Texture> textures;
    /// Per triangle of `mesh`: index into `materials`. Empty when every triangle uses
    /// materials[0] and the file has no materials (PLY: 4 bytes per triangle saved on scans).
    std::vector<uint32_t> triangle_material;
    /// One per (node, assimp mesh), in depth-first node order; empty unless options.parts.
    std::vector<MeshPart> parts;
    /// Zero-area triangles (two corners at one position, or three collinear corners) that
    /// were dropped; the caller reports the count.
    size_t degenerate_triangles = 0;
    /// assimp's name for the importer that read the file; "Wavefront Object (illum)" and
    /// "PLY ..." for illum's own readers
    std::string format;

    /// The file's first camera (glTF), world space; `far` is 0 when the file gives none
    /// (glTF's infinite projection), for the caller to choose.
    std::optional<scene::Camera> camera;
    float camera_aspect = 0.0f;  ///< the camera's width / height; 0 = not given
    /// The file's lights (glTF KHR_lights_punctual), world space, mapped as docs/import.md says.
    std::vector<scene::Light> lights;
    /// Things read but not honoured (an area light, an orthographic camera), one line each.
    std::vector<std::string> warnings;
};

}  // namespace illum::io
