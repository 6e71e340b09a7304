#include "io/mesh_import.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"

namespace illum::io {
namespace {

const std::filesystem::path data_dir =
    std::filesystem::path(ILLUM_SOURCE_DIR) / "tests/data/scenes";

/// The IoError message of importing `file`, or "" when it imports.
std::string import_error(const std::filesystem::path& path) {
    try {
        import_mesh(path);
    } catch (const IoError& e) {
        return e.what();
    }
    return "";
}

TEST(MeshImport, KeepsNormalsAndTriangleOrderExactly) {
    ImportedMesh m = import_mesh(data_dir / "normals.obj");
    const Vec3 v[] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                      {2, 0, 0}, {3, 0, 0}, {3, 1, 0}, {2, 1, 0}};
    const Vec3 n[] = {
        {0.5f, 0.25f, 2.0f}, {0, 0, 1}, {0.375f, -0.625f, 0.75f}, {-0.5f, 0.125f, 4.0f}};
    // (vertex, normal) per corner, 1-based as in the file; the quad 5 6 7 8 becomes 5 6 7, 5 7 8.
    const int corners[][2] = {{1, 1}, {2, 2}, {3, 3}, {3, 3}, {4, 4}, {1, 1},
                              {1, 2}, {3, 2}, {4, 2}, {5, 1}, {6, 2}, {7, 3},
                              {5, 1}, {7, 3}, {8, 4}, {7, 4}, {6, 4}, {5, 4}};
    ASSERT_EQ(m.mesh.indices.size(), std::size(corners));
    ASSERT_EQ(m.mesh.normals.size(), m.mesh.positions.size());
    for (size_t i = 0; i < std::size(corners); ++i) {
        uint32_t index = m.mesh.indices[i];
        EXPECT_EQ(m.mesh.positions[index], v[corners[i][0] - 1]) << "corner " << i;
        EXPECT_EQ(m.mesh.normals[index], n[corners[i][1] - 1]) << "corner " << i;
    }
    // Identical (position, normal) corners share a vertex; a different normal splits it.
    EXPECT_EQ(m.mesh.indices[0], m.mesh.indices[5]);
    EXPECT_NE(m.mesh.indices[0], m.mesh.indices[6]);
    EXPECT_EQ(m.mesh.vertex_count(), 14u);  // distinct (position, normal) pairs
    EXPECT_FALSE(m.material.has_value());
}

TEST(MeshImport, AveragesFaceNormalsWhenTheFileHasNone) {
    ImportedMesh m = import_mesh(data_dir / "tetra.obj");
    ASSERT_EQ(m.mesh.triangle_count(), 4u);
    ASSERT_EQ(m.mesh.vertex_count(), 4u);  // joined by position, so neighbours are shared
    const Vec3 slanted = glm::normalize(Vec3(1, 1, 1));
    auto normal_at = [&](Vec3 p) {
        for (size_t i = 0; i < m.mesh.vertex_count(); ++i) {
            if (m.mesh.positions[i] == p) return m.mesh.normals[i];
        }
        ADD_FAILURE() << "no vertex at " << to_string(p);
        return Vec3(0.0f);
    };
    auto near = [](Vec3 a, Vec3 b) { return glm::length(a - b) < 1e-6f; };
    EXPECT_TRUE(near(normal_at({0, 0, 0}), -slanted));
    EXPECT_TRUE(
        near(normal_at({1, 0, 0}), glm::normalize(Vec3(0, 0, -1) + Vec3(0, -1, 0) + slanted)));
    EXPECT_TRUE(
        near(normal_at({0, 0, 1}), glm::normalize(Vec3(0, -1, 0) + Vec3(-1, 0, 0) + slanted)));
    // The file's order: f 1 3 2 first.
    EXPECT_EQ(m.mesh.positions[m.mesh.indices[1]], Vec3(0, 1, 0));
    EXPECT_EQ(m.mesh.positions[m.mesh.indices[2]], Vec3(1, 0, 0));
}

TEST(MeshImport, ReadsTheMtlMaterial) {
    ImportedMesh m = import_mesh(data_dir / "red.obj");
    ASSERT_TRUE(m.material.has_value());
    EXPECT_EQ(m.material->name, "red_plastic");
    EXPECT_EQ(m.material->ambient, Color(0.125f, 0, 0));
    EXPECT_EQ(m.material->diffuse, Color(0.75f, 0, 0));
    EXPECT_EQ(m.material->specular, Color(0.5f));
    EXPECT_EQ(m.material->emission, Color(0, 0, 0.25f));
    EXPECT_EQ(m.material->shininess, 32.0f);
}

TEST(MeshImport, MissingFileNamesThePath) {
    std::filesystem::path path = data_dir / "no_such_mesh.obj";
    EXPECT_EQ(import_error(path), "cannot open mesh file \"" + path.string() + "\": no such file");
}

TEST(MeshImport, AssimpFailureIncludesItsReason) {
    std::filesystem::path path = data_dir / "not_a_mesh.xyz";
    EXPECT_EQ(import_error(path), "cannot import mesh file \"" + path.string() +
                                      "\": No suitable reader found for the file format of "
                                      "file \"" +
                                      path.string() + "\".");
}

TEST(MeshImport, RejectsNanPositions) {
    std::filesystem::path path = data_dir / "nan.obj";
    EXPECT_EQ(import_error(path),
              "mesh file \"" + path.string() + "\": a vertex position is not finite: (nan, 0, 0)");
}

TEST(MeshImport, RejectsOutOfRangeIndices) {
    std::filesystem::path path = data_dir / "bad_index.obj";
    // assimp's OBJ reader catches this one; the importer checks again for other formats.
    EXPECT_EQ(import_error(path),
              "cannot import mesh file \"" + path.string() + "\": OBJ: vertex index out of range");
}

TEST(MeshImport, RejectsFilesWithoutTriangles) {
    std::filesystem::path path = data_dir / "lines_only.obj";
    EXPECT_EQ(import_error(path), "mesh file \"" + path.string() + "\" has no triangles");
}

}  // namespace
}  // namespace illum::io
