#include "io/scene_import.h"

#include "core/error.h"
#include "io/mesh_import.h"
#include "io/scene_toml.h"
#include "io/scene_write.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

namespace illum::io {
namespace {

namespace fs = std::filesystem;

const fs::path data_dir = fs::path(ILLUM_SOURCE_DIR) / "tests/data/import";

const scene::Light* find_light(const scene::Scene& s, const std::string& name) {
    for (const scene::Light& l : s.lights) {
        if (l.name == name) return &l;
    }
    ADD_FAILURE() << "no light \"" << name << "\"";
    return nullptr;
}

/// The positions of the mesh's triangles, corner by corner.
std::vector<Vec3> corners(const scene::Mesh& m) {
    std::vector<Vec3> out;
    for (uint32_t i : m.indices) out.push_back(m.positions[i]);
    return out;
}

bool near(Vec3 a, Vec3 b, float eps = 1e-6f) { return glm::length(a - b) <= eps; }

// ---- glTF: node transforms, camera, KHR_lights_punctual, pbrMetallicRoughness --------------

TEST(SceneImport, GltfPartsHaveTheirNodeTransformsAndMaterials) {
    ImportedScene imported = import_scene(data_dir / "lit.gltf");
    const scene::Scene& s = imported.scene;
    ASSERT_EQ(s.objects.size(), 3u);
    EXPECT_EQ(s.objects[0].name, "scaled");
    EXPECT_EQ(s.objects[1].name, "turned/two_part-0");
    EXPECT_EQ(s.objects[2].name, "turned/two_part-1");
    // translation [1, 2, 3], scale 2
    EXPECT_EQ(corners(s.objects[0].mesh), (std::vector<Vec3>{{1, 2, 3}, {3, 2, 3}, {1, 4, 3}}));
    // matrix: 90° about z, then x + 5
    for (int i : {1, 2}) {
        EXPECT_EQ(corners(s.objects[static_cast<size_t>(i)].mesh),
                  (std::vector<Vec3>{{5, 0, 0}, {5, 1, 0}, {4, 0, 0}}));
    }
    // The file's normal, turned with the node (about z: unchanged); the computed one agrees.
    for (const Vec3& n : s.objects[1].mesh.normals) EXPECT_TRUE(near(n, {0, 0, 1})) << to_string(n);
    for (const Vec3& n : s.objects[2].mesh.normals) EXPECT_EQ(n, Vec3(0, 0, 1));
    for (const scene::Object& o : s.objects) {
        EXPECT_EQ(o.world_from_object(), Mat4(1.0f));  // the transform is in the vertices
        EXPECT_EQ(o.file, (data_dir / "lit.gltf").string());
    }

    // materials: [0] default, then in first use: gold, plastic
    ASSERT_EQ(s.materials.size(), 3u);
    EXPECT_EQ(s.materials[0].name, "default");
    EXPECT_EQ(s.objects[0].material, 1u);
    EXPECT_EQ(s.objects[1].material, 2u);
    EXPECT_EQ(s.objects[2].material, 1u);
}

TEST(SceneImport, PbrMetallicRoughnessImportsAsPbr) {
    ImportedScene imported = import_scene(data_dir / "lit.gltf");
    const scene::Material& gold = imported.scene.materials[1];
    EXPECT_EQ(gold.name, "gold");
    ASSERT_TRUE(gold.pbr.has_value());
    EXPECT_EQ(*gold.pbr, (scene::PbrMaterial{Color(1.0f, 0.75f, 0.25f), 1.0f, 0.5f}));
    EXPECT_EQ(gold.ambient, gold.pbr->base_color);  // ka = base
    // The nearest Blinn-Phong material, for reading: metallic 1: kd = 0, ks = base;
    // roughness 0.5: s = 2 / 0.5^4 - 2 = 30
    EXPECT_EQ(gold.diffuse, Color(0.0f));
    EXPECT_EQ(gold.specular, Color(1.0f, 0.75f, 0.25f));
    EXPECT_EQ(gold.shininess, 30.0f);
    EXPECT_EQ(gold.opacity, 1.0f);
    EXPECT_EQ(gold.texture.file, "");
    EXPECT_EQ(gold.illum_model, -1);

    const scene::Material& plastic = imported.scene.materials[2];
    EXPECT_EQ(plastic.name, "plastic");
    ASSERT_TRUE(plastic.pbr.has_value());
    EXPECT_EQ(*plastic.pbr, (scene::PbrMaterial{Color(0.5f), 0.0f, 1.0f}));
    // metallic 0: kd = ka = base, ks = 0.04; roughness 1: s = 0, clamped to 1
    EXPECT_EQ(plastic.diffuse, Color(0.5f));
    EXPECT_EQ(plastic.ambient, Color(0.5f));
    EXPECT_EQ(plastic.specular, Color(0.04f));
    EXPECT_EQ(plastic.shininess, 1.0f);
    EXPECT_EQ(plastic.emission, Color(0.25f, 0, 0));
    EXPECT_EQ(plastic.opacity, 0.5f);  // base colour alpha
    EXPECT_EQ(plastic.texture.file, (data_dir / "textures/plastic.png").string());
    EXPECT_EQ(plastic.reflectivity, Color(0.0f));
    EXPECT_EQ(plastic.transmission, Color(0.0f));
}

TEST(SceneImport, GltfCamera) {
    ImportedScene imported = import_scene(data_dir / "lit.gltf");
    EXPECT_FALSE(imported.default_camera);
    const scene::Camera& c = imported.scene.camera;
    // node "eye" at (0, 1, 10) under "rig" at (0, 0, 2), looking down -z
    EXPECT_EQ(c.eye, Vec3(0, 1, 12));
    EXPECT_EQ(c.target, Vec3(0, 1, 11));
    EXPECT_EQ(c.up, Vec3(0, 1, 0));
    EXPECT_NEAR(c.fov, 0.5 * 180 / M_PI, 1e-4);  // yfov 0.5 rad
    EXPECT_EQ(c.near, 0.25f);
    EXPECT_EQ(c.far, 200.0f);
    // aspectRatio 1.5: 640 x 427
    EXPECT_TRUE(imported.image_from_file);
    EXPECT_EQ(imported.scene.image.width, 640);
    EXPECT_EQ(imported.scene.image.height, 427);
}

TEST(SceneImport, KhrLightsPunctual) {
    ImportedScene imported = import_scene(data_dir / "lit.gltf");
    const scene::Scene& s = imported.scene;
    EXPECT_FALSE(imported.default_light);
    ASSERT_EQ(s.lights.size(), 3u);

    // Lights are named after their nodes (assimp's naming). colour * intensity -> Ld and Ls.
    const scene::Light* bulb = find_light(s, "bulb_node");
    ASSERT_TRUE(bulb);
    EXPECT_EQ(bulb->kind(), scene::LightKind::Point);
    EXPECT_EQ(bulb->position, Vec4(0, 5, 0, 1));
    EXPECT_EQ(bulb->diffuse, Color(2, 1, 0.5f));
    EXPECT_EQ(bulb->specular, Color(2, 1, 0.5f));
    EXPECT_EQ(bulb->ambient, Color(0.0f));
    EXPECT_EQ(bulb->attenuation, Vec3(1, 0, 0));  // no fall-off (docs/import.md)

    const scene::Light* cone = find_light(s, "cone_node");
    ASSERT_TRUE(cone);
    EXPECT_EQ(cone->kind(), scene::LightKind::Spot);
    EXPECT_EQ(cone->position, Vec4(0, 3, 0, 1));
    EXPECT_TRUE(near(cone->spot_direction, {0, -1, 0})) << to_string(cone->spot_direction);
    EXPECT_EQ(cone->diffuse, Color(4.0f));
    EXPECT_NEAR(cone->spot_cutoff, 0.5 * 180 / M_PI, 1e-4);  // the outer cone
    // cos^e θ = 1/2 where cos θ = (cos 0.25 + cos 0.5) / 2
    double e = std::log(2.0) / -std::log((std::cos(0.25) + std::cos(0.5)) / 2);
    EXPECT_NEAR(cone->spot_exponent, e, 1e-4);
    EXPECT_NEAR(cone->spot_exponent, 8.68, 0.01);
    // ... which only an OpenGL program would read: illum draws glTF's own falloff, from the
    // inner cone (0.25 rad) to the outer.
    EXPECT_TRUE(cone->has_smooth_spot());
    EXPECT_NEAR(cone->spot_inner_cutoff, 0.25 * 180 / M_PI, 1e-4);

    const scene::Light* sun = find_light(s, "sun_node");
    ASSERT_TRUE(sun);
    EXPECT_EQ(sun->kind(), scene::LightKind::Directional);
    EXPECT_EQ(sun->position, Vec4(0, 0, 1, 0));  // shines down -z
    EXPECT_EQ(sun->diffuse, Color(0.5f));
}

// ---- OBJ/MTL as a whole scene --------------------------------------------------------------

TEST(SceneImport, ObjPartsPerMaterialWithDefaultCameraAndLight) {
    ImportedScene imported = import_scene(data_dir / "multi.obj");
    const scene::Scene& s = imported.scene;
    // assimp splits an OBJ object by material; smoothing groups split nothing.
    ASSERT_EQ(s.objects.size(), 5u);
    const char* names[] = {"panel/panel", "panel/shiny", "panel/glass", "extra/extra",
                           "extra/lamp"};
    const char* materials[] = {"matte", "shiny", "glass", "mirror", "lamp"};
    size_t triangles[] = {2, 1, 2, 1, 1};
    for (size_t i = 0; i < 5; ++i) {
        EXPECT_EQ(s.objects[i].name, names[i]);
        EXPECT_EQ(s.materials[s.objects[i].material].name, materials[i]);
        EXPECT_EQ(s.objects[i].mesh.triangle_count(), triangles[i]);
    }
    EXPECT_EQ(s.materials.size(), 6u);  // default + five

    // No camera: the bounding sphere (centre (1, 0.5, -0.5), radius √1.5) framed at 45°.
    EXPECT_TRUE(imported.default_camera);
    Vec3 centre(1, 0.5f, -0.5f);
    float radius = std::sqrt(1.5f);
    float d = radius / std::sin(radians(22.5f));
    EXPECT_EQ(s.camera.target, centre);
    EXPECT_TRUE(near(s.camera.eye, centre + d * glm::normalize(Vec3(0, 1, 1)), 1e-5f));
    EXPECT_EQ(s.camera.fov, 45.0f);
    EXPECT_NEAR(s.camera.near, (d - radius) / 2, 1e-5);
    EXPECT_NEAR(s.camera.far, 2 * (d + radius), 1e-5);
    // No light: a headlight from the camera.
    EXPECT_TRUE(imported.default_light);
    ASSERT_EQ(s.lights.size(), 1u);
    EXPECT_TRUE(s.lights[0].is_directional());
    EXPECT_TRUE(near(Vec3(s.lights[0].position), glm::normalize(Vec3(0, 1, 1))));
    EXPECT_EQ(s.lights[0].ambient, Color(0.1f));
    EXPECT_EQ(imported.degenerate_triangles, 0u);
}

TEST(SceneImport, PlyAndStlAreGeometryWithTheDefaultMaterial) {
    for (const char* file : {"square.ply", "wedge.stl"}) {
        SCOPED_TRACE(file);
        ImportedScene imported = import_scene(data_dir / file);
        ASSERT_EQ(imported.scene.objects.size(), 1u);
        EXPECT_EQ(imported.scene.objects[0].mesh.triangle_count(), 2u);
        EXPECT_EQ(imported.scene.objects[0].material, 0u);
        EXPECT_EQ(imported.scene.materials.size(), 1u);
        EXPECT_TRUE(imported.default_camera);
        EXPECT_TRUE(imported.default_light);
    }
}

TEST(SceneImport, DegenerateTrianglesAreCounted) {
    ImportedScene imported = import_scene(data_dir / "degenerate.obj");
    EXPECT_EQ(imported.degenerate_triangles, 2u);
    ASSERT_EQ(imported.scene.objects.size(), 1u);
    EXPECT_EQ(imported.scene.objects[0].mesh.triangle_count(), 2u);
}

TEST(SceneImport, ErrorsNameThePath) {
    fs::path missing = data_dir / "no_such_model.gltf";
    try {
        import_scene(missing);
        FAIL() << "no error";
    } catch (const IoError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "cannot open mesh file \"" + missing.string() + "\": no such file");
    }
}

// ---- TOML output ---------------------------------------------------------------------------

TEST(SceneImport, TomlOfCameraAndLightsReadsBack) {
    ImportedScene imported = import_scene(data_dir / "lit.gltf");
    const scene::Scene& s = imported.scene;
    std::string text = to_toml(s.image) + to_toml(s.camera);
    for (const scene::Light& l : s.lights) text += to_toml(l);
    EXPECT_NE(text.find("[camera]\neye = [0, 1, 12]\ntarget = [0, 1, 11]\nup = [0, 1, 0]\n"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("[[light]]\nname = \"bulb_node\"\nposition = [0, 5, 0, 1]\n"
                        "ambient = [0, 0, 0]\ndiffuse = [2, 1, 0.5]\nspecular = [2, 1, 0.5]\n"
                        "attenuation = [1, 0, 0]\n"),
              std::string::npos)
        << text;

    std::vector<Diagnostic> warnings;
    scene::Scene back = parse_scene(text, "pasted.toml", data_dir, &warnings);
    EXPECT_TRUE(warnings.empty());
    EXPECT_EQ(back.image.width, 640);
    EXPECT_EQ(back.image.height, 427);
    EXPECT_EQ(back.camera.eye, s.camera.eye);
    EXPECT_EQ(back.camera.fov, s.camera.fov);
    EXPECT_EQ(back.camera.near, s.camera.near);
    EXPECT_EQ(back.camera.far, s.camera.far);
    ASSERT_EQ(back.lights.size(), s.lights.size());
    for (size_t i = 0; i < s.lights.size(); ++i) {
        EXPECT_EQ(back.lights[i].to_string(), s.lights[i].to_string());
    }
}

TEST(SceneImport, TomlStringsAreEscaped) {
    scene::Light l;
    l.name = "a \"quoted\" \\ name";
    EXPECT_NE(to_toml(l).find("name = \"a \\\"quoted\\\" \\\\ name\"\n"), std::string::npos);
}

// ---- textures ------------------------------------------------------------------------------

/// Where Debian's assimp-testmodels puts its files; empty when it is not installed.
fs::path testmodels_dir() {
    for (const char* dir : {"/usr/share/assimp/models", "/usr/share/assimp-testmodels"}) {
        if (fs::is_directory(fs::path(dir) / "glTF2")) return dir;
    }
    return {};
}

std::vector<uint8_t> read_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(in),
                                std::istreambuf_iterator<char>());
}

