// --confine: files that a scene or model names must resolve inside the folder (symlinks
// followed); without confinement they may be anywhere, as desktop users expect.
#include "core/error.h"
#include "io/import_rules.h"
#include "io/mesh_import.h"
#include "io/scene_import.h"
#include "io/scene_toml.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace illum::io {
namespace {

namespace fs = std::filesystem;

/// root/ is the confinement folder; outside/ is its sibling.
class Confine : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::path(ILLUM_TEST_OUTPUT_DIR) / "confine_test" / info->name();
        fs::remove_all(m_dir);
        fs::create_directories(root());
        fs::create_directories(outside());
        // A triangle in both folders: OBJ, and a glTF buffer of three float positions.
        for (const fs::path& d : {root(), outside()}) {
            write(d / "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
            std::string bin;
            float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
            bin.assign(reinterpret_cast<const char*>(xyz), sizeof xyz);
            write(d / "tri.bin", bin);
            // A 1 x 1 binary PPM texture.
            write(d / "t.ppm", std::string("P6\n1 1\n255\n") + "\x80\x80\x80");
        }
    }
    fs::path root() const { return m_dir / "root"; }
    fs::path outside() const { return m_dir / "outside"; }
    static void write(const fs::path& p, const std::string& bytes) {
        std::ofstream(p, std::ios::binary) << bytes;
    }
    /// A glTF triangle whose buffer is `uri`.
    fs::path gltf(const std::string& uri) const {
        fs::path p = root() / "model.gltf";
        write(p, R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
"nodes": [{"mesh": 0}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
"accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
               "min": [0, 0, 0], "max": [1, 1, 0]}],
"bufferViews": [{"buffer": 0, "byteLength": 36}],
"buffers": [{"uri": ")" +
                     uri + R"(", "byteLength": 36}]})");
        return p;
    }
    static MeshImportOptions confined(const fs::path& dir) {
        MeshImportOptions o;
        o.confine = dir;
        return o;
    }
    /// The IoError message of import_mesh(p, options), "" when it loads.
    static std::string import_error(const fs::path& p, const MeshImportOptions& options) {
        try {
            import_mesh(p, options);
        } catch (const IoError& e) {
            return e.what();
        }
        return {};
    }
    /// The InputError message of load_scene(p, confine), "" when it loads.
    static std::string scene_error(const fs::path& p, const fs::path& confine) {
        try {
            SceneLoadOptions options;
            options.confine = confine;
            load_scene(p, nullptr, options);
        } catch (const InputError& e) {
            return e.what();
        }
        return {};
    }
    fs::path m_dir;
};

TEST_F(Confine, GltfBufferEscapingTheFolderIsRefused) {
    fs::path model = gltf("../outside/tri.bin");
    EXPECT_EQ(import_error(model, {}), "");  // no confinement: read
    EXPECT_EQ(import_mesh(model).mesh.triangle_count(), 1u);
    std::string e = import_error(model, confined(root()));
    EXPECT_NE(e.find("outside the folder that references are confined to"), std::string::npos) << e;
    EXPECT_NE(e.find("tri.bin"), std::string::npos) << e;
    EXPECT_NE(e.find(model.string()), std::string::npos) << e;
    EXPECT_NE(e.find(root().string()), std::string::npos) << e;
    // The same buffer inside the folder is read.
    EXPECT_EQ(import_error(gltf("tri.bin"), confined(root())), "");
    // The issue's case: a buffer at /etc/passwd.
    e = import_error(gltf("../../../../../../../../../../etc/passwd"), confined(root()));
    EXPECT_NE(e.find("/etc/passwd"), std::string::npos) << e;
    EXPECT_NE(e.find("outside the folder"), std::string::npos) << e;
}

TEST_F(Confine, ModelOnTheCommandLineMayBeAnywhereItsReferencesMayNot) {
    write(outside() / "model.gltf", R"({"asset": {"version": "2.0"}, "scene": 0,
"scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
"meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
"accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
               "min": [0, 0, 0], "max": [1, 1, 0]}],
