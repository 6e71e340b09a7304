#include "io/scene_toml.h"

#include "core/error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace illum::io {
namespace {

using scene::Scene;

const std::filesystem::path data_dir =
    std::filesystem::path(ILLUM_SOURCE_DIR) / "tests/data/scenes";

Scene parse(std::string_view text, std::vector<Diagnostic>* warnings = nullptr) {
    return parse_scene(text, "test.toml", data_dir, warnings);
}

/// Every error of `text`, formatted as the user sees them; empty when the scene is valid.
std::vector<std::string> errors_of(std::string_view text) {
    std::vector<std::string> out;
    try {
        parse(text);
    } catch (const InputError& e) {
        for (const Diagnostic& d : e.diagnostics()) out.push_back(d.to_string());
    }
    return out;
}

/// The one error of `text`.
std::string error_of(std::string_view text) {
    std::vector<std::string> errors = errors_of(text);
    EXPECT_EQ(errors.size(), 1u) << ::testing::PrintToString(errors);
    return errors.empty() ? std::string() : errors[0];
}

// ---- defaults and round trips ------------------------------------------------------------

TEST(SceneToml, EmptyFileGivesOpenGLDefaults) {
    Scene s = parse("");
    EXPECT_EQ(s.camera.eye, Vec3(0, 0, 5));
    EXPECT_EQ(s.camera.target, Vec3(0, 0, 0));
    EXPECT_EQ(s.camera.up, Vec3(0, 1, 0));
    EXPECT_EQ(s.camera.fov, 45.0f);
    EXPECT_EQ(s.camera.near, 0.1f);
    EXPECT_EQ(s.camera.far, 100.0f);
    EXPECT_EQ(s.camera.projection, scene::Projection::Perspective);
    EXPECT_EQ(s.image.width, 640);
    EXPECT_EQ(s.image.height, 480);
    EXPECT_EQ(s.image.background, Color(0.0f));
    EXPECT_EQ(s.image.encoding, Encoding::Srgb);
    EXPECT_EQ(s.render.shading, scene::ShadingMode::Phong);
    EXPECT_EQ(s.render.model, scene::IlluminationModel::Phong);
    EXPECT_EQ(s.render.global_ambient, Color(0.2f));
    EXPECT_FALSE(s.render.local_viewer);
    EXPECT_FALSE(s.render.two_sided);
    EXPECT_EQ(s.render.flat_rule, scene::FlatRule::Face);
    EXPECT_TRUE(s.lights.empty());
    EXPECT_TRUE(s.objects.empty());
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.materials[0].name, "default");
    EXPECT_EQ(s.materials[0].ambient, Color(0.2f));
    EXPECT_EQ(s.materials[0].diffuse, Color(0.8f));
    EXPECT_EQ(s.materials[0].specular, Color(0.0f));
    EXPECT_EQ(s.materials[0].emission, Color(0.0f));
    EXPECT_EQ(s.materials[0].shininess, 0.0f);
    EXPECT_EQ(s.source_file, "test.toml");
}

TEST(SceneToml, EmptyLightAndObjectGetDefaults) {
    Scene s = parse("[[light]]\n[[object]]\nshape = \"cube\"\n[material.red]\n");
    ASSERT_EQ(s.lights.size(), 1u);
    const scene::Light& l = s.lights[0];
    EXPECT_EQ(l.position, Vec4(0, 0, 1, 0));  // GL_LIGHT0
    EXPECT_EQ(l.ambient, Color(0.0f));
    EXPECT_EQ(l.diffuse, Color(1.0f));
    EXPECT_EQ(l.specular, Color(1.0f));
    EXPECT_EQ(l.attenuation, Vec3(1, 0, 0));
    EXPECT_EQ(l.spot_direction, Vec3(0, 0, -1));
    EXPECT_EQ(l.spot_exponent, 0.0f);
    EXPECT_EQ(l.spot_cutoff, 180.0f);
    EXPECT_EQ(l.name, "");
    EXPECT_EQ(l.loc.to_string(), "test.toml:1:1");
    ASSERT_EQ(s.objects.size(), 1u);
    const scene::Object& o = s.objects[0];
    EXPECT_EQ(o.shape, scene::ShapeKind::Cube);
    EXPECT_EQ(o.translate, Vec3(0.0f));
    EXPECT_EQ(o.rotate, Vec3(0.0f));
    EXPECT_EQ(o.scale, Vec3(1.0f));
    EXPECT_EQ(o.material, 0u);
    EXPECT_EQ(o.mesh.triangle_count(), 12u);
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[1].name, "red");
    EXPECT_EQ(s.materials[1].diffuse, Color(0.8f));  // glMaterial's defaults
    EXPECT_EQ(s.materials[1].ambient, Color(0.2f));
}

TEST(SceneToml, EveryKeyRoundTrips) {
    Scene s = parse(R"(
[camera]
eye = [1, 2, 3]
target = [0, 1, 0]
up = [0, 0, 1]
fov = 30.5
near = 0.5
far = 50
projection = "orthographic"
ortho_height = 4

[image]
width = 200
height = 100
background = [0.1, 0.2, 0.3]
encoding = "raw"

[render]
shading = "flat"
model = "blinn-phong"
global_ambient = 0.25
local_viewer = true
two_sided = true
flat_rule = "provoking"

[[light]]
name = "key"
position = [1, 2, 3, 1]
ambient = 0.125
diffuse = [0.5, 0.6, 0.7]
specular = [0.25, 0.5, 0.75]
attenuation = [1, 0.5, 0.25]
spot_direction = [0, -1, 0]
spot_exponent = 10
spot_cutoff = 45

[[light]]
position = [0, -10, 0, 0]

[material.green]
ambient = [0.3, 0.8, 0.1]
diffuse = [0.3, 0.8, 0.1]
specular = 0.9
emission = [0, 0.1, 0]
shininess = 30

[material.default]
diffuse = 0.5

[[object]]
name = "ball"
shape = "sphere"
radius = 2
stacks = 4
slices = 6
translate = [1, 0, -1]
rotate = [10, 20, 30]
scale = 2
material = "green"

[[object]]
shape = "plane"
scale = [1, 2, 3]

[[object]]
shape = "mesh"
file = "tetra.obj"
material = "default"
)");
    EXPECT_EQ(s.camera.eye, Vec3(1, 2, 3));
    EXPECT_EQ(s.camera.target, Vec3(0, 1, 0));
    EXPECT_EQ(s.camera.up, Vec3(0, 0, 1));
    EXPECT_EQ(s.camera.fov, 30.5f);
    EXPECT_EQ(s.camera.near, 0.5f);
    EXPECT_EQ(s.camera.far, 50.0f);
    EXPECT_EQ(s.camera.projection, scene::Projection::Orthographic);
    EXPECT_EQ(s.camera.ortho_height, 4.0f);
    EXPECT_EQ(s.camera.loc.to_string(), "test.toml:2:1");

    EXPECT_EQ(s.image.width, 200);
    EXPECT_EQ(s.image.height, 100);
    EXPECT_EQ(s.image.background, Color(0.1f, 0.2f, 0.3f));
    EXPECT_EQ(s.image.encoding, Encoding::Raw);

    EXPECT_EQ(s.render.shading, scene::ShadingMode::Flat);
    EXPECT_EQ(s.render.model, scene::IlluminationModel::BlinnPhong);
    EXPECT_EQ(s.render.global_ambient, Color(0.25f));
    EXPECT_TRUE(s.render.local_viewer);
    EXPECT_TRUE(s.render.two_sided);
    EXPECT_EQ(s.render.flat_rule, scene::FlatRule::Provoking);

    ASSERT_EQ(s.lights.size(), 2u);
    const scene::Light& key = s.lights[0];
    EXPECT_EQ(key.name, "key");
    EXPECT_EQ(key.position, Vec4(1, 2, 3, 1));
    EXPECT_EQ(key.ambient, Color(0.125f));
    EXPECT_EQ(key.diffuse, Color(0.5f, 0.6f, 0.7f));
    EXPECT_EQ(key.specular, Color(0.25f, 0.5f, 0.75f));
    EXPECT_EQ(key.attenuation, Vec3(1, 0.5f, 0.25f));
    EXPECT_EQ(key.spot_direction, Vec3(0, -1, 0));
    EXPECT_EQ(key.spot_exponent, 10.0f);
    EXPECT_EQ(key.spot_cutoff, 45.0f);
    EXPECT_EQ(key.kind(), scene::LightKind::Spot);
    EXPECT_EQ(s.lights[1].position, Vec4(0, -10, 0, 0));
    EXPECT_EQ(s.lights[1].kind(), scene::LightKind::Directional);

    // [material.default] replaces the built-in one at index 0; the others follow in file order.
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[0].name, "default");
    EXPECT_EQ(s.materials[0].diffuse, Color(0.5f));
    EXPECT_EQ(s.materials[0].ambient, Color(0.2f));
    const scene::Material& green = s.materials[1];
    EXPECT_EQ(green.name, "green");
    EXPECT_EQ(green.ambient, Color(0.3f, 0.8f, 0.1f));
    EXPECT_EQ(green.diffuse, Color(0.3f, 0.8f, 0.1f));
    EXPECT_EQ(green.specular, Color(0.9f));
    EXPECT_EQ(green.emission, Color(0, 0.1f, 0));
    EXPECT_EQ(green.shininess, 30.0f);

    ASSERT_EQ(s.objects.size(), 3u);
    const scene::Object& ball = s.objects[0];
    EXPECT_EQ(ball.name, "ball");
    EXPECT_EQ(ball.shape, scene::ShapeKind::Sphere);
    EXPECT_EQ(ball.radius, 2.0f);
    EXPECT_EQ(ball.stacks, 4);
    EXPECT_EQ(ball.slices, 6);
    EXPECT_EQ(ball.mesh.triangle_count(), 2u * 6u * 3u);
    EXPECT_EQ(ball.mesh.positions[0], Vec3(0, 2, 0));  // the +y pole at the radius
    EXPECT_EQ(ball.translate, Vec3(1, 0, -1));
    EXPECT_EQ(ball.rotate, Vec3(10, 20, 30));
    EXPECT_EQ(ball.scale, Vec3(2.0f));
    EXPECT_EQ(ball.material, 1u);
    EXPECT_EQ(s.objects[1].shape, scene::ShapeKind::Plane);
    EXPECT_EQ(s.objects[1].scale, Vec3(1, 2, 3));
    EXPECT_EQ(s.objects[1].mesh.triangle_count(), 2u);
    EXPECT_EQ(s.objects[2].shape, scene::ShapeKind::Mesh);
    EXPECT_EQ(s.objects[2].file, "tetra.obj");
    EXPECT_EQ(s.objects[2].mesh.triangle_count(), 4u);
    EXPECT_EQ(s.objects[2].material, 0u);
}