std::string joined(const std::vector<std::string>& lines) {
    std::string out;
    for (const std::string& l : lines) out += l + "\n";
    return out;
}

TEST(SceneImportTextures, GltfExternalTextureIsLoaded) {
    fs::path dir = testmodels_dir();
    if (dir.empty()) GTEST_SKIP() << "assimp-testmodels is not installed";
    fs::path folder = dir / "glTF2/BoxTextured-glTF";
    // The PNG's own header: IHDR width and height, big-endian, at bytes 16 and 20.
    std::vector<uint8_t> png = read_bytes(folder / "CesiumLogoFlat.png");
    ASSERT_GE(png.size(), 24u);
    auto be32 = [&](size_t at) {
        return static_cast<int>(uint32_t{png[at]} << 24 | uint32_t{png[at + 1]} << 16 |
                                uint32_t{png[at + 2]} << 8 | uint32_t{png[at + 3]});
    };
    ImportedScene imported = import_scene(folder / "BoxTextured.gltf");
    const scene::Scene& s = imported.scene;
    EXPECT_TRUE(imported.warnings.empty()) << joined(imported.warnings);
    ASSERT_EQ(s.textures.size(), 1u);
    EXPECT_EQ(s.textures[0].width(), be32(16));
    EXPECT_EQ(s.textures[0].height(), be32(20));
    EXPECT_EQ(s.textures[0].width(), 211);
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[1].name, "Texture");
    EXPECT_EQ(s.materials[1].texture.file, (folder / "CesiumLogoFlat.png").string());
    EXPECT_EQ(s.materials[1].texture.index, 0);
    ASSERT_EQ(s.objects.size(), 1u);
    EXPECT_EQ(s.objects[0].material, 1u);
    EXPECT_EQ(s.objects[0].mesh.uvs.size(), s.objects[0].mesh.positions.size());
}

