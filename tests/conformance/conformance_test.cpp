// OpenGL conformance: each scene rendered by illum's rasterizer (model = opengl, encoding =
// raw, flat_rule = provoking) and by Mesa's OpenGL, compared pixel by pixel. Pass: every
// channel within 1/255 on at least 99.95 % of the pixels (ISSUE 2, section 9).
#include "conformance/compare.h"
#include "conformance/scenes.h"
#include "raster/rasterizer.h"
#include "support/gl_reference.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace illum::test {
namespace {

GlReference& reference() {
    static GlReference gl(256, 256);
    return gl;
}

class Conformance : public ::testing::TestWithParam<std::string> {};

TEST_P(Conformance, MatchesOpenGL) {
    ConformanceScene c = conformance_scene(GetParam());
    image::Image gl = reference().render(c.scene);
    image::Image illum = quantize_unorm8(raster::render(c.scene));
    ASSERT_EQ(illum.width, gl.width);
    ASSERT_EQ(illum.height, gl.height);

    Comparison cmp = compare_unorm8(illum, gl);
    std::printf("%-26s %s\n", c.name.c_str(), cmp.to_string().c_str());
    RecordProperty("fraction_within", std::to_string(cmp.fraction_within));
    RecordProperty("max_error_levels", cmp.max_levels);
    RecordProperty("pixels_over", std::to_string(cmp.pixels_over));
    // ILLUM_CONFORMANCE_IMAGES=1 keeps the images of passing scenes too, for looking at.
    const char* keep = std::getenv("ILLUM_CONFORMANCE_IMAGES");
    if (!cmp.passes() || (keep != nullptr && std::string(keep) == "1")) {
        write_comparison_images(test_output_dir(), illum, gl);
    }
    if (!cmp.passes()) {
        std::filesystem::path dir = test_output_dir();
        ADD_FAILURE() << c.name << ": " << cmp.to_string() << " (need " << 100.0 * required_fraction
                      << " %); images in " << dir.string()
                      << "\nGL renderer: " << reference().renderer();
    }
}

INSTANTIATE_TEST_SUITE_P(Scenes, Conformance, ::testing::ValuesIn(conformance_scene_names()),
                         [](const auto& info) { return info.param; });

// Textures against OpenGL's own sampling: the same images decoded by OpenGL (GL_SRGB8_ALPHA8
// or GL_RGBA8), mipmapped by GL_GENERATE_MIPMAP and filtered by llvmpipe.
std::vector<std::string> textured_scene_names() {
    std::vector<std::string> names;
    for (const ConformanceScene& c : textured_conformance_scenes()) names.push_back(c.name);
    return names;
}

class TexturedConformance : public ::testing::TestWithParam<std::string> {};

TEST_P(TexturedConformance, MatchesOpenGL) {
    ConformanceScene c = conformance_scene(GetParam());
    image::Image gl = reference().render(c.scene, c.textures);
    image::Image illum = quantize_unorm8(raster::render(c.scene));
    Comparison cmp = compare_unorm8(illum, gl);
    std::printf("%-32s %s\n", c.name.c_str(), cmp.to_string().c_str());
    RecordProperty("fraction_within", std::to_string(cmp.fraction_within));
    RecordProperty("max_error_levels", cmp.max_levels);
    RecordProperty("fraction_within_4", std::to_string(cmp.fraction_within_4));
    RecordProperty("mean_error_levels", std::to_string(cmp.mean_levels));
    // Magnified textures: the usual criterion (bilinear filtering and wrapping are exact in
    // OpenGL). Minified: where the level or the mipmaps differ the colour moves by a few
    // levels, so most pixels within 4/255 and a mean error below half a level.
    bool passes =
        c.minified ? cmp.fraction_within_4 >= 0.99 && cmp.mean_levels <= 0.5 : cmp.passes();
    const char* keep = std::getenv("ILLUM_CONFORMANCE_IMAGES");
    if (!passes || (keep != nullptr && std::string(keep) == "1")) {
        write_comparison_images(test_output_dir(), illum, gl);
    }
    if (!passes) {
        ADD_FAILURE() << c.name << ": " << cmp.to_string() << "; images in "
                      << test_output_dir().string();
    }
}

INSTANTIATE_TEST_SUITE_P(Textures, TexturedConformance, ::testing::ValuesIn(textured_scene_names()),
                         [](const auto& info) { return info.param; });

// The lecture's models (phong, blinn-phong, lambert) have no fixed-function equivalent; the
// reference evaluates them in GLSL from the same GL light and material state, independently of
// shading/. Same criterion as above.
struct ModelCase {
    std::string scene;
    scene::IlluminationModel model;
};

std::vector<ModelCase> model_cases() {
    std::vector<ModelCase> cases;
    for (const char* name : {"sphere_s10", "lowpoly_flat", "lowpoly_gouraud", "lecture_both",
                             "spot_plane", "local_viewer", "two_sided_gouraud",
                             "textured_linear_gouraud", "textured_linear_phong"}) {
        for (auto model : {scene::IlluminationModel::Phong, scene::IlluminationModel::BlinnPhong,
                           scene::IlluminationModel::Lambert}) {
            cases.push_back({name, model});
        }
    }
    return cases;
}

std::string case_name(const ModelCase& c) {
    std::string model = scene::to_string(c.model);
    for (char& ch : model) {
        if (ch == '-') ch = '_';
    }
    return c.scene + "_" + model;
}

class ModelConformance : public ::testing::TestWithParam<ModelCase> {};

TEST_P(ModelConformance, MatchesGlsl) {
    ConformanceScene c = conformance_scene(GetParam().scene);
    c.scene.render.model = GetParam().model;
    image::Image gl = reference().render(c.scene, c.textures);
    image::Image illum = quantize_unorm8(raster::render(c.scene));
    Comparison cmp = compare_unorm8(illum, gl);
    std::printf("%-32s %s\n", case_name(GetParam()).c_str(), cmp.to_string().c_str());
    RecordProperty("fraction_within", std::to_string(cmp.fraction_within));
    RecordProperty("max_error_levels", cmp.max_levels);
    if (!cmp.passes()) {
        write_comparison_images(test_output_dir(), illum, gl);
        ADD_FAILURE() << case_name(GetParam()) << ": " << cmp.to_string() << "; images in "
                      << test_output_dir().string();
    }
}

INSTANTIATE_TEST_SUITE_P(Models, ModelConformance, ::testing::ValuesIn(model_cases()),
                         [](const auto& info) { return case_name(info.param); });

}  // namespace
}  // namespace illum::test
