#include "io/scene_toml.h"

#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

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
    EXPECT_EQ(s.image.encoding, scene::Encoding::Srgb);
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
    EXPECT_EQ(s.image.encoding, scene::Encoding::Raw);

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
              "test.toml:2:10: error: image.height: 0 is out of range; allowed [1, 268435456]\n"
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
              "test.toml:6:9: error: image.width: 0 is out of range; allowed [1, 268435456]");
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

}  // namespace
}  // namespace illum::io