TEST(SceneImportTextures, GlbEmbeddedTextureIsInTheScene) {
    fs::path dir = testmodels_dir();
    if (dir.empty()) GTEST_SKIP() << "assimp-testmodels is not installed";
    ImportedScene imported = import_scene(dir / "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb");
    const scene::Scene& s = imported.scene;
    EXPECT_TRUE(imported.warnings.empty()) << joined(imported.warnings);
    ASSERT_EQ(s.textures.size(), 1u);
    EXPECT_EQ(s.textures[0].width(), 211);  // the same logo as the .gltf's
    EXPECT_EQ(s.textures[0].height(), 211);
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[1].texture.file, "*0");
    EXPECT_EQ(s.materials[1].texture.index, 0);
}

TEST(SceneImportTextures, ColladaTgaTextureIsLoaded) {
    fs::path dir = testmodels_dir();
    if (dir.empty()) GTEST_SKIP() << "assimp-testmodels is not installed";
    fs::path folder = dir / "Collada";
    // TGA header: width and height little-endian at bytes 12 and 14.
    std::vector<uint8_t> tga = read_bytes(folder / "duckCM.tga");
    ASSERT_GE(tga.size(), 18u);
    int width = tga[12] | tga[13] << 8, height = tga[14] | tga[15] << 8;
    ImportedScene imported = import_scene(folder / "duck.dae");
    const scene::Scene& s = imported.scene;
    EXPECT_TRUE(imported.warnings.empty()) << joined(imported.warnings);
    ASSERT_EQ(s.textures.size(), 1u);
    EXPECT_EQ(s.textures[0].width(), width);
    EXPECT_EQ(s.textures[0].height(), height);
    bool used = false;
    for (const scene::Object& o : s.objects) {
        const scene::Material& m = s.materials[o.material];
        if (!m.texture.has_file()) continue;
        used = true;
        EXPECT_EQ(m.texture.file, (folder / "duckCM.tga").string());  // "./duckCM.tga"
        EXPECT_EQ(m.texture.index, 0);
        EXPECT_TRUE(o.mesh.has_uvs()) << o.name;
    }
    EXPECT_TRUE(used);
}