TEST(SceneToml, MaterialsKeepFileOrder) {
    Scene s = parse("[material.zinc]\n[material.amber]\n[material.mint]\n");
    ASSERT_EQ(s.materials.size(), 4u);
    EXPECT_EQ(s.materials[1].name, "zinc");
    EXPECT_EQ(s.materials[2].name, "amber");
    EXPECT_EQ(s.materials[3].name, "mint");
    EXPECT_EQ(s.materials[2].loc.to_string(), "test.toml:2:1");
}

TEST(SceneToml, ABackMaterialKeepsTheFrontsValuesItDoesNotSet) {
    Scene s = parse(R"(
[material.leaf]
ambient = [0.1, 0.2, 0.1]
diffuse = [0.2, 0.7, 0.2]
specular = 0.3
shininess = 40
[material.leaf.back]
diffuse = [0.6, 0.6, 0.1]
shininess = 8
[material.plain]
)");
    ASSERT_EQ(s.materials.size(), 3u);
    const scene::Material& leaf = s.materials[1];
    ASSERT_TRUE(leaf.back.has_value());
    EXPECT_EQ(leaf.back->diffuse, Color(0.6f, 0.6f, 0.1f));
    EXPECT_EQ(leaf.back->shininess, 8.0f);
    EXPECT_EQ(leaf.back->ambient, leaf.ambient);  // as GL_FRONT_AND_BACK set it
    EXPECT_EQ(leaf.back->specular, leaf.specular);
    EXPECT_EQ(leaf.back->emission, leaf.emission);
    EXPECT_FALSE(s.materials[2].back.has_value());
    // The renderers' view: the back colours only with two-sided lighting.
    EXPECT_EQ(scene::back_face_materials(s)[1].diffuse, leaf.diffuse);
    s.render.two_sided = true;
    EXPECT_EQ(scene::back_face_materials(s)[1].diffuse, leaf.back->diffuse);
    EXPECT_EQ(scene::back_face_materials(s)[2].diffuse, s.materials[2].diffuse);

    // An override may give a material a back (the one optional table below a material); a
    // misspelt material is still an error.
    Scene o = parse_scene_with("[material.plain]\ndiffuse = 0.5\n", "test.toml", data_dir,
                               {{"material.plain.back.diffuse", "[1, 0, 0]"}});
    ASSERT_TRUE(o.materials[1].back.has_value());
    EXPECT_EQ(o.materials[1].back->diffuse, Color(1.0f, 0.0f, 0.0f));
    EXPECT_EQ(o.materials[1].back->ambient, o.materials[1].ambient);
    EXPECT_THROW(parse_scene_with("[material.plain]\n", "test.toml", data_dir,
                                  {{"material.plane.back.diffuse", "1"}}),
                 InputError);
}

TEST(SceneToml, MeshWithoutMaterialUsesItsMtlMaterial) {
    Scene s = parse(R"(
[[object]]
name = "a"
shape = "mesh"
file = "red.obj"
[[object]]
shape = "mesh"
file = "red.obj"
[[object]]
shape = "mesh"
file = "red.obj"
material = "default"
)");
    ASSERT_EQ(s.materials.size(), 2u);  // added once for the file
    EXPECT_EQ(s.materials[1].name, "a");
    EXPECT_EQ(s.materials[1].diffuse, Color(0.75f, 0, 0));
    EXPECT_EQ(s.materials[1].shininess, 32.0f);
    EXPECT_EQ(s.objects[0].material, 1u);
    EXPECT_EQ(s.objects[1].material, 1u);
    EXPECT_EQ(s.objects[2].material, 0u);
}

TEST(SceneToml, MtlMaterialNamedAfterTheFileWhenUnnamedOrTaken) {
    Scene s = parse("[material.\"red.obj\"]\n[[object]]\nshape = \"mesh\"\nfile = \"red.obj\"\n");
    ASSERT_EQ(s.materials.size(), 3u);
    EXPECT_EQ(s.materials[2].name, "red.obj#2");
    EXPECT_EQ(s.objects[0].material, 2u);
}

// `part` picks one (node, mesh) part of a model with its own material; the parts together
// are the merged mesh, and the merged mesh's material is the file's first.
TEST(SceneToml, MeshPartsAndTheWholeFile) {
    Scene s = parse(R"(
[[object]]
shape = "mesh"
file = "../import/multi.obj"
part = 1
[[object]]
shape = "mesh"
file = "../import/multi.obj"
part = 4
[[object]]
shape = "mesh"
file = "../import/multi.obj"
[[object]]
shape = "mesh"
file = "../import/multi.obj"
part = 1
material = "default"
)");
    ASSERT_EQ(s.objects.size(), 4u);
    EXPECT_EQ(s.objects[0].part, 1);
    EXPECT_EQ(s.objects[0].mesh.triangle_count(), 1u);
    EXPECT_EQ(s.objects[1].mesh.triangle_count(), 1u);
    EXPECT_EQ(s.objects[2].part, -1);
    EXPECT_EQ(s.objects[2].mesh.triangle_count(), 7u);
    // multi.obj's parts use "matte", "shiny", "glass", "mirror", "lamp" in that order.
    ASSERT_EQ(s.materials.size(), 4u);  // default, part 1's, part 4's, the merged mesh's
    EXPECT_EQ(s.materials[s.objects[0].material].diffuse, Color(0.75f, 0.5f, 0.25f));  // shiny
    EXPECT_EQ(s.materials[s.objects[1].material].emission,
              Color(1.0f, 0.5f, 0.25f));  // lamp, illum 0
    EXPECT_EQ(s.materials[s.objects[2].material].diffuse, Color(0.5f, 0.25f, 0.125f));  // matte
    EXPECT_NE(s.objects[1].material, s.objects[0].material);
    EXPECT_NE(s.objects[1].material, s.objects[2].material);
    EXPECT_EQ(s.objects[3].material, 0u);
}

TEST(SceneTomlErrors, MeshPartOutOfRange) {
    std::vector<std::string> errors =
        errors_of("[[object]]\nshape = \"mesh\"\nfile = \"../import/multi.obj\"\npart = 5\n");
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_NE(errors[0].find("test.toml:4:8: error: object[0].part: 5 is out of range; "),
              std::string::npos)
        << errors[0];
    EXPECT_NE(errors[0].find("multi.obj\" has 5 parts, allowed [0, 4]"), std::string::npos)
        << errors[0];
    EXPECT_NE(error_of("[[object]]\nshape = \"mesh\"\nfile = \"red.obj\"\npart = -1\n")
                  .find("object[0].part: -1 is out of range"),
              std::string::npos);
}

TEST(SceneToml, WarnsAboutKeysTheShapeDoesNotUse) {
    std::vector<Diagnostic> warnings;
    parse("[[object]]\nshape = \"cube\"\nradius = 2\n", &warnings);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0].to_string(),
              "test.toml:3:10: warning: object[0].radius: ignored for shape \"cube\"\n"
              "    radius = 2\n"
              "             ^");
}

// ---- one test per kind of bad input ----------------------------------------------------

TEST(SceneTomlErrors, UnknownKeyWithSuggestion) {
    EXPECT_EQ(error_of("[material.red]\nshinyness = 3\n"),
              "test.toml:2:1: error: unknown key \"shinyness\" in material.red (did you mean "
              "\"shininess\"?)\n"
              "    shinyness = 3\n"
              "    ^");
}

TEST(SceneTomlErrors, UnknownKeyWithoutSuggestionListsTheKeys) {
    EXPECT_EQ(error_of("[image]\ncolour_space = \"raw\"\n"),
              "test.toml:2:1: error: unknown key \"colour_space\" in image; expected one of: "
              "width, height, background, encoding\n"
              "    colour_space = \"raw\"\n"
              "    ^");
}

TEST(SceneTomlErrors, UnknownTable) {
    EXPECT_EQ(error_of("[[lights]]\nposition = [0, 0, 1, 0]\n"),
              "test.toml:1:3: error: unknown table \"lights\" (did you mean \"light\"?)\n"
              "    [[lights]]\n"
              "      ^");
}

TEST(SceneTomlErrors, ExpectedANumber) {
    EXPECT_EQ(error_of("[camera]\nfov = \"wide\"\n"),
              "test.toml:2:7: error: camera.fov: expected a number, got a string\n"
              "    fov = \"wide\"\n"
              "          ^");
}

TEST(SceneTomlErrors, ExpectedAnArrayOf3Numbers) {
    EXPECT_EQ(error_of("[camera]\neye = [1, 2]\n"),
              "test.toml:2:7: error: camera.eye: expected an array of 3 numbers, got 2 values\n"
              "    eye = [1, 2]\n"
              "          ^");
}

TEST(SceneTomlErrors, ExpectedANumberInAVector) {
    EXPECT_EQ(error_of("[camera]\ntarget = [0, true, 0]\n"),
              "test.toml:2:14: error: camera.target[1]: expected a number, got a boolean\n"
              "    target = [0, true, 0]\n"
              "                 ^");
}

