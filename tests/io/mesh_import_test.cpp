#include "io/mesh_import.h"

#include "core/error.h"
#include "support/test_png.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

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
    EXPECT_EQ(glass.reflectivity, Color(1.0f));  // Ks
    EXPECT_EQ(glass.transmission, Color(1.0f));  // Tf, 1 1 1 when not given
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
    EXPECT_EQ(corners, (std::vector<Vec3>{
                           {0, 0, 0}, {0, 0, -1}, {1, 0, -1}, {0, 0, 0}, {1, 0, -1}, {1, 0, 0}}));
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
        EXPECT_EQ(m.mesh.normals[m.mesh.indices[i]], i < 3 ? Vec3(0, 0, 1) : Vec3(0, -1, 0)) << i;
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
    // illum's OBJ reader names the line; the assimp path checks again for other formats.
    EXPECT_EQ(import_error(path), "OBJ file \"" + path.string() +
                                      "\": line 5: vertex index 9 is out of range: the file has 3 "
                                      "vertices");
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

// ---- texture coordinates and textures --------------------------------------------------------

namespace fs = std::filesystem;
using Bytes = std::vector<uint8_t>;

/// Where Debian's assimp-testmodels puts its files; empty when it is not installed.
fs::path testmodels_dir() {
    for (const char* dir : {"/usr/share/assimp/models", "/usr/share/assimp-testmodels"}) {
        if (fs::is_directory(fs::path(dir) / "glTF2")) return dir;
    }
    return {};
}

Bytes read_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

uint32_t be32(const Bytes& b, size_t at) {
    return uint32_t{b[at]} << 24 | uint32_t{b[at + 1]} << 16 | uint32_t{b[at + 2]} << 8 |
           uint32_t{b[at + 3]};
}

/// The width and height in the IHDR of the first PNG found in `bytes` at or after `from`.
std::pair<int, int> png_size(const Bytes& bytes, size_t from = 0) {
    const uint8_t signature[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    auto it = std::search(bytes.begin() + static_cast<ptrdiff_t>(from), bytes.end(),
                          std::begin(signature), std::end(signature));
    size_t at = static_cast<size_t>(it - bytes.begin());
    if (at + 24 > bytes.size()) {
        ADD_FAILURE() << "no PNG found";
        return {0, 0};
    }
    EXPECT_EQ(std::string(bytes.begin() + static_cast<ptrdiff_t>(at + 12),
                          bytes.begin() + static_cast<ptrdiff_t>(at + 16)),
              "IHDR");
    return {static_cast<int>(be32(bytes, at + 16)), static_cast<int>(be32(bytes, at + 20))};
}

/// An 8-bit RGB PNG; `rgb` holds the rows top first.
Bytes make_rgb_png(int width, int height, const Bytes& rgb) {
    return test::make_png(width, height, 8, 2, rgb);
}

std::string base64(const Bytes& data) {
    static const char digits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < data.size(); i += 3) {
        uint32_t n = uint32_t{data[i]} << 16;
        if (i + 1 < data.size()) n |= uint32_t{data[i + 1]} << 8;
        if (i + 2 < data.size()) n |= data[i + 2];
        out += digits[(n >> 18) & 63];
        out += digits[(n >> 12) & 63];
        out += i + 1 < data.size() ? digits[(n >> 6) & 63] : '=';
        out += i + 2 < data.size() ? digits[n & 63] : '=';
    }
    return out;
}

void append_floats(Bytes& out, std::initializer_list<float> values) {
    for (float v : values) {
        uint8_t b[4];
        std::memcpy(b, &v, 4);
        out.insert(out.end(), b, b + 4);
    }
}

/// The texture coordinates of the mesh's triangles, corner by corner.
std::vector<Vec2> corner_uvs(const scene::Mesh& m) {
    std::vector<Vec2> out;
    for (uint32_t i : m.indices) out.push_back(m.uvs[i]);
    return out;
}

