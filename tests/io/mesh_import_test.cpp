#include "io/mesh_import.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"

namespace illum::io {
namespace {

const std::filesystem::path data_dir =
    std::filesystem::path(ILLUM_SOURCE_DIR) / "tests/data/scenes";
const std::filesystem::path import_dir =
    std::filesystem::path(ILLUM_SOURCE_DIR) / "tests/data/import";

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
    // No illum line: nothing is changed for it (assimp would say 1, which drops Ks).
    EXPECT_EQ(m.material->illum_model, -1);
    EXPECT_EQ(m.material->opacity, 1.0f);
    EXPECT_EQ(m.material->ior, 1.0f);
    EXPECT_EQ(m.material->texture.file, "");
}

/// The material of `name` in the import, or a failure.
const scene::Material& material_named(const ImportedMesh& m, const std::string& name) {
    for (const scene::Material& mat : m.materials) {
        if (mat.name == name) return mat;
    }
    ADD_FAILURE() << "no material " << name;
    static const scene::Material none;
    return none;
}

TEST(MeshImport, MtlKeysAndIllumModels) {
    ImportedMesh m = import_mesh(import_dir / "multi.obj");
    const scene::Material& matte = material_named(m, "matte");  // illum 1: no highlight
    EXPECT_EQ(matte.ambient, Color(0.25f));
    EXPECT_EQ(matte.diffuse, Color(0.5f, 0.25f, 0.125f));
    EXPECT_EQ(matte.specular, Color(0.0f));
    EXPECT_EQ(matte.shininess, 10.0f);
    EXPECT_EQ(matte.illum_model, 1);

    const scene::Material& shiny = material_named(m, "shiny");  // illum 2
    EXPECT_EQ(shiny.diffuse, Color(0.75f, 0.5f, 0.25f));
    EXPECT_EQ(shiny.specular, Color(0.5f));
    EXPECT_EQ(shiny.shininess, 500.0f);  // Ns kept beyond OpenGL's 128
    EXPECT_EQ(shiny.emission, Color(0.125f, 0, 0));
    EXPECT_EQ(shiny.texture.file, (import_dir / "textures/shiny.png").string());
    EXPECT_EQ(shiny.reflectivity, Color(0.0f));
    EXPECT_EQ(shiny.illum_model, 2);

    const scene::Material& glass = material_named(m, "glass");  // illum 7, d 0.25 then Tr 0.5
    EXPECT_EQ(glass.ior, 1.5f);
    EXPECT_EQ(glass.opacity, 0.25f);  // d wins over Tr (assimp alone gives the last: 0.5)
    EXPECT_EQ(glass.reflectivity, Color(1.0f));     // Ks
    EXPECT_EQ(glass.transmission, Color(1.0f));     // Tf, 1 1 1 when not given
    EXPECT_EQ(glass.illum_model, 7);

    const scene::Material& mirror = material_named(m, "mirror");  // illum 3, Tr 0.125
    EXPECT_EQ(mirror.opacity, 0.875f);
    EXPECT_EQ(mirror.reflectivity, Color(0.75f));
    EXPECT_EQ(mirror.transmission, Color(0.0f));
    EXPECT_EQ(mirror.specular, Color(0.75f));

    const scene::Material& lamp = material_named(m, "lamp");  // illum 0: Kd, unlit
    EXPECT_EQ(lamp.emission, Color(1, 0.5f, 0.25f));
    EXPECT_EQ(lamp.ambient, Color(0.0f));
    EXPECT_EQ(lamp.diffuse, Color(0.0f));
    EXPECT_EQ(lamp.specular, Color(0.0f));
    EXPECT_EQ(lamp.illum_model, 0);
}

TEST(MeshImport, SeveralMaterialsGivePerTriangleIndices) {
    ImportedMesh m = import_mesh(import_dir / "multi.obj");
    ASSERT_EQ(m.mesh.triangle_count(), 7u);
    ASSERT_EQ(m.triangle_material.size(), 7u);
    std::vector<std::string> names;
    for (uint32_t i : m.triangle_material) names.push_back(m.materials[i].name);
    EXPECT_EQ(names, (std::vector<std::string>{"matte", "matte", "shiny", "glass", "glass",
                                               "mirror", "lamp"}));
    ASSERT_TRUE(m.material.has_value());
    EXPECT_EQ(m.material->name, "matte");  // the first one, as before
    EXPECT_TRUE(m.parts.empty());          // only when asked for
    // assimp's stand-in for faces without usemtl is not the file's.
    EXPECT_FALSE(m.is_file_material[0]);
    EXPECT_EQ(m.materials[0].to_string(), scene::Material{}.to_string());
}

TEST(MeshImport, PartsOnRequest) {
    MeshImportOptions options;
    options.merged = false;
    options.parts = true;
    ImportedMesh m = import_mesh(import_dir / "multi.obj", options);
    EXPECT_TRUE(m.mesh.indices.empty());
    ASSERT_EQ(m.parts.size(), 5u);
    EXPECT_EQ(m.parts[2].name, "panel/glass");
    EXPECT_EQ(m.materials[m.parts[2].material].name, "glass");
    // f 1 5 6 2 -> (1 5 6), (1 6 2)
    const scene::Mesh& glass = m.parts[2].mesh;
    std::vector<Vec3> corners;
    for (uint32_t i : glass.indices) corners.push_back(glass.positions[i]);
    EXPECT_EQ(corners, (std::vector<Vec3>{{0, 0, 0}, {0, 0, -1}, {1, 0, -1},
                                          {0, 0, 0}, {1, 0, -1}, {1, 0, 0}}));
    for (const Vec3& n : glass.normals) EXPECT_EQ(n, Vec3(0, -1, 0));  // computed: faces -y
}

TEST(MeshImport, ReadsAsciiPly) {
    ImportedMesh m = import_mesh(import_dir / "square.ply");
    ASSERT_EQ(m.mesh.triangle_count(), 2u);
    ASSERT_EQ(m.mesh.vertex_count(), 4u);
    const Vec3 v[] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const int order[] = {0, 1, 2, 0, 2, 3};
    for (size_t i = 0; i < 6; ++i) {
        EXPECT_EQ(m.mesh.positions[m.mesh.indices[i]], v[order[i]]) << i;
        EXPECT_EQ(m.mesh.normals[m.mesh.indices[i]], Vec3(0, 0, 1)) << i;
    }
    EXPECT_FALSE(m.material.has_value());  // PLY has no materials; assimp's white is not kept
}

TEST(MeshImport, ReadsAsciiStl) {
    ImportedMesh m = import_mesh(import_dir / "wedge.stl");
    ASSERT_EQ(m.mesh.triangle_count(), 2u);
    const Vec3 v[] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {0, 0, -1}, {1, 0, 0}};
    for (size_t i = 0; i < 6; ++i) {
        EXPECT_EQ(m.mesh.positions[m.mesh.indices[i]], v[i]) << i;
        // STL's facet normals become the corners' normals, so the shared corners split.
        EXPECT_EQ(m.mesh.normals[m.mesh.indices[i]], i < 3 ? Vec3(0, 0, 1) : Vec3(0, -1, 0))
            << i;
    }
    EXPECT_EQ(m.mesh.vertex_count(), 6u);
    EXPECT_FALSE(m.material.has_value());
}