TEST(SceneImportTextures, ObjWithBackslashTexturePathsLoadsThem) {
    fs::path dir = testmodels_dir();
    if (dir.empty()) GTEST_SKIP() << "assimp-testmodels is not installed";
    fs::path folder = dir / "OBJ";
    // spider.mtl names its five textures as ".\name.jpg"; all five are in the folder. Its
    // faces use four of the materials (usemtl Skin, HLeibTex, BeinTex, Augentex; not Brusttex,
    // wal69ar_small.jpg), and only materials that parts use are in the scene.
    ImportedScene imported = import_scene(folder / "spider.obj");
    const scene::Scene& s = imported.scene;
    EXPECT_TRUE(imported.warnings.empty()) << joined(imported.warnings);
    std::vector<std::string> files;
    for (const scene::Material& m : s.materials) {
        if (!m.texture.has_file()) continue;
        EXPECT_TRUE(m.texture.loaded()) << m.name << ": " << m.texture.file;
        if (std::find(files.begin(), files.end(), m.texture.file) == files.end()) {
            files.push_back(m.texture.file);
        }
    }
    std::sort(files.begin(), files.end());
    std::vector<std::string> expected;
    for (const char* f :
         {"SpiderTex.jpg", "drkwood2.jpg", "engineflare1.jpg", "wal67ar_small.jpg"}) {
        expected.push_back((folder / f).string());
    }
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(files, expected);
    EXPECT_EQ(s.textures.size(), 4u);
}