/// A fresh folder per test under ILLUM_TEST_OUTPUT_DIR for the files it writes.
class MeshImportFiles : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::path(ILLUM_TEST_OUTPUT_DIR) / "mesh_import_test" / info->name();
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
    }
    fs::path write(const std::string& name, std::string_view text) {
        fs::path path = m_dir / name;
        std::ofstream out(path, std::ios::binary);
        out << text;
        return path;
    }
    fs::path write(const std::string& name, const Bytes& bytes) {
        return write(name,
                     std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
    }
    /// A glTF of unindexed triangles (no normals) with `positions` (xyz each) and glTF texture
    /// coordinates `uvs` (st each; glTF: (0, 0) is the image's top left), its material's base
    /// colour texture at `image_uri`.
    fs::path write_gltf(const std::string& name, const std::string& image_uri,
                        const std::vector<float>& positions, const std::vector<float>& uvs) {
        size_t count = positions.size() / 3;
        EXPECT_EQ(uvs.size(), 2 * count);
        Bytes buffer;
        for (float v : positions) append_floats(buffer, {v});
        for (float v : uvs) append_floats(buffer, {v});
        std::string json = R"({
  "asset": {"version": "2.0"},
  "scene": 0,
  "scenes": [{"nodes": [0]}],
  "nodes": [{"name": "tri", "mesh": 0}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "material": 0}]}],
  "materials": [{"name": "painted",
                 "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0}}],
  "textures": [{"source": 0}],
  "images": [{"uri": ")" + image_uri +
                           R"("}],
  "buffers": [{"byteLength": )" +
                           std::to_string(buffer.size()) +
                           R"(, "uri": "data:application/octet-stream;base64,)" + base64(buffer) +
                           R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": )" +
                           std::to_string(12 * count) + R"(},
                  {"buffer": 0, "byteOffset": )" +
                           std::to_string(12 * count) + R"(, "byteLength": )" +
                           std::to_string(8 * count) + R"(}],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": )" +
                           std::to_string(count) +
                           R"(, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 1]},
    {"bufferView": 1, "componentType": 5126, "count": )" +
                           std::to_string(count) +
                           R"(, "type": "VEC2"}
  ]
})";
        return write(name, json);
    }
    /// One triangle: corners (0, 0, 0), (1, 0, 0), (0, 1, 0) with glTF texture coordinates
    /// (0.25, 0.125), (0.75, 0.125), (0.25, 0.5).
    fs::path write_gltf(const std::string& name, const std::string& image_uri) {
        return write_gltf(name, image_uri, {0, 0, 0, 1, 0, 0, 0, 1, 0},
                          {0.25f, 0.125f, 0.75f, 0.125f, 0.25f, 0.5f});
    }
    fs::path m_dir;
};

TEST(MeshImportTextures, GlbEmbeddedTextureIsDecoded) {
    fs::path dir = testmodels_dir();
    if (dir.empty()) GTEST_SKIP() << "assimp-testmodels is not installed";
    fs::path glb = dir / "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";
    auto [width, height] = png_size(read_bytes(glb));  // the PNG in the GLB's binary chunk
    ImportedMesh m = import_mesh(glb);
    ASSERT_EQ(m.textures.size(), 1u);
    ASSERT_TRUE(m.material.has_value());
    EXPECT_EQ(m.material->texture.file, "*0");
    EXPECT_EQ(m.material->texture.index, 0);
    EXPECT_EQ(m.textures[0].width(), width);
    EXPECT_EQ(m.textures[0].height(), height);
    EXPECT_NE(m.textures[0].name.find(glb.string()), std::string::npos) << m.textures[0].name;
    EXPECT_EQ(m.mesh.triangle_count(), 12u);
    EXPECT_EQ(m.mesh.vertex_count(), 24u);  // 4 per face: each face has its own normal
    ASSERT_EQ(m.mesh.uvs.size(), m.mesh.positions.size());
    // TEXCOORD_0's accessor says min [0, 0], max [6, 1]: s repeats the logo, t stays in [0, 1]
    // after the flip.
    for (const Vec2& uv : m.mesh.uvs) {
        EXPECT_TRUE(uv.x >= 0 && uv.x <= 6 && uv.y >= 0 && uv.y <= 1) << to_string(uv);
    }
}