TEST(SceneTomlErrors, ExpectedAColour) {
    EXPECT_EQ(error_of("[[light]]\ndiffuse = \"white\"\n"),
              "test.toml:2:11: error: light[0].diffuse: expected a number or an array of 3 "
              "numbers, got a string\n"
              "    diffuse = \"white\"\n"
              "              ^");
}

TEST(SceneTomlErrors, ExpectedAPosition4Vector) {
    EXPECT_EQ(error_of("[[light]]\nposition = [0, 10, 0]\n"),
              "test.toml:2:12: error: light[0].position: expected an array of 4 numbers, got "
              "3 values\n"
              "    position = [0, 10, 0]\n"
              "               ^");
}

TEST(SceneTomlErrors, ExpectedABoolean) {
    EXPECT_EQ(error_of("[render]\nlocal_viewer = 1\n"),
              "test.toml:2:16: error: render.local_viewer: expected a boolean (true or false), "
              "got an integer\n"
              "    local_viewer = 1\n"
              "                   ^");
}

TEST(SceneTomlErrors, ExpectedAnInteger) {
    EXPECT_EQ(error_of("[image]\nwidth = 64.5\n"),
              "test.toml:2:9: error: image.width: expected an integer, got a floating-point "
              "number\n"
              "    width = 64.5\n"
              "            ^");
}

TEST(SceneTomlErrors, ExpectedAnArrayOfTables) {
    EXPECT_EQ(error_of("[light]\nposition = [0, 0, 1, 0]\n"),
              "test.toml:1:1: error: light: expected an array of tables ([[light]]), got a "
              "table\n"
              "    [light]\n"
              "    ^");
}

TEST(SceneTomlErrors, SpotCutoffOutOfRange) {
    EXPECT_EQ(error_of("[[light]]\nspot_cutoff = 120\n"),
              "test.toml:2:15: error: light[0].spot_cutoff: 120 is out of range; allowed "
              "[0, 90] or 180\n"
              "    spot_cutoff = 120\n"
              "                  ^");
}

TEST(SceneTomlErrors, NegativeShininess) {
    EXPECT_EQ(error_of("[material.red]\nshininess = -1.5\n"),
              "test.toml:2:13: error: material.red.shininess: -1.5 is out of range; allowed "
              ">= 0\n"
              "    shininess = -1.5\n"
              "                ^");
}

TEST(SceneTomlErrors, FovOutOfRange) {
    EXPECT_EQ(error_of("[camera]\nfov = 180\n"),
              "test.toml:2:7: error: camera.fov: 180 is out of range; allowed (0, 180)\n"
              "    fov = 180\n"
              "          ^");
    EXPECT_EQ(error_of("[camera]\nfov = 0\n"),
              "test.toml:2:7: error: camera.fov: 0 is out of range; allowed (0, 180)\n"
              "    fov = 0\n"
              "          ^");
}

TEST(SceneTomlErrors, SpotExponentOutOfRange) {
    EXPECT_EQ(error_of("[[light]]\nspot_exponent = 129\n"),
              "test.toml:2:17: error: light[0].spot_exponent: 129 is out of range; allowed "
              "[0, 128]\n"
              "    spot_exponent = 129\n"
              "                    ^");
}

TEST(SceneTomlErrors, NanNumber) {
    EXPECT_EQ(error_of("[[light]]\nspot_exponent = nan\n"),
              "test.toml:2:17: error: light[0].spot_exponent: nan is not a finite number\n"
              "    spot_exponent = nan\n"
              "                    ^");
}

TEST(SceneTomlErrors, InfiniteNumberInAVector) {
    EXPECT_EQ(error_of("[[object]]\nshape = \"cube\"\ntranslate = [0, -inf, 0]\n"),
              "test.toml:3:17: error: object[0].translate[1]: -inf is not a finite number\n"
              "    translate = [0, -inf, 0]\n"
              "                    ^");
}

TEST(SceneTomlErrors, NumberTooLargeForAFloat) {
    EXPECT_EQ(error_of("[camera]\nfar = 1e39\n"),
              "test.toml:2:7: error: camera.far: 1e+39 is too large\n"
              "    far = 1e39\n"
              "          ^");
}

TEST(SceneTomlErrors, ZeroLengthVector) {
    EXPECT_EQ(error_of("[[light]]\nspot_direction = [0, 0, 0]\n"),
              "test.toml:2:18: error: light[0].spot_direction: (0, 0, 0) has zero length\n"
              "    spot_direction = [0, 0, 0]\n"
              "                     ^");
}

TEST(SceneTomlErrors, DirectionalLightWithoutDirection) {
    EXPECT_EQ(error_of("[[light]]\nposition = [0, 0, 0, 0]\n"),
              "test.toml:2:12: error: light[0].position: (0, 0, 0, 0) is a directional light "
              "(w = 0) with no direction\n"
              "    position = [0, 0, 0, 0]\n"
              "               ^");
}

TEST(SceneTomlErrors, AttenuationAllZeroOrNegative) {
    EXPECT_EQ(error_of("[[light]]\nattenuation = [0, 0, 0]\n"),
              "test.toml:2:15: error: light[0].attenuation: [constant, linear, quadratic] "
              "must not all be zero\n"
              "    attenuation = [0, 0, 0]\n"
              "                  ^");
    EXPECT_EQ(error_of("[[light]]\nattenuation = [1, -0.5, 0]\n"),
              "test.toml:2:19: error: light[0].attenuation[1]: -0.5 is out of range; allowed "
              ">= 0\n"
              "    attenuation = [1, -0.5, 0]\n"
              "                      ^");
}

TEST(SceneTomlErrors, ZeroScaleComponent) {
    EXPECT_EQ(error_of("[[object]]\nshape = \"cube\"\nscale = [1, 0, 1]\n"),
              "test.toml:3:9: error: object[0].scale: (1, 0, 1) has a zero component\n"
              "    scale = [1, 0, 1]\n"
              "            ^");
}

TEST(SceneTomlErrors, OnlyAPlaneCanBeInfinite) {
    EXPECT_EQ(error_of("[[object]]\nshape = \"cube\"\ninfinite = true\n"),
              "test.toml:3:12: error: object[0].infinite: only a plane can be infinite; this "
              "object's shape is \"cube\"\n"
              "    infinite = true\n"
              "               ^");
}

TEST(SceneToml, AnInfinitePlaneReachesPastTheFarPlane) {
    // The rasterizer's stand-in: a grid about the point under the eye, reaching at least twice
    // the far distance, fine near the eye; the ray tracers use the exact plane (trace tests).
    Scene s = parse(
        "[camera]\neye = [3, 2, 5]\ntarget = [0, 0, 0]\nfar = 5000\n"
        "[[object]]\nshape = \"plane\"\ninfinite = true\nscale = [10, 1, 10]\n");
    const scene::Object& o = s.objects[0];
    EXPECT_TRUE(o.infinite);
    float lo = 1e30f, hi = -1e30f, smallest = 1e30f;
    for (const Vec3& p : o.mesh.positions) {
        lo = std::min(lo, p.x);
        hi = std::max(hi, p.x);
        EXPECT_EQ(p.y, 0.0f);
    }
    // Object units are 10 world units: the far distance 5000 is 500 of them.
    EXPECT_LE(lo, 0.3f - 1000.0f + 1e-3f);
    EXPECT_GE(hi, 0.3f + 1000.0f - 1e-3f);
    for (size_t t = 0; t < o.mesh.triangle_count(); ++t) {
        EXPECT_GT(o.mesh.face_normal(t).y, 0.99f);  // facing +y, as make_plane
        const Vec3 a = o.mesh.positions[o.mesh.indices[3 * t]];
        const Vec3 b = o.mesh.positions[o.mesh.indices[3 * t + 1]];
        smallest = std::min(smallest, glm::length(a - b));
    }
    EXPECT_LT(smallest, 0.1f);  // cells of a quarter of the eye's height (0.2) near it
    // Texture coordinates continue make_plane's.
    for (size_t v = 0; v < o.mesh.vertex_count(); ++v) {
        EXPECT_FLOAT_EQ(o.mesh.uvs[v].x, (o.mesh.positions[v].x + 1.0f) / 2.0f);
        EXPECT_FLOAT_EQ(o.mesh.uvs[v].y, (1.0f - o.mesh.positions[v].z) / 2.0f);
    }
}

TEST(SceneTomlErrors, CameraEyeEqualsTarget) {
    EXPECT_EQ(error_of("[camera]\neye = [1, 2, 3]\ntarget = [1, 2, 3]\n"),
              "test.toml:3:10: error: camera: eye and target are the same point (1, 2, 3); "
              "the view direction is undefined\n"
              "    target = [1, 2, 3]\n"
              "             ^");
}

TEST(SceneTomlErrors, CameraUpParallelToViewDirection) {
    EXPECT_EQ(error_of("[camera]\neye = [0, 5, 0]\nup = [0, 2, 0]\n"),
              "test.toml:3:6: error: camera.up: (0, 2, 0) is parallel to the view direction "
              "target - eye = (0, -5, 0)\n"
              "    up = [0, 2, 0]\n"
              "         ^");
}

TEST(SceneTomlErrors, CameraUpZeroLength) {
    EXPECT_EQ(error_of("[camera]\nup = [0, 0, 0]\n"),
              "test.toml:2:6: error: camera.up: (0, 0, 0) has zero length\n"
              "    up = [0, 0, 0]\n"
              "         ^");
}

TEST(SceneTomlErrors, CameraFarNotBeyondNear) {
    EXPECT_EQ(error_of("[camera]\nnear = 2\nfar = 1\n"),
              "test.toml:3:7: error: camera.far: 1 must be greater than camera.near (2)\n"
              "    far = 1\n"
              "          ^");
    EXPECT_EQ(error_of("[camera]\nnear = 0\n"),
              "test.toml:2:8: error: camera.near: 0 is out of range; allowed > 0\n"
              "    near = 0\n"
              "           ^");
}

