// Checks of the OpenGL reference itself, independent of illum's rasterizer: the image is the
// right way up, a hand-computed pixel comes out, every conformance scene draws something, and
// the GLSL per-vertex equation agrees with Mesa's fixed-function lighting.
#include "support/gl_reference.h"

#include "conformance/compare.h"
#include "conformance/scenes.h"
#include "io/image_io.h"
#include "scene/primitives.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

namespace illum::test {
namespace {

GlReference& reference() {
    static GlReference gl(256, 256);
    return gl;
}

// The unit square facing the camera (+z), filling the middle of an orthographic view, lit head
// on by a directional light: n = l = h = (0, 0, 1) everywhere.
scene::Scene head_on_scene(scene::ShadingMode shading) {
    scene::Scene s;
    s.image.width = 64;
    s.image.height = 64;
    s.render.shading = shading;
    s.render.model = scene::IlluminationModel::OpenGL;
    s.render.flat_rule = scene::FlatRule::Provoking;
    s.render.global_ambient = Color(0.1f);
    s.camera.projection = scene::Projection::Orthographic;
    s.camera.ortho_height = 4.0f;
    scene::Material m;
    m.ambient = Color(0.2f, 0.4f, 0.6f);
    m.diffuse = Color(0.4f, 0.2f, 0.1f);
    m.specular = Color(0.2f);
    m.emission = Color(0.0f, 0.1f, 0.0f);
    m.shininess = 7.0f;
    s.materials = {m};
    scene::Object o;
    o.mesh = scene::make_plane();
    o.rotate = Vec3(90.0f, 0.0f, 0.0f);  // +y normal -> +z
    s.objects.push_back(o);
    scene::Light l;
    l.position = Vec4(0.0f, 0.0f, 1.0f, 0.0f);
    l.ambient = Color(0.1f);
    s.lights.push_back(l);
    return s;
}

TEST(GlReference, ReportsRenderer) {
    std::string renderer = reference().renderer();
    std::string version = reference().version();
    std::printf("OpenGL renderer: %s\nOpenGL version: %s\n", renderer.c_str(), version.c_str());
    ::testing::Test::RecordProperty("gl_renderer", renderer);
    ::testing::Test::RecordProperty("gl_version", version);
    EXPECT_FALSE(renderer.empty());
}

// emission + ga ka + La ka + kd Ld (n.l = 1) + ks Ls (n.h = 1)
//   = (0, .1, 0) + .1 (.2, .4, .6) + .1 (.2, .4, .6) + (.4, .2, .1) + (.2, .2, .2)
//   = (0.64, 0.58, 0.42) -> 163.2, 147.9, 107.1 -> (163, 148, 107)
TEST(GlReference, HandComputedPixel) {
    for (auto shading :
         {scene::ShadingMode::Flat, scene::ShadingMode::Gouraud, scene::ShadingMode::Phong}) {
        image::Image img = reference().render(head_on_scene(shading));
        ASSERT_EQ(img.width, 64);
        Color c = img.at(32, 32) * 255.0f;
        EXPECT_NEAR(c.x, 163.0f, 1.01f) << scene::to_string(shading);
        EXPECT_NEAR(c.y, 148.0f, 1.01f) << scene::to_string(shading);
        EXPECT_NEAR(c.z, 107.0f, 1.01f) << scene::to_string(shading);
        // The square covers the middle half of the view; the corners show the background.
        EXPECT_EQ(img.at(2, 2), Color(0.0f));
    }
}

// Row 0 of the returned image is the top: an object above the centre shows in the top rows.
TEST(GlReference, RowZeroIsTop) {
    scene::Scene s = head_on_scene(scene::ShadingMode::Gouraud);
    s.objects[0].scale = Vec3(0.5f);
    s.objects[0].translate = Vec3(0.0f, 1.0f, 0.0f);  // covers y in [0.5, 1.5] of [-2, 2]
    image::Image img = reference().render(s);
    EXPECT_NE(img.at(32, 10), Color(0.0f));  // rows 8 to 24 of 64
    EXPECT_EQ(img.at(32, 54), Color(0.0f));
}

TEST(GlReference, RefusesWhatGlCannotDraw) {
    scene::Scene s = head_on_scene(scene::ShadingMode::Flat);
    s.render.flat_rule = scene::FlatRule::Face;
    EXPECT_THROW(reference().render(s), std::invalid_argument);
    s = head_on_scene(scene::ShadingMode::Phong);
    s.materials[0].shininess = 200.0f;
    EXPECT_THROW(reference().render(s), std::invalid_argument);
    s = head_on_scene(scene::ShadingMode::Phong);
    s.lights.assign(9, s.lights[0]);
    EXPECT_THROW(reference().render(s), std::invalid_argument);
}

TEST(GlReference, UploadOnceDrawMany) {
    scene::Scene s = conformance_scene("sphere_s30_gouraud").scene;
    GlReference gl(s.image.width, s.image.height);
    gl.upload(s);
    gl.draw();
    image::Image first = gl.read_back();
    gl.draw();
    image::Image second = gl.read_back();
    EXPECT_EQ(first.pixels, second.pixels);
    EXPECT_EQ(first.pixels, gl.render(s).pixels);
}

// The GLSL models really differ: the specular lobe changes the picture, lambert has none.
TEST(GlReference, ModelsDiffer) {
    scene::Scene s = conformance_scene("sphere_s10").scene;
    auto render_as = [&](scene::IlluminationModel m) {
        s.render.model = m;
        return reference().render(s);
    };
    image::Image opengl = render_as(scene::IlluminationModel::OpenGL);
    image::Image blinn = render_as(scene::IlluminationModel::BlinnPhong);
    image::Image phong = render_as(scene::IlluminationModel::Phong);
    image::Image lambert = render_as(scene::IlluminationModel::Lambert);
    // Blinn-Phong is OpenGL's lobe without the clamp: equal where nothing exceeds 1.
    EXPECT_GT(compare_unorm8(opengl, blinn).fraction_within, 0.99);
    EXPECT_LT(compare_unorm8(blinn, phong).fraction_within, 0.95);
    EXPECT_LT(compare_unorm8(blinn, lambert).fraction_within, 0.95);
    float brightest = 0.0f;
    for (const Color& c : lambert.pixels) brightest = std::max(brightest, c.z);
    EXPECT_LT(brightest, 0.5f);  // kd.b = 0.18, ka.b = 0.1: no white highlight
}

class GlReferenceScene : public ::testing::TestWithParam<std::string> {};

// Every scene draws a substantial, non-background picture; its PNG is kept for looking at.
TEST_P(GlReferenceScene, DrawsSomething) {
    ConformanceScene c = conformance_scene(GetParam());
    image::Image img = reference().render(c.scene);
    Color background = quantize_unorm8(image::Image(1, 1, c.scene.image.background)).pixels[0];
    image::Image bg(img.width, img.height, background);
    Comparison cmp = compare_unorm8(img, bg);
    double covered = 1.0 - cmp.fraction_within;
    std::printf("%-26s covers %.1f %% of the image\n", c.name.c_str(), 100.0 * covered);
    EXPECT_GT(covered, 0.05);
    std::filesystem::path dir = std::filesystem::path(ILLUM_TEST_OUTPUT_DIR) / "gl_reference";
    std::filesystem::create_directories(dir);
    io::write_image(img, dir / (c.name + ".png"), Encoding::Raw);
}

// The GLSL per-vertex program (the same equation as the Phong-shading fragment program) against
// Mesa's fixed-function lighting on the same vertices: a check of the reference's own GLSL.
TEST_P(GlReferenceScene, GlslMatchesFixedFunction) {
    ConformanceScene c = conformance_scene(GetParam());
    c.scene.render.shading = c.scene.render.shading == scene::ShadingMode::Flat
                                 ? scene::ShadingMode::Flat
                                 : scene::ShadingMode::Gouraud;
    GlReference glsl(c.scene.image.width, c.scene.image.height, {.fixed_function = false});
    image::Image a = reference().render(c.scene);
    image::Image b = glsl.render(c.scene);
    Comparison cmp = compare_unorm8(a, b);
    std::printf("%-26s fixed-function vs GLSL: %s\n", c.name.c_str(), cmp.to_string().c_str());
    EXPECT_GE(cmp.fraction_within, required_fraction) << cmp.to_string();
    if (!cmp.passes()) write_comparison_images(test_output_dir(), b, a);
}

INSTANTIATE_TEST_SUITE_P(Scenes, GlReferenceScene, ::testing::ValuesIn(conformance_scene_names()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace illum::test