/// A fresh folder per test under ILLUM_TEST_OUTPUT_DIR for the models it writes.
class SceneImportFiles : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::path(ILLUM_TEST_OUTPUT_DIR) / "scene_import_test" / info->name();
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
        // 1 x 1 white PPM
        std::ofstream(m_dir / "white.ppm", std::ios::binary) << "P6\n1 1\n255\n\xff\xff\xff";
    }
    fs::path write(const std::string& name, std::string_view text) {
        fs::path path = m_dir / name;
        std::ofstream out(path, std::ios::binary);
        out << text;
        return path;
    }
    fs::path m_dir;
};

TEST_F(SceneImportFiles, MissingTextureIsAWarningNamingThePath) {
    write("model.mtl", "newmtl painted\nKd 1 1 1\nmap_Kd textures/missing.png\n");
    ImportedScene imported = import_scene(write("model.obj",
                                                "mtllib model.mtl\n"
                                                "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                                "vt 0 0\nvt 1 0\nvt 0 1\n"
                                                "usemtl painted\nf 1/1 2/2 3/3\n"));
    std::string missing = (m_dir / "textures/missing.png").string();
    ASSERT_EQ(imported.warnings.size(), 1u) << joined(imported.warnings);
    EXPECT_EQ(imported.warnings[0], "material \"painted\": cannot read '" + missing +
                                        "': No such file or directory; drawn without its "
                                        "texture");
    const scene::Scene& s = imported.scene;
    EXPECT_TRUE(s.textures.empty());
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[1].texture.file, missing);
    EXPECT_EQ(s.materials[1].texture.index, -1);
}