TEST(SceneTomlErrors, ImageSizeNotPositive) {
    EXPECT_EQ(error_of("[image]\nheight = 0\n"),
              "test.toml:2:10: error: image.height: 0 is out of range; allowed [1, 32768]\n"
              "    height = 0\n"
              "             ^");
}

TEST(SceneTomlErrors, ImageTooLargeToAllocate) {
    EXPECT_EQ(error_of("[image]\nwidth = 20000\nheight = 20000\n"),
              "test.toml:3:10: error: image: 20000 x 20000 = 400000000 pixels is too large; "
              "at most 268435456 (2^28) pixels are allowed\n"
              "    height = 20000\n"
              "             ^");
}

TEST(SceneTomlErrors, UnknownEnumValue) {
    EXPECT_EQ(error_of("[render]\nshading = \"gourad\"\n"),
              "test.toml:2:11: error: render.shading: unknown value \"gourad\" (did you mean "
              "\"gouraud\"?); expected one of: flat, gouraud, phong\n"
              "    shading = \"gourad\"\n"
              "              ^");
}

TEST(SceneTomlErrors, SphereDivisionsOutOfRange) {
    EXPECT_EQ(error_of("[[object]]\nshape = \"sphere\"\nstacks = 1\n"),
              "test.toml:3:10: error: object[0].stacks: 1 is out of range; allowed [2, 4096]\n"
              "    stacks = 1\n"
              "             ^");
}

TEST(SceneTomlErrors, MissingShape) {
    EXPECT_EQ(error_of("[[object]]\nname = \"x\"\n"),
              "test.toml:1:1: error: object[0]: missing key \"shape\"; expected one of: sphere, "
              "plane, cube, mesh\n"
              "    [[object]]\n"
              "    ^");
}

TEST(SceneTomlErrors, MeshWithoutFile) {
    EXPECT_EQ(error_of("[[object]]\nshape = \"mesh\"\n"),
              "test.toml:2:9: error: object[0]: shape \"mesh\" needs a \"file\" key\n"
              "    shape = \"mesh\"\n"
              "            ^");
}

TEST(SceneTomlErrors, UnknownMaterialListsTheDefinedOnes) {
    EXPECT_EQ(error_of("[material.red]\n[material.blue]\n[[object]]\nshape = \"cube\"\n"
                       "material = \"rde\"\n"),
              "test.toml:5:12: error: object[0].material: unknown material \"rde\" (did you "
              "mean \"red\"?); defined materials: default, red, blue\n"
              "    material = \"rde\"\n"
              "               ^");
}

TEST(SceneTomlErrors, MissingMeshNamesTheResolvedPath) {
    std::string resolved = (data_dir / "meshes/missing.obj").lexically_normal().string();
    EXPECT_EQ(error_of("[[object]]\nshape = \"mesh\"\nfile = \"meshes/missing.obj\"\n"),
              "test.toml:3:8: error: object[0].file: cannot open mesh file \"" + resolved +
                  "\": no such file\n"
                  "    file = \"meshes/missing.obj\"\n"
                  "           ^");
}

TEST(SceneTomlErrors, UnreadableMeshIncludesAssimpsReason) {
    std::string resolved = (data_dir / "not_a_mesh.xyz").lexically_normal().string();
    EXPECT_EQ(error_of("[[object]]\nshape = \"mesh\"\nfile = \"not_a_mesh.xyz\"\n"),
              "test.toml:3:8: error: object[0].file: cannot import mesh file \"" + resolved +
                  "\": No suitable reader found for the file format of file \"" + resolved +
                  "\".\n"
                  "    file = \"not_a_mesh.xyz\"\n"
                  "           ^");
}

TEST(SceneTomlErrors, SyntaxError) {
    EXPECT_EQ(error_of("[camera]\nfov = \n"),
              "test.toml:2:7: error: syntax error: Error while parsing key-value pair: "
              "expected value, saw '\\n'\n"
              "    fov = \n"
              "          ^");
}

TEST(SceneTomlErrors, AllErrorsAreReported) {
    // The light comes first in the file and is read after the camera: messages follow the file.
    std::vector<std::string> errors = errors_of(R"([[light]]
spot_cutoff = 95
[camera]
fov = 200
[image]
width = 0
[[object]]
shape = "cone"
material = "nope"
)");
    ASSERT_EQ(errors.size(), 5u) << ::testing::PrintToString(errors);
    auto first_line = [](const std::string& s) { return s.substr(0, s.find('\n')); };
    EXPECT_EQ(first_line(errors[0]),
              "test.toml:2:15: error: light[0].spot_cutoff: 95 is out of range; allowed "
              "[0, 90] or 180");
    EXPECT_EQ(first_line(errors[1]),
              "test.toml:4:7: error: camera.fov: 200 is out of range; allowed (0, 180)");
    EXPECT_EQ(first_line(errors[2]),
              "test.toml:6:9: error: image.width: 0 is out of range; allowed [1, 32768]");
    EXPECT_EQ(first_line(errors[3]),
              "test.toml:8:9: error: object[0].shape: unknown value \"cone\" (did you mean "
              "\"cube\"?); expected one of: sphere, plane, cube, mesh");
    EXPECT_EQ(first_line(errors[4]),
              "test.toml:9:12: error: object[0].material: unknown material \"nope\"; defined "
              "materials: default");
}

// ---- files -------------------------------------------------------------------------------

TEST(LoadScene, ReadsAFileWithMeshes) {
    Scene s = load_scene(data_dir / "full.toml");
    EXPECT_EQ(s.source_file, (data_dir / "full.toml").string());
    EXPECT_EQ(s.image.width, 320);
    EXPECT_EQ(s.render.model, scene::IlluminationModel::OpenGL);
    ASSERT_EQ(s.objects.size(), 3u);
    ASSERT_EQ(s.materials.size(), 3u);  // default, blue, and red.obj's own
    EXPECT_EQ(s.materials[1].name, "blue");
    EXPECT_EQ(s.materials[2].name, "red triangle");
    EXPECT_EQ(s.objects[0].material, 1u);
    EXPECT_EQ(s.objects[1].material, 2u);
    EXPECT_EQ(s.objects[1].mesh.triangle_count(), 1u);
    EXPECT_EQ(s.objects[2].material, 1u);
    EXPECT_EQ(s.objects[2].mesh.triangle_count(), 6u);
    EXPECT_EQ(s.objects[2].loc.file, (data_dir / "full.toml").string());
    EXPECT_EQ(s.objects[2].loc.line, 34);
}

TEST(LoadScene, ErrorsNameTheFileAsGiven) {
    std::filesystem::path path = data_dir / "bad.toml";
    try {
        load_scene(path);
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        ASSERT_EQ(e.diagnostics().size(), 2u) << e.what();
        std::string missing = (data_dir / "missing.obj").string();
        EXPECT_EQ(std::string(e.what()),
                  path.string() +
                      ":3:7: error: camera.fov: 180 is out of range; allowed "
                      "(0, 180)\n"
                      "    fov = 180\n"
                      "          ^\n" +
                      path.string() + ":7:8: error: object[0].file: cannot open mesh file \"" +
                      missing +
                      "\": no such file\n"
                      "    file = \"missing.obj\"\n"
                      "           ^");
    }
}

TEST(LoadScene, MissingFileIsAnIoErrorNamingThePath) {
    std::filesystem::path path = data_dir / "no_such_scene.toml";
    try {
        load_scene(path);
        FAIL() << "expected an IoError";
    } catch (const IoError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "cannot open scene file \"" + path.string() + "\": no such file");
    }
}

// ---- textures ------------------------------------------------------------------------------

namespace fs = std::filesystem;
using scene::ColorSpace;
using scene::TextureFilter;
using scene::TextureWrap;

/// Writes a binary PPM (P6, maxval 255); `rgb` holds width * height RGB triples, top row first.
void write_ppm(const fs::path& path, int width, int height, const std::vector<uint8_t>& rgb) {
    fs::create_directories(path.parent_path());
    std::ofstream out(path, std::ios::binary);
    out << "P6\n" << width << " " << height << "\n255\n";
    out.write(reinterpret_cast<const char*>(rgb.data()), static_cast<std::streamsize>(rgb.size()));
}

void write_text(const fs::path& path, std::string_view text) {
    fs::create_directories(path.parent_path());
    std::ofstream out(path, std::ios::binary);
    out << text;
}

std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

void expect_color_near(const Color& got, const Color& want, const std::string& what = {}) {
    EXPECT_NEAR(got.x, want.x, 1e-5f) << what;
    EXPECT_NEAR(got.y, want.y, 1e-5f) << what;
    EXPECT_NEAR(got.z, want.z, 1e-5f) << what;
}