TEST(MeshImport, DropsAndCountsDegenerateTriangles) {
    ImportedMesh m = import_mesh(import_dir / "degenerate.obj");
    EXPECT_EQ(m.degenerate_triangles, 2u);  // f 1 2 2 (repeated) and f 1 2 4 (collinear)
    ASSERT_EQ(m.mesh.triangle_count(), 2u);
    EXPECT_EQ(m.mesh.positions[m.mesh.indices[3]], Vec3(1, 0, 0));  // f 2 1 3 kept, in order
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

TEST(MeshImport, RejectsOffCountsTheFileCannotHold) {
    // assimp 5.2 would allocate for the claimed count first (gigabytes).
    std::filesystem::path path = import_dir / "huge_counts.off";
    EXPECT_EQ(import_error(path), "cannot import mesh file \"" + path.string() +
                                      "\": it declares 3535352353586 vertices and 1 faces, more "
                                      "than its " +
                                      std::to_string(std::filesystem::file_size(path)) +
                                      " bytes can hold");
}

TEST(MeshImport, AllDegenerateIsNoTriangles) {
    std::filesystem::path path = import_dir / "all_degenerate.stl";
    EXPECT_EQ(import_error(path), "mesh file \"" + path.string() +
                                      "\" has no triangles (1 degenerate triangle dropped)");
}

}  // namespace
}  // namespace illum::io
