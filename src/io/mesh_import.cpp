// Mesh files through assimp, keeping what the file says: its normals, its triangles and their
// vertex order.
//
// Post-processing is limited to aiProcess_Triangulate on purpose. SortByPType, OptimizeMeshes,
// PreTransformVertices and FindDegenerates reorder or drop triangles; GenNormals and
// GenSmoothNormals replace the file's normals; JoinIdenticalVertices compares normals with a
// 1e-5 tolerance, so it could merge (and so change) normals that differ in the file. Vertices
// are joined here instead, only when position and normal are bit-identical.
#include "io/mesh_import.h"

#include <fmt/format.h>

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <unordered_map>

#include "core/error.h"

namespace illum::io {

namespace {

namespace fs = std::filesystem;

/// One vertex of the merged mesh, compared by the bits of its values.
struct VertexKey {
    std::array<uint32_t, 6> bits{};  // position xyz, normal xyz (zero when the file has none)
    bool has_normal = false;

    bool operator==(const VertexKey&) const = default;
};

struct VertexKeyHash {
    size_t operator()(const VertexKey& k) const {
        size_t h = k.has_normal ? 0x9e3779b97f4a7c15ull : 0;
        for (uint32_t b : k.bits) h = (h ^ b) * 0x100000001b3ull;
        return h;
    }
};

uint32_t float_bits(float x) {
    uint32_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
}

bool is_finite(const aiVector3D& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

class MeshMerger {
public:
    explicit MeshMerger(const fs::path& path) : m_path(path.string()) {}

    /// Appends every triangle of the node's meshes, then of its children, in file order.
    void add_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent) {
        aiMatrix4x4 world_from_node = parent * node.mTransformation;
        for (unsigned i = 0; i < node.mNumMeshes; ++i) {
            add_mesh(scene, *scene.mMeshes[node.mMeshes[i]], world_from_node);
        }
        for (unsigned i = 0; i < node.mNumChildren; ++i) {
            add_node(scene, *node.mChildren[i], world_from_node);
        }
    }

    /// Index of the first material used by a triangle that is not assimp's stand-in.
    std::optional<unsigned> first_material() const { return m_first_material; }

    scene::Mesh finish() {
        if (m_mesh.indices.empty()) {
            throw IoError(fmt::format("mesh file \"{}\" has no triangles", m_path));
        }
        compute_missing_normals();
        return std::move(m_mesh);
    }

private:
    std::string m_path;
    scene::Mesh m_mesh;
    std::vector<bool> m_has_normal;  // per merged vertex: the normal came from the file
    std::unordered_map<VertexKey, uint32_t, VertexKeyHash> m_index_of;
    std::optional<unsigned> m_first_material;

    void add_mesh(const aiScene& scene, const aiMesh& mesh, const aiMatrix4x4& world_from_mesh) {
        bool identity = world_from_mesh.IsIdentity();
        // Normals transform by the inverse transpose; renormalised, as GL_NORMALIZE does.
        aiMatrix3x3 normal_matrix = aiMatrix3x3(world_from_mesh).Inverse().Transpose();
        std::vector<uint32_t> remap(mesh.mNumVertices, UINT32_MAX);

        auto vertex = [&](unsigned v) -> uint32_t {
            if (remap[v] != UINT32_MAX) return remap[v];
            aiVector3D p = mesh.mVertices[v];
            if (!is_finite(p)) {
                throw IoError(
                    fmt::format("mesh file \"{}\": a vertex position is not finite: "
                                "({}, {}, {})",
                                m_path, p.x, p.y, p.z));
            }
            if (!identity) p = world_from_mesh * p;
            VertexKey key;
            aiVector3D n(0.0f);
            if (mesh.HasNormals()) {
                n = mesh.mNormals[v];
                if (!is_finite(n)) {
                    throw IoError(
                        fmt::format("mesh file \"{}\": a vertex normal is not finite: "
                                    "({}, {}, {})",
                                    m_path, n.x, n.y, n.z));
                }
                // A zero normal (OBJ faces without normals in a mesh with some) means "none".
                key.has_normal = n.SquareLength() > 0.0f;
                if (key.has_normal && !identity) n = (normal_matrix * n).Normalize();
            }
            if (!is_finite(p) || !is_finite(n)) {
                throw IoError(
                    fmt::format("mesh file \"{}\": a vertex is not finite after the "
                                "file's node transform",
                                m_path));
            }
            if (!key.has_normal) n = aiVector3D(0.0f);
            key.bits = {float_bits(p.x), float_bits(p.y), float_bits(p.z),
                        float_bits(n.x), float_bits(n.y), float_bits(n.z)};
            auto [it, inserted] =
                m_index_of.try_emplace(key, static_cast<uint32_t>(m_mesh.positions.size()));
            if (inserted) {
                m_mesh.positions.emplace_back(p.x, p.y, p.z);
                m_mesh.normals.emplace_back(n.x, n.y, n.z);
                m_has_normal.push_back(key.has_normal);
            }
            remap[v] = it->second;
            return it->second;
        };

        bool any_triangle = false;
        for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
            const aiFace& face = mesh.mFaces[f];
            if (face.mNumIndices != 3) continue;  // points and lines: nothing to shade
            for (unsigned k = 0; k < 3; ++k) {
                if (face.mIndices[k] >= mesh.mNumVertices) {
                    throw IoError(fmt::format(
                        "mesh file \"{}\": face {} of mesh \"{}\" uses "
                        "vertex {}, but the mesh has {} vertices",
                        m_path, f, mesh.mName.C_Str(), face.mIndices[k], mesh.mNumVertices));
                }
            }
            for (unsigned k = 0; k < 3; ++k) m_mesh.indices.push_back(vertex(face.mIndices[k]));
            any_triangle = true;
        }
        if (any_triangle && !m_first_material && mesh.mMaterialIndex < scene.mNumMaterials) {
            aiString name;
            scene.mMaterials[mesh.mMaterialIndex]->Get(AI_MATKEY_NAME, name);
            if (std::strcmp(name.C_Str(), AI_DEFAULT_MATERIAL_NAME) != 0) {
                m_first_material = mesh.mMaterialIndex;
            }
        }
    }