/// Twice the signed area of the triangle's texture coordinates: > 0 when the texture is not
/// mirrored on a counter-clockwise (front-facing) triangle.
float uv_area2(const scene::Mesh& m, size_t t) {
    Vec2 a = m.uvs[m.indices[3 * t]], b = m.uvs[m.indices[3 * t + 1]],
         c = m.uvs[m.indices[3 * t + 2]];
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

/// A fresh folder per test under ILLUM_TEST_OUTPUT_DIR holding "t.ppm" (2 x 1: red, blue) and
/// whatever else the test writes; scenes are parsed as "test.toml" in that folder.
class SceneTomlTextures : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::path(ILLUM_TEST_OUTPUT_DIR) / "scene_toml_test" / info->test_suite_name() /
                info->name();
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
        write_ppm(m_dir / "t.ppm", 2, 1, {255, 0, 0, 0, 0, 255});
    }

    /// A file in the folder as the loader names it: absolute and lexically normal.
    std::string path(const std::string& name) const {
        return (m_dir / name).lexically_normal().string();
    }

    Scene parse(std::string_view text, std::vector<Diagnostic>* warnings = nullptr,
                const std::vector<KeyOverride>& overrides = {}) const {
        if (overrides.empty()) return parse_scene(text, "test.toml", m_dir, warnings);
        return parse_scene_with(text, "test.toml", m_dir, overrides, warnings);
    }

    std::vector<std::string> errors_of(std::string_view text,
                                       const std::vector<KeyOverride>& overrides = {}) const {
        std::vector<std::string> out;
        try {
            parse(text, nullptr, overrides);
        } catch (const InputError& e) {
            for (const Diagnostic& d : e.diagnostics()) out.push_back(d.to_string());
        }
        return out;
    }

    std::string error_of(std::string_view text,
                         const std::vector<KeyOverride>& overrides = {}) const {
        std::vector<std::string> errors = errors_of(text, overrides);
        EXPECT_EQ(errors.size(), 1u) << ::testing::PrintToString(errors);
        return errors.empty() ? std::string() : errors[0];
    }

    fs::path m_dir;
};

TEST_F(SceneTomlTextures, StringFormGetsTheDefaultsAndIsDecoded) {
    // 3 x 2, top row red, green, blue; bottom row grey 128, black, white.
    write_ppm(m_dir / "checker.ppm", 3, 2,
              {255, 0, 0, 0, 255, 0, 0, 0, 255, 128, 128, 128, 0, 0, 0, 255, 255, 255});
    Scene s = parse("[material.m]\ntexture = \"checker.ppm\"\n");
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_FALSE(s.materials[0].texture.has_file());
    EXPECT_EQ(s.materials[0].texture.index, -1);
    const scene::TextureMap& tex = s.materials[1].texture;
    EXPECT_EQ(tex.file, path("checker.ppm"));  // relative to the scene file's folder
    EXPECT_EQ(tex.sampler.wrap_s, TextureWrap::Repeat);
    EXPECT_EQ(tex.sampler.wrap_t, TextureWrap::Repeat);
    EXPECT_EQ(tex.sampler.min_filter, TextureFilter::LinearMipmapLinear);
    EXPECT_EQ(tex.sampler.mag_filter, TextureFilter::Linear);
    EXPECT_EQ(tex.color_space, ColorSpace::Srgb);
    EXPECT_EQ(tex.scale, Vec2(1.0f));
    EXPECT_EQ(tex.offset, Vec2(0.0f));
    EXPECT_EQ(tex.index, 0);

    ASSERT_EQ(s.textures.size(), 1u);
    const scene::Texture& t = s.textures[0];
    EXPECT_EQ(t.width(), 3);
    EXPECT_EQ(t.height(), 2);
    EXPECT_EQ(t.levels.size(), 2u);  // 3 x 2, 1 x 1
    // Row 0 is the image's bottom row; 8-bit values are sRGB-decoded:
    // ((128 / 255 + 0.055) / 1.055)^2.4 = 0.21586.
    expect_color_near(t.levels[0].at(0, 0), Color(0.21586f), "grey 128");
    expect_color_near(t.levels[0].at(1, 0), Color(0.0f), "black");
    expect_color_near(t.levels[0].at(2, 0), Color(1.0f), "white");
    expect_color_near(t.levels[0].at(0, 1), Color(1, 0, 0), "red");
    expect_color_near(t.levels[0].at(1, 1), Color(0, 1, 0), "green");
    expect_color_near(t.levels[0].at(2, 1), Color(0, 0, 1), "blue");
}

TEST_F(SceneTomlTextures, TableFormReadsEveryKey) {
    Scene s = parse(R"([material.m]
texture = { file = "sub/../t.ppm", wrap = "mirrored_repeat", wrap_t = "clamp", min_filter = "nearest_mipmap_linear", mag_filter = "nearest", color_space = "linear", scale = [2, 0.5], offset = [0.25, -1] }
[material.n]
texture = { file = "t.ppm", wrap = "clamp", scale = 3 }
)");
    ASSERT_EQ(s.materials.size(), 3u);
    const scene::TextureMap& m = s.materials[1].texture;
    EXPECT_EQ(m.file, path("t.ppm"));
    EXPECT_EQ(m.sampler.wrap_s, TextureWrap::MirroredRepeat);  // from wrap
    EXPECT_EQ(m.sampler.wrap_t, TextureWrap::ClampToEdge);     // wrap_t wins over wrap
    EXPECT_EQ(m.sampler.min_filter, TextureFilter::NearestMipmapLinear);
    EXPECT_EQ(m.sampler.mag_filter, TextureFilter::Nearest);
    EXPECT_EQ(m.color_space, ColorSpace::Linear);
    EXPECT_EQ(m.scale, Vec2(2.0f, 0.5f));
    EXPECT_EQ(m.offset, Vec2(0.25f, -1.0f));
    const scene::TextureMap& n = s.materials[2].texture;
    EXPECT_EQ(n.sampler.wrap_s, TextureWrap::ClampToEdge);
    EXPECT_EQ(n.sampler.wrap_t, TextureWrap::ClampToEdge);
    EXPECT_EQ(n.sampler.min_filter, TextureFilter::LinearMipmapLinear);
    EXPECT_EQ(n.sampler.mag_filter, TextureFilter::Linear);
    EXPECT_EQ(n.color_space, ColorSpace::Srgb);
    EXPECT_EQ(n.scale, Vec2(3.0f));  // one number for both
    EXPECT_EQ(n.offset, Vec2(0.0f));

    // One file in two colour spaces: two textures.
    ASSERT_EQ(s.textures.size(), 2u);
    ASSERT_TRUE(m.loaded());
    ASSERT_TRUE(n.loaded());
    EXPECT_NE(m.index, n.index);
    const scene::Texture& linear = s.textures[static_cast<size_t>(m.index)];
    EXPECT_EQ(linear.width(), 2);
    EXPECT_EQ(linear.height(), 1);
    expect_color_near(linear.levels[0].at(0, 0), Color(1, 0, 0));
    expect_color_near(linear.levels[0].at(1, 0), Color(0, 0, 1));
}

TEST_F(SceneTomlTextures, EveryWrapFilterAndColourSpaceName) {
    const std::pair<const char*, TextureWrap> wraps[] = {
        {"repeat", TextureWrap::Repeat},
        {"clamp", TextureWrap::ClampToEdge},
        {"mirrored_repeat", TextureWrap::MirroredRepeat}};
    for (const auto& [name, value] : wraps) {
        SCOPED_TRACE(name);
        Scene s = parse(std::string("[material.m]\ntexture = { file = \"t.ppm\", wrap_s = \"") +
                        name + "\", wrap_t = \"" + name + "\" }\n");
        EXPECT_EQ(s.materials[1].texture.sampler.wrap_s, value);
        EXPECT_EQ(s.materials[1].texture.sampler.wrap_t, value);
    }
    const std::pair<const char*, TextureFilter> filters[] = {
        {"nearest", TextureFilter::Nearest},
        {"linear", TextureFilter::Linear},
        {"nearest_mipmap_nearest", TextureFilter::NearestMipmapNearest},
        {"linear_mipmap_nearest", TextureFilter::LinearMipmapNearest},
        {"nearest_mipmap_linear", TextureFilter::NearestMipmapLinear},
        {"linear_mipmap_linear", TextureFilter::LinearMipmapLinear}};
    for (const auto& [name, value] : filters) {
        SCOPED_TRACE(name);
        Scene s = parse(std::string("[material.m]\ntexture = { file = \"t.ppm\", min_filter = \"") +
                        name + "\" }\n");
        EXPECT_EQ(s.materials[1].texture.sampler.min_filter, value);
        if (value == TextureFilter::Nearest || value == TextureFilter::Linear) {
            Scene mag =
                parse(std::string("[material.m]\ntexture = { file = \"t.ppm\", mag_filter = \"") +
                      name + "\" }\n");
            EXPECT_EQ(mag.materials[1].texture.sampler.mag_filter, value);
        }
    }
    Scene srgb = parse("[material.m]\ntexture = { file = \"t.ppm\", color_space = \"srgb\" }\n");
    EXPECT_EQ(srgb.materials[1].texture.color_space, ColorSpace::Srgb);
    Scene linear =
        parse("[material.m]\ntexture = { file = \"t.ppm\", color_space = \"linear\" }\n");
    EXPECT_EQ(linear.materials[1].texture.color_space, ColorSpace::Linear);
}

TEST_F(SceneTomlTextures, MaterialsNamingOneFileShareOneTexture) {
    Scene s = parse(R"([material.a]
texture = "t.ppm"
[material.b]
texture = { file = "./t.ppm", wrap = "clamp" }
[material.c]
texture = "sub/../t.ppm"
[material.plain]
[material.default]
texture = "t.ppm"
)");
    ASSERT_EQ(s.materials.size(), 5u);  // default, a, b, c, plain
    ASSERT_EQ(s.textures.size(), 1u);
    for (size_t i : {0, 1, 2, 3}) {
        EXPECT_EQ(s.materials[i].texture.file, path("t.ppm")) << s.materials[i].name;
        EXPECT_EQ(s.materials[i].texture.index, 0) << s.materials[i].name;
    }
    EXPECT_EQ(s.materials[4].name, "plain");
    EXPECT_EQ(s.materials[4].texture.index, -1);
    // Sharing the image does not share the sampler.
    EXPECT_EQ(s.materials[2].texture.sampler.wrap_s, TextureWrap::ClampToEdge);
    EXPECT_EQ(s.materials[1].texture.sampler.wrap_s, TextureWrap::Repeat);
}