// The glTF sampler reaches the texture: BoxTextured.gltf's says magFilter 9729 (LINEAR),
// minFilter 9986 (NEAREST_MIPMAP_LINEAR), wrapS 33648 (MIRRORED_REPEAT), wrapT 33071
// (CLAMP_TO_EDGE); the material is glTF's metallic-roughness.
TEST(MeshImportTextures, GltfSamplerIsRead) {
    fs::path dir = testmodels_dir();
    if (dir.empty()) GTEST_SKIP() << "assimp-testmodels is not installed";
    ImportedMesh gltf = import_mesh(dir / "glTF2/BoxTextured-glTF/BoxTextured.gltf");
    ASSERT_TRUE(gltf.material.has_value());
    const scene::TextureSampler& s = gltf.material->texture.sampler;
    EXPECT_EQ(s.mag_filter, scene::TextureFilter::Linear);
    EXPECT_EQ(s.min_filter, scene::TextureFilter::NearestMipmapLinear);
    EXPECT_EQ(s.wrap_s, scene::TextureWrap::MirroredRepeat);
    EXPECT_EQ(s.wrap_t, scene::TextureWrap::ClampToEdge);
    EXPECT_TRUE(gltf.material->pbr.has_value());
}

// KHR_texture_transform as illum's texture matrix (t up, rotation counter-clockwise): Khronos'
// TextureTransformTest.gltf (in assimp-testmodels), whose rendered arrows point at "correct"
// (docs/import.md). Its material "All" has offset (-0.2, -0.1), rotation 0.3 rad and scale
// 1.5: scale 1.5, rotation 0.3 rad, offset (o.x + sin r s.y, 1 - cos r s.y - o.y).
TEST(MeshImportTextures, GltfTextureTransformBecomesTheTextureMatrix) {
    fs::path dir = testmodels_dir();
    if (dir.empty()) GTEST_SKIP() << "assimp-testmodels is not installed";
    ImportedMesh m = import_mesh(dir / "glTF2/textureTransform/TextureTransformTest.gltf");
    auto find = [&](const std::string& name) -> const scene::Material* {
        for (const scene::Material& mat : m.materials) {
            if (mat.name == name) return &mat;
        }
        return nullptr;
    };
    const scene::Material* all = find("All");
    ASSERT_NE(all, nullptr);
    const double r = 0.3;
    EXPECT_NEAR(all->texture.scale.x, 1.5, 1e-5);
    EXPECT_NEAR(all->texture.scale.y, 1.5, 1e-5);
    EXPECT_NEAR(all->texture.rotation, r * 180.0 / M_PI, 1e-4);
    EXPECT_NEAR(all->texture.offset.x, -0.2 + std::sin(r) * 1.5, 1e-5);
    EXPECT_NEAR(all->texture.offset.y, 1.0 - std::cos(r) * 1.5 + 0.1, 1e-5);
    const scene::Material* v = find("Offset V");
    ASSERT_NE(v, nullptr);
    EXPECT_NEAR(v->texture.offset.x, 0.0, 1e-6);
    EXPECT_NEAR(v->texture.offset.y, -0.5, 1e-6);  // t up: glTF's +0.5 down the image
    EXPECT_EQ(v->texture.rotation, 0.0f);
    // The matrix maps illum's coordinate of a glTF one, (s, 1 - t), to (s', 1 - t') of the
    // glTF transform's result.
    const Vec2 gltf(0.3f, 0.8f);
    const double c = std::cos(r), sn = std::sin(r);
    const double gs = 1.5 * gltf.x, gt = 1.5 * gltf.y;
    const double ts = c * gs + sn * gt - 0.2, tt = -sn * gs + c * gt - 0.1;  // T R S
    const Vec2 mine = all->texture.matrix().apply(Vec2(gltf.x, 1.0f - gltf.y));
    EXPECT_NEAR(mine.x, ts, 1e-5);
    EXPECT_NEAR(mine.y, 1.0 - tt, 1e-5);
}