    /// Vertices without a normal from the file get the normalised average of the unit normals
    /// of the triangles around them. Vertices are joined by position, so neighbours share them.
    void compute_missing_normals() {
        std::vector<Vec3> sum(m_mesh.positions.size(), Vec3(0.0f));
        std::vector<Vec3> first(m_mesh.positions.size(), Vec3(0.0f));
        for (size_t t = 0; t < m_mesh.triangle_count(); ++t) {
            Vec3 n = m_mesh.face_normal(t);
            for (size_t k = 0; k < 3; ++k) {
                uint32_t v = m_mesh.indices[3 * t + k];
                sum[v] += n;
                if (first[v] == Vec3(0.0f)) first[v] = n;
            }
        }
        for (size_t v = 0; v < m_mesh.positions.size(); ++v) {
            if (m_has_normal[v]) continue;
            float len = glm::length(sum[v]);
            // Opposite faces cancel on thin sheets: fall back to one face's normal, and to +z
            // for a vertex of degenerate triangles only (such triangles cover no pixel).
            if (len > 1e-6f) {
                m_mesh.normals[v] = sum[v] / len;
            } else if (first[v] != Vec3(0.0f)) {
                m_mesh.normals[v] = first[v];
            } else {
                m_mesh.normals[v] = Vec3(0.0f, 0.0f, 1.0f);
            }
        }
    }
};

Color get_color(const aiMaterial& m, const char* key, unsigned type, unsigned index,
                Color fallback) {
    aiColor3D c;
    if (m.Get(key, type, index, c) != AI_SUCCESS) return fallback;
    return Color(c.r, c.g, c.b);
}

scene::Material convert_material(const aiMaterial& m) {
    scene::Material out;  // OpenGL's defaults for anything the file leaves out
    aiString name;
    if (m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) out.name = name.C_Str();
    out.ambient = get_color(m, AI_MATKEY_COLOR_AMBIENT, out.ambient);
    out.diffuse = get_color(m, AI_MATKEY_COLOR_DIFFUSE, out.diffuse);
    out.specular = get_color(m, AI_MATKEY_COLOR_SPECULAR, out.specular);
    out.emission = get_color(m, AI_MATKEY_COLOR_EMISSIVE, out.emission);
    float shininess = 0.0f;
    // MTL's Ns is the Phong exponent itself, so it is kept as it is.
    if (m.Get(AI_MATKEY_SHININESS, shininess) == AI_SUCCESS && std::isfinite(shininess) &&
        shininess >= 0.0f) {
        out.shininess = shininess;
    }
    return out;
}

}  // namespace

ImportedMesh import_mesh(const std::filesystem::path& path) {
    std::error_code ec;
    fs::file_status status = fs::status(path, ec);
    if (!fs::exists(status)) {
        throw IoError(fmt::format("cannot open mesh file \"{}\": no such file", path.string()));
    }
    if (fs::is_directory(status)) {
        throw IoError(fmt::format("cannot open mesh file \"{}\": is a directory", path.string()));
    }
    if (std::ifstream probe(path, std::ios::binary); !probe) {
        // assimp would only say "Unable to open file"; the system says why.
        throw IoError(
            fmt::format("cannot open mesh file \"{}\": {}", path.string(), std::strerror(errno)));
    }

    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(path.string(), aiProcess_Triangulate);
    if (!scene || !scene->mRootNode) {
        throw IoError(fmt::format("cannot import mesh file \"{}\": {}", path.string(),
                                  importer.GetErrorString()));
    }
    MeshMerger merger(path);
    merger.add_node(*scene, *scene->mRootNode, aiMatrix4x4());
    ImportedMesh out;
    out.mesh = merger.finish();
    if (auto m = merger.first_material()) out.material = convert_material(*scene->mMaterials[*m]);
    return out;
}

}  // namespace illum::io