TEST_F(SceneTomlTextures, OneFileInTwoColourSpacesIsTwoTextures) {
    write_ppm(m_dir / "grey.ppm", 1, 1, {51, 51, 51});  // 0.2
    Scene s = parse(R"([material.a]
texture = "grey.ppm"
[material.b]
texture = { file = "grey.ppm", color_space = "linear" }
[material.c]
texture = { file = "grey.ppm", color_space = "srgb" }
)");
    ASSERT_EQ(s.textures.size(), 2u);
    const scene::TextureMap& a = s.materials[1].texture;
    const scene::TextureMap& b = s.materials[2].texture;
    const scene::TextureMap& c = s.materials[3].texture;
    ASSERT_TRUE(a.loaded() && b.loaded() && c.loaded());
    EXPECT_NE(a.index, b.index);
    EXPECT_EQ(a.index, c.index);
    // ((0.2 + 0.055) / 1.055)^2.4 = 0.033105
    expect_color_near(s.textures[static_cast<size_t>(a.index)].levels[0].at(0, 0), Color(0.033105f),
                      "srgb");
    expect_color_near(s.textures[static_cast<size_t>(b.index)].levels[0].at(0, 0), Color(0.2f),
                      "linear");
}

TEST_F(SceneTomlTextures, SubTableForm) {
    Scene s = parse(R"([material.m]
diffuse = 1
[material.m.texture]
file = "t.ppm"
wrap_s = "clamp"
min_filter = "nearest"
color_space = "linear"
offset = [0.5, 0.25]
)");
    ASSERT_EQ(s.materials.size(), 2u);  // "texture" is not a material
    const scene::Material& m = s.materials[1];
    EXPECT_EQ(m.name, "m");
    EXPECT_EQ(m.diffuse, Color(1.0f));
    EXPECT_EQ(m.texture.file, path("t.ppm"));
    EXPECT_EQ(m.texture.sampler.wrap_s, TextureWrap::ClampToEdge);
    EXPECT_EQ(m.texture.sampler.wrap_t, TextureWrap::Repeat);
    EXPECT_EQ(m.texture.sampler.min_filter, TextureFilter::Nearest);
    EXPECT_EQ(m.texture.sampler.mag_filter, TextureFilter::Linear);
    EXPECT_EQ(m.texture.color_space, ColorSpace::Linear);
    EXPECT_EQ(m.texture.scale, Vec2(1.0f));
    EXPECT_EQ(m.texture.offset, Vec2(0.5f, 0.25f));
    EXPECT_EQ(m.texture.index, 0);
    ASSERT_EQ(s.textures.size(), 1u);
    EXPECT_EQ(s.textures[0].width(), 2);
}

// ---- texture errors --------------------------------------------------------------------------

TEST_F(SceneTomlTextures, MissingTextureFileIsAnErrorNamingThePath) {
    EXPECT_EQ(error_of("[material.m]\ntexture = \"nope.png\"\n"),
              "test.toml:2:11: error: material.m.texture: cannot read '" + path("nope.png") +
                  "': No such file or directory\n"
                  "    texture = \"nope.png\"\n"
                  "              ^");
    EXPECT_EQ(first_line(error_of("[material.default]\ntexture = \"img/nope.png\"\n")),
              "test.toml:2:11: error: material.default.texture: cannot read '" +
                  path("img/nope.png") + "': No such file or directory");
    EXPECT_EQ(
        first_line(error_of("[material.m]\ntexture = { file = \"nope.png\", wrap = \"clamp\" }\n")),
        "test.toml:2:20: error: material.m.texture: cannot read '" + path("nope.png") +
            "': No such file or directory");
    // Table forms: at the `file` value, where the name is.
    EXPECT_EQ(first_line(error_of("[material.m.texture]\nfile = \"nope.png\"\n")),
              "test.toml:2:8: error: material.m.texture: cannot read '" + path("nope.png") +
                  "': No such file or directory");
    // Every material naming the missing file gets its error, also one no object uses.
    std::vector<std::string> errors =
        errors_of("[material.a]\ntexture = \"nope.png\"\n[material.b]\ntexture = \"nope.png\"\n");
    ASSERT_EQ(errors.size(), 2u) << ::testing::PrintToString(errors);
    EXPECT_EQ(first_line(errors[1]), "test.toml:4:11: error: material.b.texture: cannot read '" +
                                         path("nope.png") + "': No such file or directory");
}

TEST_F(SceneTomlTextures, CorruptTextureFileIsAnError) {
    write_text(m_dir / "text.png", "this is not a PNG\n");
    write_text(m_dir / "empty.ppm", "");
    fs::create_directories(m_dir / "folder.png");
    for (const char* name : {"text.png", "empty.ppm", "folder.png"}) {
        SCOPED_TRACE(name);
        std::string e =
            first_line(error_of(std::string("[material.m]\ntexture = \"") + name + "\"\n"));
        std::string prefix =
            "test.toml:2:11: error: material.m.texture: cannot read '" + path(name) + "': ";
        EXPECT_EQ(e.substr(0, prefix.size()), prefix) << e;
        EXPECT_GT(e.size(), prefix.size()) << "no reason given: " << e;
    }
}

TEST_F(SceneTomlTextures, TextureValueErrors) {
    EXPECT_EQ(error_of("[material.m]\ntexture = 5\n"),
              "test.toml:2:11: error: material.m.texture: expected a file name or a table "
              "({ file = ... }), got an integer\n"
              "    texture = 5\n"
              "              ^");
    EXPECT_EQ(first_line(error_of("[material.m]\ntexture = [\"t.ppm\"]\n")),
              "test.toml:2:11: error: material.m.texture: expected a file name or a table "
              "({ file = ... }), got an array");
    EXPECT_EQ(first_line(error_of("[material.m]\ntexture = \"\"\n")),
              "test.toml:2:11: error: material.m.texture: empty file name");
    EXPECT_EQ(first_line(error_of("[material.m]\ntexture = { wrap = \"clamp\" }\n")),
              "test.toml:2:11: error: material.m.texture: missing key \"file\"");
    EXPECT_EQ(first_line(error_of("[material.m.texture]\nwrap = \"clamp\"\n")),
              "test.toml:1:1: error: material.m.texture: missing key \"file\"");
    EXPECT_EQ(first_line(error_of("[material.m]\ntexture = { file = 3 }\n")),
              "test.toml:2:20: error: material.m.texture.file: expected a string, got an "
              "integer");
    EXPECT_EQ(error_of("[material.m]\ntexture = { file = \"t.ppm\", wrapp = \"clamp\" }\n"),
              "test.toml:2:29: error: unknown key \"wrapp\" in material.m.texture (did you mean "
              "\"wrap\"?)\n"
              "    texture = { file = \"t.ppm\", wrapp = \"clamp\" }\n"
              "                                ^");
    EXPECT_EQ(first_line(error_of(
                  "[material.m]\ntexture = { file = \"t.ppm\", sampler = \"nearest\" }\n")),
              "test.toml:2:29: error: unknown key \"sampler\" in material.m.texture; expected "
              "one of: file, wrap, wrap_s, wrap_t, min_filter, mag_filter, color_space, scale, "
              "offset, rotation");
    std::vector<std::string> errors = errors_of(
        "[material.m]\ntexture = { file = \"t.ppm\", scale = [1, \"x\"], offset = [0, inf] }\n");
    ASSERT_EQ(errors.size(), 2u) << ::testing::PrintToString(errors);
    EXPECT_EQ(first_line(errors[0]),
              "test.toml:2:41: error: material.m.texture.scale[1]: expected a number, got a "
              "string");
    EXPECT_EQ(first_line(errors[1]),
              "test.toml:2:60: error: material.m.texture.offset[1]: inf is not a finite number");
}

TEST_F(SceneTomlTextures, TextureEnumAndShapeErrorsInFileOrder) {
    std::vector<std::string> errors = errors_of(R"([material.m.texture]
file = "t.ppm"
wrap = "clamped"
wrap_s = "mirror"
wrap_t = 0
min_filter = "bilinear"
mag_filter = "linear_mipmap_linear"
color_space = "sRGB"
scale = [1, 2, 3]
offset = 0.5
)");
    ASSERT_EQ(errors.size(), 8u) << ::testing::PrintToString(errors);
    const char* expected[] = {
        "test.toml:3:8: error: material.m.texture.wrap: unknown value \"clamped\" (did you "
        "mean \"clamp\"?); expected one of: repeat, clamp, mirrored_repeat",
        "test.toml:4:10: error: material.m.texture.wrap_s: unknown value \"mirror\"; expected "
        "one of: repeat, clamp, mirrored_repeat",
        "test.toml:5:10: error: material.m.texture.wrap_t: expected a string (one of: repeat, "
        "clamp, mirrored_repeat), got an integer",
        "test.toml:6:14: error: material.m.texture.min_filter: unknown value \"bilinear\" (did "
        "you mean \"linear\"?); expected one of: nearest, linear, nearest_mipmap_nearest, "
        "linear_mipmap_nearest, nearest_mipmap_linear, linear_mipmap_linear",
        // A mipmap filter is no magnification filter (as in OpenGL).
        "test.toml:7:14: error: material.m.texture.mag_filter: unknown value "
        "\"linear_mipmap_linear\"; expected one of: nearest, linear",
        // Names are exact, lower case.
        "test.toml:8:15: error: material.m.texture.color_space: unknown value \"sRGB\"; "
        "expected one of: srgb, linear",
        "test.toml:9:9: error: material.m.texture.scale: expected a number or an array of 2 "
        "numbers, got 3 values",
        "test.toml:10:10: error: material.m.texture.offset: expected an array of 2 numbers, got "
        "a floating-point number",
    };
    for (size_t i = 0; i < std::size(expected); ++i) EXPECT_EQ(first_line(errors[i]), expected[i]);
}