TEST(MeshImportTextures, GltfWithExternalTextureOnlyNamesIt) {
    fs::path dir = testmodels_dir();
    if (dir.empty()) GTEST_SKIP() << "assimp-testmodels is not installed";
    fs::path folder = dir / "glTF2/BoxTextured-glTF";
    ImportedMesh gltf = import_mesh(folder / "BoxTextured.gltf");
    EXPECT_TRUE(gltf.textures.empty());
    ASSERT_TRUE(gltf.material.has_value());
    EXPECT_EQ(gltf.material->texture.file, (folder / "CesiumLogoFlat.png").string());
    EXPECT_EQ(gltf.material->texture.index, -1);
    // Corner k's coordinate is TEXCOORD_0[index k] with t flipped. From BoxTextured.gltf: the
    // indices are 36 unsigned shorts at byte 768 of BoxTextured0.bin, TEXCOORD_0 24 float
    // pairs at byte 576 (stride 8).
    Bytes bin = read_bytes(folder / "BoxTextured0.bin");
    ASSERT_GE(bin.size(), 840u);
    ASSERT_EQ(gltf.mesh.indices.size(), 36u);
    for (size_t k = 0; k < 36; ++k) {
        uint16_t index;
        std::memcpy(&index, bin.data() + 768 + 2 * k, 2);
        ASSERT_LT(index, 24u);
        float st[2];
        std::memcpy(st, bin.data() + 576 + 8 * size_t{index}, 8);
        EXPECT_EQ(gltf.mesh.uvs[gltf.mesh.indices[k]], Vec2(st[0], 1.0f - st[1])) << "corner " << k;
    }
    // The same box as the GLB, corner for corner.
    ImportedMesh glb = import_mesh(dir / "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb");
    ASSERT_EQ(gltf.mesh.indices.size(), glb.mesh.indices.size());
    EXPECT_EQ(corner_uvs(gltf.mesh), corner_uvs(glb.mesh));
    for (size_t k = 0; k < gltf.mesh.indices.size(); ++k) {
        EXPECT_EQ(gltf.mesh.positions[gltf.mesh.indices[k]],
                  glb.mesh.positions[glb.mesh.indices[k]]);
    }
}

TEST_F(MeshImportFiles, GltfTexCoordsAreFlippedToOpenGLs) {
    Bytes png = make_rgb_png(2, 1, {255, 0, 0, 0, 0, 255});
    ImportedMesh m = import_mesh(write_gltf("tri.gltf", "data:image/png;base64," + base64(png)));
    // t = 1 - glTF's t: (0, 0) is the image's bottom left.
    EXPECT_EQ(corner_uvs(m.mesh),
              (std::vector<Vec2>{{0.25f, 0.875f}, {0.75f, 0.875f}, {0.25f, 0.5f}}));
    // The data URI image is embedded: decoded here.
    ASSERT_EQ(m.textures.size(), 1u);
    ASSERT_TRUE(m.material.has_value());
    EXPECT_EQ(m.material->name, "painted");
    EXPECT_EQ(m.material->texture.index, 0);
    const scene::Texture& t = m.textures[0];
    EXPECT_EQ(t.width(), 2);
    EXPECT_EQ(t.height(), 1);
    EXPECT_NEAR(t.levels[0].at(0, 0).x, 1.0f, 1e-6f);
    EXPECT_NEAR(t.levels[0].at(0, 0).z, 0.0f, 1e-6f);
    EXPECT_NEAR(t.levels[0].at(1, 0).x, 0.0f, 1e-6f);
    EXPECT_NEAR(t.levels[0].at(1, 0).z, 1.0f, 1e-6f);

    // An image file beside the model is only named, resolved against the model's folder.
    ImportedMesh external = import_mesh(write_gltf("ext.gltf", "images/tex.png"));
    EXPECT_TRUE(external.textures.empty());
    ASSERT_TRUE(external.material.has_value());
    EXPECT_EQ(external.material->texture.file, (m_dir / "images/tex.png").string());
    EXPECT_EQ(external.material->texture.index, -1);
}