TEST_F(SceneImportFiles, TexturedMeshWithoutTexCoordsWarns) {
    write("model.mtl", "newmtl painted\nmap_Kd white.ppm\n");
    ImportedScene imported = import_scene(write(
        "model.obj", "mtllib model.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl painted\nf 1 2 3\n"));
    const scene::Scene& s = imported.scene;
    ASSERT_EQ(s.objects.size(), 1u);
    EXPECT_EQ(s.materials[s.objects[0].material].texture.index, 0);
    ASSERT_EQ(imported.warnings.size(), 1u) << joined(imported.warnings);
    EXPECT_EQ(imported.warnings[0], "mesh \"" + s.objects[0].name +
                                        "\" has no texture coordinates; material \"painted\" is "
                                        "drawn untextured");
}

TEST_F(SceneImportFiles, MaterialsNamingOneFileShareOneTexture) {
    write("model.mtl",
          "newmtl a\nmap_Kd white.ppm\nnewmtl b\nmap_Kd ./white.ppm\nnewmtl c\nKd 1 0 0\n");
    ImportedScene imported = import_scene(write("model.obj",
                                                "mtllib model.mtl\n"
                                                "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                                "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n"
                                                "usemtl a\nf 1/1 2/2 3/3\n"
                                                "usemtl b\nf 2/2 4/4 3/3\n"
                                                "usemtl c\nf 1/1 4/4 3/3\n"));
    const scene::Scene& s = imported.scene;
    EXPECT_TRUE(imported.warnings.empty()) << joined(imported.warnings);
    ASSERT_EQ(s.textures.size(), 1u);
    ASSERT_EQ(s.materials.size(), 4u);  // default, a, b, c
    for (size_t i = 1; i < 4; ++i) {
        const scene::Material& m = s.materials[i];
        EXPECT_EQ(m.texture.index, m.name == "c" ? -1 : 0) << m.name;
        if (m.name != "c") {
            EXPECT_EQ(m.texture.file, (m_dir / "white.ppm").string()) << m.name;
        }
    }
    EXPECT_EQ(s.textures[0].width(), 1);
}

}  // namespace
}  // namespace illum::io