// Bug: stb_image 2.27 ignores a short read of PNM pixel data, so a truncated PPM loads with
// uninitialised texels instead of failing (src/io/texture_io.cpp does not check the size).
TEST_F(SceneTomlTextures, TruncatedPpmIsAnError) {
    write_text(m_dir / "short.ppm", std::string("P6\n2 2\n255\n") + "abc");  // 9 bytes short
    std::string e = first_line(error_of("[material.m]\ntexture = \"short.ppm\"\n"));
    std::string prefix =
        "test.toml:2:11: error: material.m.texture: cannot read '" + path("short.ppm") + "': ";
    EXPECT_EQ(e.substr(0, prefix.size()), prefix) << e;
}

// Bug: parse_scene_with promises override errors at the override's origin and text; a missing
// file set by an override of the `file` key is reported at the scene file's `texture` table,
// whose source line shows the file's (good) name.
TEST_F(SceneTomlTextures, MissingFileFromAnOverrideOfFileNamesTheOverride) {
    std::string e = error_of("[material.m]\ntexture = { file = \"t.ppm\" }\n",
                             {{"material.m.texture.file", "nope.png"}});
    EXPECT_EQ(e.rfind("override: error: ", 0), 0u) << e;
    EXPECT_NE(e.find("cannot read '" + path("nope.png") + "'"), std::string::npos) << e;
}

// Bug: `texture = ""` is an error, `texture = { file = "" }` is silently no texture.
TEST_F(SceneTomlTextures, EmptyFileNameInTableFormIsAnError) {
    std::vector<std::string> errors = errors_of("[material.m]\ntexture = { file = \"\" }\n");
    ASSERT_EQ(errors.size(), 1u) << ::testing::PrintToString(errors);
    EXPECT_NE(errors[0].find("empty file name"), std::string::npos) << errors[0];
}

// ---- textures and meshes ---------------------------------------------------------------------

TEST_F(SceneTomlTextures, TexturedMaterialOnMeshWithoutTexCoordsWarns) {
    write_text(m_dir / "flat.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    std::vector<Diagnostic> warnings;
    Scene s = parse(R"([material.m]
texture = "t.ppm"
[[object]]
shape = "mesh"
file = "flat.obj"
material = "m"
[[object]]
shape = "cube"
material = "m"
[[object]]
shape = "mesh"
file = "flat.obj"
[[object]]
shape = "sphere"
material = "m"
)",
                    &warnings);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0].to_string(),
              "test.toml:3:1: warning: object[0]: material \"m\" has a texture, but this mesh has "
              "no texture coordinates; it is drawn untextured\n"
              "    [[object]]\n"
              "    ^");
    EXPECT_FALSE(s.objects[0].mesh.has_uvs());
    EXPECT_TRUE(s.objects[1].mesh.has_uvs());
    EXPECT_EQ(s.materials[1].texture.index, 0);  // still loaded, for the cube and sphere
}

/// A one-triangle OBJ with texture coordinates whose MTL material "painted" has `map_Kd`.
void write_textured_obj(const fs::path& obj, const std::string& map_kd) {
    write_text(obj, "mtllib " + obj.stem().string() +
                        ".mtl\n"
                        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                        "usemtl painted\nf 1/1 2/2 3/3\n");
    write_text(obj.parent_path() / (obj.stem().string() + ".mtl"),
               "newmtl painted\nKd 1 1 1\nmap_Kd " + map_kd + "\n");
}

TEST_F(SceneTomlTextures, MissingModelTextureIsAWarning) {
    write_textured_obj(m_dir / "model.obj", "missing.png");
    std::vector<Diagnostic> warnings;
    Scene s = parse(R"([[object]]
name = "thing"
shape = "mesh"
file = "model.obj"
[[object]]
shape = "mesh"
file = "model.obj"
)",
                    &warnings);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0].to_string(),
              "test.toml:4:8: warning: object[0].file: material \"thing\": cannot read '" +
                  path("missing.png") +
                  "': No such file or directory; drawn without its texture\n"
                  "    file = \"model.obj\"\n"
                  "           ^");
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.objects[0].material, 1u);
    EXPECT_EQ(s.objects[1].material, 1u);
    EXPECT_EQ(s.materials[1].texture.file, path("missing.png"));
    EXPECT_EQ(s.materials[1].texture.index, -1);
    EXPECT_TRUE(s.textures.empty());
    // The object naming its own material does not use the model's, so it is not loaded at all.
    std::vector<Diagnostic> none;
    Scene own = parse(
        "[[object]]\nshape = \"mesh\"\nfile = \"model.obj\"\nmaterial = \"default\"\n", &none);
    EXPECT_TRUE(none.empty()) << none[0].to_string();
    EXPECT_TRUE(own.textures.empty());
}

TEST_F(SceneTomlTextures, ModelTexturesResolveAgainstTheModelsFolder) {
    write_ppm(m_dir / "models/tex/wood.ppm", 1, 2, {10, 20, 30, 40, 50, 60});
    write_textured_obj(m_dir / "models/box.obj", "tex/wood.ppm");
    std::vector<Diagnostic> warnings;
    Scene s = parse(R"([material.s]
texture = "models/tex/wood.ppm"
[[object]]
shape = "mesh"
file = "models/box.obj"
)",
                    &warnings);
    EXPECT_TRUE(warnings.empty()) << warnings[0].to_string();
    ASSERT_EQ(s.materials.size(), 3u);  // default, s, the model's
    EXPECT_EQ(s.objects[0].material, 2u);
    EXPECT_EQ(s.materials[2].texture.file, path("models/tex/wood.ppm"));
    // The same file from the scene and from the model: one texture.
    ASSERT_EQ(s.textures.size(), 1u);
    EXPECT_EQ(s.materials[1].texture.index, 0);
    EXPECT_EQ(s.materials[2].texture.index, 0);
    EXPECT_EQ(s.textures[0].width(), 1);
    EXPECT_EQ(s.textures[0].height(), 2);
    ASSERT_EQ(s.objects[0].mesh.uvs.size(), 3u);
}

TEST_F(SceneTomlTextures, ObjectsSharingAMeshFileEachGetTheWholeMesh) {
    write_text(m_dir / "quad.obj",
               "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
               "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
               "s 1\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n");
    Scene s = parse(R"([[object]]
shape = "mesh"
file = "quad.obj"
[[object]]
shape = "cube"
[[object]]
shape = "mesh"
file = "./quad.obj"
translate = [1, 0, 0]
[[object]]
shape = "mesh"
file = "sub/../quad.obj"
)");
    ASSERT_EQ(s.objects.size(), 4u);
    for (size_t i : {0, 2, 3}) {
        SCOPED_TRACE(i);
        const scene::Mesh& m = s.objects[i].mesh;
        ASSERT_EQ(m.triangle_count(), 2u);
        ASSERT_EQ(m.vertex_count(), 4u);
        ASSERT_EQ(m.uvs.size(), 4u);
        EXPECT_EQ(m.normals.size(), 4u);
        // Corners in file order: 1 2 3, 1 3 4; s = x and t = y here.
        const Vec3 v[] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}};
        for (size_t k = 0; k < 6; ++k) {
            EXPECT_EQ(m.positions[m.indices[k]], v[k]) << k;
            EXPECT_EQ(m.uvs[m.indices[k]], Vec2(v[k].x, v[k].y)) << k;
        }
    }
}

TEST_F(SceneTomlTextures, ObjFacesWithoutSmoothingAreFlatUnlessNormalsAreRecomputed) {
    // A cube without vn and s lines: flat, as Blender reads it (24 vertices, one normal per
    // face); with a `normals` key the scene recomputes them and the file's faces are not split.
    std::string cube =
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
        "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n";
    write_text(m_dir / "cube.obj", cube);
    write_text(m_dir / "cube2.obj", cube);
    Scene s = parse(R"([[object]]
shape = "mesh"
file = "cube.obj"
[[object]]
shape = "mesh"
file = "cube2.obj"
normals = "angle"
)");
    const scene::Mesh& flat = s.objects[0].mesh;
    ASSERT_EQ(flat.triangle_count(), 12u);
    EXPECT_EQ(flat.vertex_count(), 24u);
    for (size_t t = 0; t < 12; ++t)
        for (size_t k = 0; k < 3; ++k)
            EXPECT_LT(glm::length(flat.normals[flat.indices[3 * t + k]] - flat.face_normal(t)),
                      1e-6f);
    const scene::Mesh& smooth = s.objects[1].mesh;
    EXPECT_EQ(smooth.vertex_count(), 8u);
    for (size_t v = 0; v < 8; ++v) {
        const Vec3 diagonal = glm::normalize(2.0f * smooth.positions[v] - Vec3(1.0f));
        EXPECT_LT(glm::length(smooth.normals[v] - diagonal), 1e-5f);
    }
}

TEST_F(SceneTomlTextures, CreaseSplitsKeepTextureCoordinates) {
    // Two faces at 90° sharing the edge from vertex 1 to vertex 3, with one texture coordinate
    // each there: a crease angle of 30° duplicates both shared vertices.
    write_text(m_dir / "fold.obj",
               "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
               "vt 0.25 0.5\nvt 1 0\nvt 0.75 0.125\nvt 0 1\n"
               "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n");
    Scene s = parse(R"([[object]]
shape = "mesh"
file = "fold.obj"
normals = "average"
crease_angle = 30
[[object]]
shape = "mesh"
file = "fold.obj"
normals = "average"
)");
    const Vec2 uv[] = {{0.25f, 0.5f}, {1, 0},          {0.75f, 0.125f},
                       {0.25f, 0.5f}, {0.75f, 0.125f}, {0, 1}};
    const scene::Mesh& creased = s.objects[0].mesh;
    ASSERT_EQ(creased.vertex_count(), 6u);  // 4 + 2 copies
    ASSERT_EQ(creased.uvs.size(), 6u);
    ASSERT_EQ(creased.normals.size(), 6u);
    ASSERT_EQ(creased.indices.size(), 6u);
    for (size_t k = 0; k < 6; ++k) {
        EXPECT_EQ(creased.uvs[creased.indices[k]], uv[k]) << k;
        EXPECT_EQ(creased.normals[creased.indices[k]], k < 3 ? Vec3(0, 0, 1) : Vec3(1, 0, 0)) << k;
    }
    const scene::Mesh& smooth = s.objects[1].mesh;  // crease angle 180: nothing split
    ASSERT_EQ(smooth.vertex_count(), 4u);
    ASSERT_EQ(smooth.uvs.size(), 4u);
    for (size_t k = 0; k < 6; ++k) EXPECT_EQ(smooth.uvs[smooth.indices[k]], uv[k]) << k;
}

