// io::to_toml: a scene written (the viewer's "Save scene") reads back (io::parse_scene) into
// the same scene, for every example and every key, and `illum render` of it draws the same
// image.
#include "io/scene_write.h"

#include "io/scene_import.h"
#include "io/scene_toml.h"
#include "raster/rasterizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace illum::io {
namespace {

namespace fs = std::filesystem;

scene::Scene reload(const scene::Scene& s) {
    return io::parse_scene(to_toml(s), "written.toml", fs::path(ILLUM_TEST_OUTPUT_DIR));
}

/// Every example scene file, and the test scene that sets every key.
std::vector<std::string> scene_files() {
    std::vector<std::string> out;
    for (const auto& entry :
         fs::recursive_directory_iterator(fs::path(ILLUM_SOURCE_DIR) / "examples")) {
        if (entry.path().extension() == ".toml") {
            out.push_back(fs::relative(entry.path(), ILLUM_SOURCE_DIR).string());
        }
    }
    std::sort(out.begin(), out.end());
    out.push_back("tests/data/scenes/full.toml");
    out.push_back("tests/data/scenes/every_key.toml");
    return out;
}

void expect_same_material(const scene::Material& ma, const scene::Material& mb) {
    EXPECT_EQ(ma.ambient, mb.ambient);
    EXPECT_EQ(ma.diffuse, mb.diffuse);
    EXPECT_EQ(ma.specular, mb.specular);
    EXPECT_EQ(ma.emission, mb.emission);
    EXPECT_EQ(ma.shininess, mb.shininess);
    EXPECT_EQ(ma.back, mb.back);
    EXPECT_EQ(ma.pbr, mb.pbr);
    EXPECT_EQ(ma.reflectivity, mb.reflectivity);
    EXPECT_EQ(ma.transmission, mb.transmission);
    EXPECT_EQ(ma.ior, mb.ior);
    EXPECT_EQ(ma.texture.loaded(), mb.texture.loaded());
    // A model's texture that did not load is written as a comment: the material is untextured.
    if (ma.texture.loaded() && !ma.texture.embedded) {
        EXPECT_EQ(ma.texture.file, mb.texture.file);
        EXPECT_EQ(ma.texture.color_space, mb.texture.color_space);
        EXPECT_EQ(ma.texture.scale, mb.texture.scale);
        EXPECT_EQ(ma.texture.offset, mb.texture.offset);
        EXPECT_EQ(ma.texture.sampler.wrap_s, mb.texture.sampler.wrap_s);
        EXPECT_EQ(ma.texture.sampler.wrap_t, mb.texture.sampler.wrap_t);
        EXPECT_EQ(ma.texture.sampler.min_filter, mb.texture.sampler.min_filter);
        EXPECT_EQ(ma.texture.sampler.mag_filter, mb.texture.sampler.mag_filter);
    }
}

/// Everything a scene file sets, and what the loader builds from it. `meshes`: compare the built
/// meshes too (not when `a`'s geometry options were edited without rebuilding, as the viewer
/// rebuilds through this very round trip). Values a renderer never reads are not compared (a
/// perspective camera's ortho_height, a directional light's attenuation, the spot keys of a
/// light that is not a spot): the writer leaves them out.
void expect_same(const scene::Scene& a, const scene::Scene& b, bool meshes = true) {
    const scene::Camera &ca = a.camera, &cb = b.camera;
    EXPECT_EQ(ca.eye, cb.eye);
    EXPECT_EQ(ca.target, cb.target);
    EXPECT_EQ(ca.up, cb.up);
    EXPECT_EQ(ca.near, cb.near);
    EXPECT_EQ(ca.far, cb.far);
    EXPECT_EQ(ca.projection, cb.projection);
    if (ca.projection == scene::Projection::Perspective) {
        EXPECT_EQ(ca.fov, cb.fov);
    } else {
        EXPECT_EQ(ca.ortho_height, cb.ortho_height);
    }
    EXPECT_EQ(a.image.width, b.image.width);
    EXPECT_EQ(a.image.height, b.image.height);
    EXPECT_EQ(a.image.background, b.image.background);
    EXPECT_EQ(a.image.encoding, b.image.encoding);
    EXPECT_EQ(a.render.shading, b.render.shading);
    EXPECT_EQ(a.render.model, b.render.model);
    EXPECT_EQ(a.render.global_ambient, b.render.global_ambient);
    EXPECT_EQ(a.render.local_viewer, b.render.local_viewer);
    EXPECT_EQ(a.render.two_sided, b.render.two_sided);
    EXPECT_EQ(a.render.flat_rule, b.render.flat_rule);
    EXPECT_EQ(a.render.max_depth, b.render.max_depth);
    EXPECT_EQ(a.render.spp, b.render.spp);
    EXPECT_EQ(a.render.seed, b.render.seed);
    EXPECT_EQ(a.render.filter, b.render.filter);
    EXPECT_EQ(a.render.sampler, b.render.sampler);
    EXPECT_EQ(a.render.tonemap, b.render.tonemap);
    EXPECT_EQ(a.render.exposure, b.render.exposure);
    ASSERT_EQ(a.lights.size(), b.lights.size());
    for (size_t i = 0; i < a.lights.size(); ++i) {
        scene::Light la = a.lights[i], lb = b.lights[i];
        la.loc = lb.loc = {};
        if (la.is_directional()) la.attenuation = lb.attenuation;  // not written: unused
        if (!la.is_spot()) {
            la.spot_direction = lb.spot_direction;
            la.spot_exponent = lb.spot_exponent;
        }
        EXPECT_EQ(la.to_string(), lb.to_string()) << "light " << i;
    }
    ASSERT_EQ(a.objects.size(), b.objects.size());
    for (size_t i = 0; i < a.objects.size(); ++i) {
        SCOPED_TRACE("object " + std::to_string(i));
        const scene::Object &oa = a.objects[i], &ob = b.objects[i];
        EXPECT_EQ(oa.name, ob.name);
        EXPECT_EQ(oa.shape, ob.shape);
        if (oa.shape == scene::ShapeKind::Sphere) {
            EXPECT_EQ(oa.radius, ob.radius);
            EXPECT_EQ(oa.stacks, ob.stacks);
            EXPECT_EQ(oa.slices, ob.slices);
        }
        EXPECT_EQ(oa.part, ob.part);
        EXPECT_EQ(oa.translate, ob.translate);
        EXPECT_EQ(oa.rotate, ob.rotate);
        EXPECT_EQ(oa.scale, ob.scale);
        EXPECT_EQ(oa.normals, ob.normals);
        if (oa.normals) EXPECT_EQ(oa.crease_angle, ob.crease_angle);
        EXPECT_EQ(oa.subdivide, ob.subdivide);
        if (oa.subdivide > 0) EXPECT_EQ(oa.scheme, ob.scheme);
        if (meshes) {
            EXPECT_EQ(oa.mesh.positions, ob.mesh.positions);
            EXPECT_EQ(oa.mesh.normals, ob.mesh.normals);
            EXPECT_EQ(oa.mesh.uvs, ob.mesh.uvs);
            EXPECT_EQ(oa.mesh.indices, ob.mesh.indices);
        }
        expect_same_material(a.materials[oa.material], b.materials[ob.material]);
        EXPECT_EQ(a.materials[oa.material].name, b.materials[ob.material].name);
    }
    // Materials no object uses are written too.
    for (const scene::Material& ma : a.materials) {
        auto found = std::find_if(b.materials.begin(), b.materials.end(),
                                  [&](const scene::Material& mb) { return mb.name == ma.name; });
        ASSERT_NE(found, b.materials.end()) << "material " << ma.name;
        expect_same_material(ma, *found);
    }
}

class SceneWrite : public ::testing::TestWithParam<std::string> {};

TEST_P(SceneWrite, RoundTripsThroughTheLoader) {
    fs::path file = fs::path(ILLUM_SOURCE_DIR) / GetParam();
    scene::Scene original = io::load_scene(file);
    scene::Scene again = reload(original);
    expect_same(original, again);
    // Written again, the same text: the writer's output is a fixed point of read -> write.
    EXPECT_EQ(to_toml(again), to_toml(original));
    // And draws the same picture.
    image::Image a = raster::render(original), b = raster::render(again);
    EXPECT_EQ(a.pixels, b.pixels);
}

INSTANTIATE_TEST_SUITE_P(Scenes, SceneWrite, ::testing::ValuesIn(scene_files()),
                         [](const auto& info) {
                             std::string n = info.param;
                             for (char& c : n) {
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             }
                             return n;
                         });

// every_key.toml sets every key the reader knows, so that the round trip above covers each;
// docs/scene-format.md documents each.
TEST(SceneWrite, TheTestSceneSetsEveryKey) {
    auto read = [](const fs::path& p) {
        std::ifstream in(p);
        return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    };
    const std::string scene = read(fs::path(ILLUM_SOURCE_DIR) / "tests/data/scenes/every_key.toml");
    const std::string docs = read(fs::path(ILLUM_SOURCE_DIR) / "docs/scene-format.md");
    ASSERT_FALSE(scene.empty());
    ASSERT_FALSE(docs.empty());
    std::vector<std::string> keys = io::scene_format_keys();
    EXPECT_GT(keys.size(), 50u);
    for (const std::string& path : keys) {
        std::string key = path.substr(path.rfind('.') + 1);
        bool set = scene.find("\n" + key + " = ") != std::string::npos ||
                   scene.find("{ " + key + " = ") != std::string::npos ||
                   scene.find(", " + key + " = ") != std::string::npos;
        EXPECT_TRUE(set) << path << " is not set in every_key.toml";
        EXPECT_NE(docs.find("`" + key + "`"), std::string::npos) << path << " is not in the docs";
    }
}

// The viewer's edits (a changed light, material and setting) survive the round trip.
TEST(SceneWrite, EditedState) {
    scene::Scene s = io::load_scene(fs::path(ILLUM_SOURCE_DIR) / "examples/lecture/all-three.toml");
    s.render.shading = scene::ShadingMode::Gouraud;
    s.render.model = scene::IlluminationModel::BlinnPhong;
    s.render.two_sided = true;
    s.lights[0].position = Vec4(0.3f, 1.7f, 2.1f, 1.0f);
    s.lights[0].attenuation = Vec3(1.0f, 0.1f, 0.01f);
    s.lights[0].spot_cutoff = 25.5f;
    s.lights[0].spot_exponent = 7.0f;
    s.lights[0].spot_direction = Vec3(-0.1f, -0.5f, -1.0f);
    s.materials[s.objects[0].material].shininess = 3.3f;
    s.camera.eye = Vec3(1.1f, 0.2f, 4.9f);
    s.objects[0].normals = scene::NormalWeighting::Angle;
    scene::Scene r = reload(s);
    expect_same(s, r, false);
    // The loader recomputed the normals that the edit asked for.
    EXPECT_NE(r.objects[0].mesh.normals, s.objects[0].mesh.normals);
}

// A model opened in the viewer is one object per part of the file, each with its own material:
// saved and read back, each object is its own part again (not the whole file once per part)
// and the file's materials, edited, keep their edits.
TEST(SceneWrite, ModelPartsAndTheirMaterials) {
    io::ImportedScene imported =
        io::import_scene(fs::path(ILLUM_SOURCE_DIR) / "tests/data/import/multi.obj");
    scene::Scene s = std::move(imported.scene);
    ASSERT_EQ(s.objects.size(), 5u);
    s.materials[s.objects[1].material].diffuse = Color(0.1f, 0.7f, 0.3f);
    s.materials[s.objects[1].material].shininess = 17.0f;
    std::string text = to_toml(s);
    EXPECT_NE(text.find("part = 4"), std::string::npos) << text;
    scene::Scene r = reload(s);
    expect_same(s, r);
    size_t triangles = 0;
    for (const scene::Object& o : r.objects) triangles += o.mesh.triangle_count();
    EXPECT_EQ(triangles, 7u);  // the file's seven, once
    EXPECT_EQ(r.materials[r.objects[1].material].diffuse, Color(0.1f, 0.7f, 0.3f));
    image::Image a = raster::render(s), b = raster::render(r);
    EXPECT_EQ(a.pixels, b.pixels);
}

// Names a model may bring that a scene file cannot take as they are: one repeated, one empty,
// one called "default" (which would replace illum's default material).
TEST(SceneWrite, MaterialNamesAreMadeUnique) {
    fs::path dir = fs::path(ILLUM_TEST_OUTPUT_DIR) / "scene_write_names";
    fs::create_directories(dir);
    std::ofstream(dir / "m.mtl") << "newmtl default\nKd 1 0 0\nnewmtl other\nKd 0 1 0\n";
    std::ofstream(dir / "m.obj") << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                    "o a\nusemtl default\nf 1 2 3\no b\nusemtl other\nf 2 4 3\n";
    scene::Scene s = io::import_scene(dir / "m.obj").scene;
    ASSERT_EQ(s.objects.size(), 2u);
    s.materials.push_back(s.materials[s.objects[1].material]);  // a second "other"
    s.objects[1].material = static_cast<uint32_t>(s.materials.size() - 1);
    s.materials[s.objects[1].material].diffuse = Color(0, 0, 1);
    scene::Scene r = reload(s);
    ASSERT_EQ(r.objects.size(), 2u);
    EXPECT_EQ(r.materials[0].name, "default");
    EXPECT_EQ(r.materials[0].diffuse, Color(0.8f));  // OpenGL's, not the model's red
    EXPECT_EQ(r.materials[r.objects[0].material].diffuse, Color(1, 0, 0));
    EXPECT_EQ(r.materials[r.objects[1].material].diffuse, Color(0, 0, 1));
    EXPECT_EQ(r.materials[r.objects[1].material].name, "other#2");
}

// A texture embedded in a GLB has no file to name: the object's material is left to the model
// file, which brings it (and the texture) back.
TEST(SceneWrite, EmbeddedTextureComesBackFromTheModel) {
    fs::path glb;
    for (const char* dir : {"/usr/share/assimp/models", "/usr/share/assimp-testmodels"}) {
        fs::path p = fs::path(dir) / "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";
        if (fs::exists(p)) glb = p;
    }
    if (glb.empty()) GTEST_SKIP() << "assimp-testmodels is not installed";
    scene::Scene s = io::import_scene(glb).scene;
    ASSERT_EQ(s.objects.size(), 1u);
    ASSERT_TRUE(s.materials[s.objects[0].material].texture.embedded);
    scene::Scene r = reload(s);
    ASSERT_EQ(r.objects.size(), 1u);
    EXPECT_TRUE(r.materials[r.objects[0].material].texture.loaded());
    image::Image a = raster::render(s), b = raster::render(r);
    EXPECT_EQ(a.pixels, b.pixels);
}

}  // namespace
}  // namespace illum::io