TEST_F(MeshImportFiles, ObjTexCoordsAreKeptExactly) {
    fs::path obj = write("quad.obj",
                         "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                         "vt 0.125 0.25\nvt 0.75 0.25\nvt 0.75 0.875\nvt 0.125 0.875\n"
                         "s 1\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n");
    ImportedMesh m = import_mesh(obj);
    ASSERT_EQ(m.mesh.vertex_count(), 4u);
    ASSERT_EQ(m.mesh.uvs.size(), 4u);
    // OBJ's t already has (0, 0) at the bottom left: not flipped.
    EXPECT_EQ(corner_uvs(m.mesh), (std::vector<Vec2>{{0.125f, 0.25f},
                                                     {0.75f, 0.25f},
                                                     {0.75f, 0.875f},
                                                     {0.125f, 0.25f},
                                                     {0.75f, 0.875f},
                                                     {0.125f, 0.875f}}));
    // Without vt lines: no texture coordinates at all.
    ImportedMesh plain = import_mesh(write("plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
    EXPECT_FALSE(plain.mesh.has_uvs());
}

TEST_F(MeshImportFiles, VerticesWithDifferentTexCoordsAreNotJoined) {
    // Corner 1 has vt 1 in the first face and vt 5 in the second; corner 3 has vt 3 in both.
    fs::path obj = write("seam.obj",
                         "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                         "vn 0 0 1\n"
                         "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
                         "f 1/1/1 2/2/1 3/3/1\nf 1/5/1 3/3/1 4/4/1\n");
    ImportedMesh m = import_mesh(obj);
    const std::vector<uint32_t>& i = m.mesh.indices;
    ASSERT_EQ(i.size(), 6u);
    EXPECT_EQ(m.mesh.vertex_count(), 5u);
    EXPECT_NE(i[0], i[3]);  // same position and normal, different uv
    EXPECT_EQ(i[2], i[4]);  // all three the same
    EXPECT_EQ(m.mesh.positions[i[0]], m.mesh.positions[i[3]]);
    EXPECT_EQ(m.mesh.normals[i[0]], m.mesh.normals[i[3]]);
    EXPECT_EQ(m.mesh.uvs[i[0]], Vec2(0, 0));
    EXPECT_EQ(m.mesh.uvs[i[3]], Vec2(0.5f, 0.5f));
}

TEST_F(MeshImportFiles, MeshesWithoutTexCoordsMergedWithOnesWithGetZero) {
    fs::path obj = write("mixed.obj",
                         "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 0 0\nv 6 0 0\nv 5 1 0\n"
                         "vt 0.5 0.25\nvt 1 0.25\nvt 0.5 1\n"
                         "o with\nf 1/1 2/2 3/3\no without\nf 4 5 6\n");
    ImportedMesh m = import_mesh(obj);
    ASSERT_EQ(m.mesh.triangle_count(), 2u);
    ASSERT_EQ(m.mesh.uvs.size(), m.mesh.positions.size());
    EXPECT_EQ(corner_uvs(m.mesh),
              (std::vector<Vec2>{{0.5f, 0.25f}, {1, 0.25f}, {0.5f, 1}, {0, 0}, {0, 0}, {0, 0}}));
}

/// The normal at the corners of `m` at position `p`; they must all agree.
Vec3 normal_at(const scene::Mesh& m, const Vec3& p) {
    std::optional<Vec3> found;
    for (size_t v = 0; v < m.vertex_count(); ++v) {
        if (m.positions[v] != p) continue;
        if (found) {
            EXPECT_TRUE(glm::length(*found - m.normals[v]) < 1e-6f)
                << "vertices at " << to_string(p) << " disagree: " << to_string(*found) << " and "
                << to_string(m.normals[v]);
        }
        found = m.normals[v];
    }
    if (!found) ADD_FAILURE() << "no vertex at " << to_string(p);
    return found.value_or(Vec3(0.0f));
}

TEST_F(MeshImportFiles, ComputedNormalsAverageAcrossSharedTexCoords) {
    // Two faces at 90° (normals +z and +x) sharing the edge (0,0,0)-(0,1,0); no vn lines, one
    // smoothing group.
    ImportedMesh m = import_mesh(write("fold.obj",
                                       "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                       "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n"
                                       "s 1\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n"));
    const Vec3 mean = glm::normalize(Vec3(1, 0, 1));
    EXPECT_LT(glm::length(normal_at(m.mesh, {0, 0, 0}) - mean), 1e-6f);
    EXPECT_LT(glm::length(normal_at(m.mesh, {0, 1, 0}) - mean), 1e-6f);
    EXPECT_EQ(normal_at(m.mesh, {1, 0, 0}), Vec3(0, 0, 1));
    EXPECT_EQ(normal_at(m.mesh, {0, 0, 1}), Vec3(1, 0, 0));
}

TEST_F(MeshImportFiles, ObjComputedNormalsAverageAcrossTexCoordSeams) {
    // As above, but each face has its own texture coordinates along the shared edge.
    ImportedMesh m = import_mesh(write("seam.obj",
                                       "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                       "vt 0 0\nvt 1 0\nvt 0 1\nvt 0.5 0\nvt 0.5 1\nvt 1 1\n"
                                       "s 1\nf 1/1 2/2 3/3\nf 1/4 3/5 4/6\n"));
    EXPECT_EQ(m.mesh.vertex_count(), 6u);  // the seam splits the shared corners
    const Vec3 mean = glm::normalize(Vec3(1, 0, 1));
    EXPECT_LT(glm::length(normal_at(m.mesh, {0, 0, 0}) - mean), 1e-6f);
    EXPECT_LT(glm::length(normal_at(m.mesh, {0, 1, 0}) - mean), 1e-6f);
}

// Bug: for files read through assimp, MeshBuilder::compute_missing_normals (mesh_import.cpp)
// averages over the built vertices, which are also split by texture coordinate, so a UV seam
// becomes a normal crease (each copy gets only its own faces' normals). mesh_import.h promises
// "the average of the neighbouring face normals".
TEST_F(MeshImportFiles, GltfComputedNormalsAverageAcrossTexCoordSeams) {
    // The same fold as a glTF without NORMAL: (0,0,0) (1,0,0) (0,1,0), then (0,0,0) (0,1,0)
    // (0,0,1), the shared corners with other texture coordinates in the second triangle.
    ImportedMesh m = import_mesh(write_gltf("seam.gltf", "tex.png",
                                            {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1},
                                            {0, 0, 1, 0, 0, 1, 0.5f, 0, 0.5f, 1, 1, 1}));
    EXPECT_EQ(m.mesh.vertex_count(), 6u);
    const Vec3 mean = glm::normalize(Vec3(1, 0, 1));
    EXPECT_LT(glm::length(normal_at(m.mesh, {0, 0, 0}) - mean), 1e-6f);
    EXPECT_LT(glm::length(normal_at(m.mesh, {0, 1, 0}) - mean), 1e-6f);
}

}  // namespace
}  // namespace illum::io