TEST(SceneToml, CreaseSplitsOfBuiltInShapesKeepTextureCoordinates) {
    Scene s = parse(R"([[object]]
shape = "cube"
normals = "average"
crease_angle = 30
[[object]]
shape = "sphere"
stacks = 2
slices = 4
normals = "average"
crease_angle = 30
)");
    const scene::Mesh& cube = s.objects[0].mesh;
    EXPECT_EQ(cube.uvs.size(), cube.positions.size());
    EXPECT_EQ(cube.normals.size(), cube.positions.size());
    // An octahedron: faces 70.5° apart, so every face is its own fan and the ring vertices
    // (each used by up to 4 faces) are duplicated.
    const scene::Mesh& sphere = s.objects[1].mesh;
    ASSERT_EQ(sphere.triangle_count(), 8u);
    EXPECT_GT(sphere.vertex_count(), 15u);  // (2 + 1) rings of (4 + 1) vertices before
    ASSERT_EQ(sphere.uvs.size(), sphere.positions.size());
    // Corner uvs as make_sphere lays them out: first the 4 triangles at the +y pole
    // (ring 1, j), (ring 1, j + 1), (pole, j + 1); then the 4 at the -y pole
    // (ring 1, j), (pole, j), (ring 1, j + 1); s = j / 4, t = 1, 0.5, 0 from +y to -y.
    std::vector<Vec2> expected;
    for (int j = 0; j < 4; ++j) {
        float s0 = static_cast<float>(j) / 4, s1 = static_cast<float>(j + 1) / 4;
        expected.insert(expected.end(), {{s0, 0.5f}, {s1, 0.5f}, {s1, 1.0f}});
    }
    for (int j = 0; j < 4; ++j) {
        float s0 = static_cast<float>(j) / 4, s1 = static_cast<float>(j + 1) / 4;
        expected.insert(expected.end(), {{s0, 0.5f}, {s0, 0.0f}, {s1, 0.5f}});
    }
    for (size_t k = 0; k < expected.size(); ++k) {
        EXPECT_EQ(sphere.uvs[sphere.indices[k]], expected[k]) << "corner " << k;
    }
}

TEST(SceneToml, BuiltInShapesHaveTextureCoordinates) {
    Scene s = parse(R"([[object]]
shape = "plane"
[[object]]
shape = "sphere"
radius = 2
stacks = 3
slices = 5
[[object]]
shape = "cube"
)");
    const scene::Mesh& plane = s.objects[0].mesh;
    ASSERT_EQ(plane.uvs.size(), plane.positions.size());
    for (size_t i = 0; i < plane.positions.size(); ++i) {
        const Vec3& p = plane.positions[i];
        // (-1, 0, 1) -> (0, 0), (1, 0, 1) -> (1, 0), (1, 0, -1) -> (1, 1), (-1, 0, -1) -> (0, 1)
        EXPECT_EQ(plane.uvs[i], Vec2((p.x + 1) / 2, (1 - p.z) / 2)) << to_string(p);
    }
    const scene::Mesh& sphere = s.objects[1].mesh;
    ASSERT_EQ(sphere.uvs.size(), sphere.positions.size());
    for (size_t i = 0; i < sphere.positions.size(); ++i) {
        const Vec3& p = sphere.positions[i];
        const Vec2& uv = sphere.uvs[i];
        // t = 0 at the -y pole, 1 at the +y pole, by the polar angle.
        EXPECT_NEAR(uv.y, 1.0f - std::acos(std::clamp(p.y / 2, -1.0f, 1.0f)) / pi, 1e-5f)
            << to_string(p);
        if (std::hypot(p.x, p.z) < 1e-3f) continue;  // a pole: any s
        // s from the +z seam towards +x.
        float phi = std::atan2(p.x, p.z);
        if (phi < -1e-4f) phi += 2 * pi;
        float s_expected = phi / (2 * pi);
        bool on_seam = std::abs(s_expected) < 1e-5f || std::abs(s_expected - 1) < 1e-5f;
        if (on_seam) {
            EXPECT_TRUE(uv.x == 0.0f || uv.x == 1.0f) << to_string(p) << " " << to_string(uv);
        } else {
            EXPECT_NEAR(uv.x, s_expected, 1e-5f) << to_string(p);
        }
    }
    const scene::Mesh& cube = s.objects[2].mesh;
    ASSERT_EQ(cube.uvs.size(), cube.positions.size());
    for (const Vec2& uv : cube.uvs) {
        EXPECT_TRUE((uv.x == 0 || uv.x == 1) && (uv.y == 0 || uv.y == 1)) << to_string(uv);
    }
    // Each face holds the whole texture once (uv area 1 over its triangles), and no triangle
    // of any shape shows its texture mirrored.
    std::vector<std::pair<Vec3, float>> face_area;
    for (size_t t = 0; t < cube.triangle_count(); ++t) {
        Vec3 n = cube.face_normal(t);
        auto it = std::find_if(face_area.begin(), face_area.end(),
                               [&](const auto& f) { return glm::length(f.first - n) < 1e-5f; });
        if (it == face_area.end()) it = face_area.insert(face_area.end(), {n, 0.0f});
        it->second += uv_area2(cube, t) / 2;
    }
    ASSERT_EQ(face_area.size(), 6u);
    for (const auto& [n, area] : face_area) EXPECT_EQ(area, 1.0f) << to_string(n);
    for (const scene::Object& o : s.objects) {
        for (size_t t = 0; t < o.mesh.triangle_count(); ++t) {
            EXPECT_GT(uv_area2(o.mesh, t), 0.0f)
                << "triangle " << t << " of " << o.mesh.to_string();
        }
    }
}

// ---- overrides of texture keys ---------------------------------------------------------------

TEST_F(SceneTomlTextures, OverridesReachTextureKeys) {
    const char* sub_table = R"([material.m]
[material.m.texture]
file = "t.ppm"
wrap = "clamp"
)";
    Scene s = parse(
        sub_table, nullptr,
        {{"material.m.texture.min_filter", "nearest"}, {"material.m.texture.scale", "[2, 4]"}});
    const scene::TextureMap& t = s.materials[1].texture;
    EXPECT_EQ(t.sampler.min_filter, TextureFilter::Nearest);
    EXPECT_EQ(t.scale, Vec2(2.0f, 4.0f));
    EXPECT_EQ(t.sampler.wrap_s, TextureWrap::ClampToEdge);  // the file's, untouched
    EXPECT_EQ(t.index, 0);

    // An inline table is a table too.
    Scene inline_table = parse("[material.m]\ntexture = { file = \"t.ppm\" }\n", nullptr,
                               {{"material.m.texture.color_space", "linear"}});
    EXPECT_EQ(inline_table.materials[1].texture.color_space, ColorSpace::Linear);

    // The whole texture, in either form.
    Scene whole =
        parse("[material.m]\ntexture = \"missing.png\"\n", nullptr,
              {{"material.m.texture", "{ file = \"t.ppm\", wrap_t = \"mirrored_repeat\" }"}});
    EXPECT_EQ(whole.materials[1].texture.file, path("t.ppm"));
    EXPECT_EQ(whole.materials[1].texture.sampler.wrap_t, TextureWrap::MirroredRepeat);
    EXPECT_EQ(whole.materials[1].texture.index, 0);

    // `texture` as a bare key: every material of the file.
    Scene bare = parse("[material.a]\n[material.b]\n", nullptr, {{"texture", "t.ppm"}});
    ASSERT_EQ(bare.materials.size(), 3u);
    EXPECT_FALSE(bare.materials[0].texture.has_file());  // default: not in the file
    EXPECT_EQ(bare.materials[1].texture.index, 0);
    EXPECT_EQ(bare.materials[2].texture.index, 0);
    EXPECT_EQ(bare.textures.size(), 1u);
}

TEST_F(SceneTomlTextures, OverrideErrorsInTextureKeys) {
    EXPECT_EQ(error_of("[material.m.texture]\nfile = \"t.ppm\"\n",
                       {{"material.m.texture.wrap_s", "bogus"}}),
              "override: error: material.m.texture.wrap_s: unknown value \"bogus\"; expected one "
              "of: repeat, clamp, mirrored_repeat\n"
              "    material.m.texture.wrap_s = bogus\n"
              "    " +
                  std::string(28, ' ') + "^");
    // A string texture has no sub-keys.
    EXPECT_EQ(
        error_of("[material.m]\ntexture = \"t.ppm\"\n", {{"material.m.texture.wrap", "clamp"}}),
        "override: error: material.m.texture.wrap: material.m.texture is a string, not a "
        "table");
    EXPECT_EQ(first_line(error_of("[material.m.texture]\nfile = \"t.ppm\"\n",
                                  {{"material.m.texture.filter", "nearest"}})),
              "override: error: unknown key \"filter\" in material.m.texture (did you mean "
              "\"file\"?)");
    // A missing file set by an override names the path.
    std::string e =
        error_of("[material.m]\ntexture = \"t.ppm\"\n", {{"material.m.texture", "\"nope.png\""}});
    EXPECT_EQ(first_line(e), "override: error: material.m.texture: cannot read '" +
                                 path("nope.png") + "': No such file or directory");
}

}  // namespace
}  // namespace illum::io