"bufferViews": [{"buffer": 0, "byteLength": 36}],
"buffers": [{"uri": "tri.bin", "byteLength": 36}]})");
    EXPECT_THROW(import_scene(outside() / "model.gltf", root()), IoError);
    EXPECT_EQ(import_scene(outside() / "model.gltf", outside()).scene.objects.size(), 1u);
}

TEST_F(Confine, MtllibAndTextureMapsEscapingTheFolderAreRefused) {
    write(outside() / "m.mtl", "newmtl red\nKd 1 0 0\n");
    write(root() / "lib.obj", "mtllib ../outside/m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_EQ(import_error(root() / "lib.obj", {}), "");
    std::string e = import_error(root() / "lib.obj", confined(root()));
    EXPECT_NE(e.find("material library (mtllib, line 1)"), std::string::npos) << e;
    EXPECT_NE(e.find("outside the folder"), std::string::npos) << e;

    write(root() / "in.mtl", "newmtl wood\nmap_Kd ../outside/t.ppm\n");
    write(root() / "tex.obj",
          "mtllib in.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl wood\nf 1/1 2/1 3/1\n");
    EXPECT_EQ(import_error(root() / "tex.obj", {}), "");
    e = import_error(root() / "tex.obj", confined(root()));
    EXPECT_NE(e.find("texture \""), std::string::npos) << e;
    EXPECT_NE(e.find("t.ppm"), std::string::npos) << e;
}

TEST_F(Confine, SceneMeshAndTexturePathsEscapingTheFolderAreRefused) {
    write(root() / "mesh.toml", "[[object]]\nshape = \"mesh\"\nfile = \"../outside/tri.obj\"\n");
    EXPECT_EQ(scene_error(root() / "mesh.toml", {}), "");
    std::string e = scene_error(root() / "mesh.toml", root());
    EXPECT_NE(e.find("mesh.toml:3:8: error: object[0].file: mesh file"), std::string::npos) << e;
    EXPECT_NE(e.find("outside the folder"), std::string::npos) << e;
    EXPECT_EQ(scene_error(root() / "mesh.toml", m_dir), "");  // the parent holds both

    write(root() / "tex.toml", "[material.m]\ntexture = \"../outside/t.ppm\"\n");
    EXPECT_EQ(scene_error(root() / "tex.toml", {}), "");
    e = scene_error(root() / "tex.toml", root());
    EXPECT_NE(e.find("tex.toml:2:11: error: material.m.texture: texture"), std::string::npos) << e;
    write(root() / "tex2.toml", "[material.m]\ntexture = { file = \"/etc/passwd\" }\n");
    EXPECT_NE(scene_error(root() / "tex2.toml", root()).find("/etc/passwd"), std::string::npos);
}

TEST_F(Confine, SymlinkInsideTheFolderPointingOutsideIsRefused) {
    fs::create_symlink(outside() / "tri.obj", root() / "link.obj");
    fs::create_directory_symlink(outside(), root() / "linkdir");
    write(root() / "s.toml", "[[object]]\nshape = \"mesh\"\nfile = \"link.obj\"\n");
    write(root() / "d.toml", "[[object]]\nshape = \"mesh\"\nfile = \"linkdir/tri.obj\"\n");
    EXPECT_EQ(scene_error(root() / "s.toml", {}), "");
    EXPECT_NE(scene_error(root() / "s.toml", root()).find("outside the folder"), std::string::npos);
    EXPECT_NE(scene_error(root() / "d.toml", root()).find("outside the folder"), std::string::npos);
    // A glTF buffer through the symlinked folder too.
    EXPECT_NE(import_error(gltf("linkdir/tri.bin"), confined(root())).find("outside the folder"),
              std::string::npos);
    // A symlink that stays inside is fine.
    fs::create_symlink(root() / "tri.obj", root() / "inside.obj");
    EXPECT_TRUE(rules::is_confined(root() / "inside.obj", root()));
    EXPECT_TRUE(rules::is_confined(root() / "tri.obj", root().string() + "/"));
    EXPECT_FALSE(rules::is_confined(m_dir / "rootx" / "a", root()));  // a prefix is not inside
}

}  // namespace
}  // namespace illum::io
