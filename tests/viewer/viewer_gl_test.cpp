// The viewer's GLSL against illum's rasterizer: every conformance scene (and variants with the
// lecture's models, the `face` flat rule, textures) drawn by view::GlRenderer on Mesa and by
// raster::render, compared in 8-bit: every channel within 1/255 on at least 99.9 % of the
// pixels. This is the test that keeps the viewer's shaders/lighting.glsl and
// src/shading/illumination.h one definition (issue 5, item 2).
#include "conformance/compare.h"
#include "conformance/scenes.h"
#include "gl_context.h"
#include "gl_renderer.h"
#include "image/encode.h"
#include "io/scene_toml.h"
#include "raster/rasterizer.h"

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#if defined(__SANITIZE_ADDRESS__)
// Mesa keeps a few allocations (glapi, LLVM's JIT) until the process ends; not ours.
extern "C" const char* __lsan_default_suppressions() {
    return "leak:libEGL_mesa\nleak:libLLVM\nleak:libgallium\nleak:libglapi.so\nleak:swrast_dri\n"
           "leak:libGLX_mesa\nleak:libX11\nleak:libglfw\nleak:libepoxy\n";
}
#endif

namespace illum::test {
namespace {

/// The required fraction of pixels within one 8-bit level (issue 5, item 5).
constexpr double viewer_required_fraction = 0.999;

struct Gl {
    std::unique_ptr<view::GlContext> context;
    std::unique_ptr<view::GlRenderer> renderer;
    std::string why_not;  ///< set when no context could be made
};

Gl& gl() {
    static Gl g = [] {
        Gl g;
        try {
            g.context = view::GlContext::headless();
            g.renderer = std::make_unique<view::GlRenderer>();
            std::printf("viewer context: %s\n", g.context->describe().c_str());
        } catch (const view::NoContextError& e) {
            g.why_not = e.what();
        }
        return g;
    }();
    return g;
}

struct Case {
    std::string name;
    ConformanceScene scene;
};

ConformanceScene with_model(ConformanceScene c, scene::IlluminationModel m, const char* suffix) {
    c.name += suffix;
    c.scene.render.model = m;
    return c;
}

std::vector<ConformanceScene> cases() {
    std::vector<ConformanceScene> out = conformance_scenes();
    for (ConformanceScene& c : textured_conformance_scenes()) out.push_back(std::move(c));
    // The lecture's models (unclamped), on scenes that exercise each rule.
    for (const char* name :
         {"sphere_s10", "lowpoly_flat", "lowpoly_gouraud", "lecture_both", "spot_plane",
          "local_viewer", "two_sided_gouraud", "back_material", "attenuation", "emission_ambient",
          "textured_linear_gouraud", "textured_linear_phong"}) {
        out.push_back(
            with_model(conformance_scene(name), scene::IlluminationModel::Phong, "_phong"));
        out.push_back(with_model(conformance_scene(name), scene::IlluminationModel::BlinnPhong,
                                 "_blinn_phong"));
        out.push_back(
            with_model(conformance_scene(name), scene::IlluminationModel::Lambert, "_lambert"));
    }
    // glTF's smooth spot falloff (KHR_lights_punctual) on the spot scenes.
    for (const char* name : {"spot_plane", "spot_plane_gouraud", "spot_directional"}) {
        ConformanceScene c = conformance_scene(name);
        c.name += "_smooth";
        for (scene::Light& l : c.scene.lights) {
            if (l.is_spot()) l.spot_inner_cutoff = 0.5f * l.spot_cutoff;
        }
        out.push_back(std::move(c));
    }
    // glTF's metallic-roughness BRDF (shading/pbr.h in GLSL): every material made pbr, its
    // diffuse colour as the base, in Phong, Gouraud and flat shading, textured and two-sided.
    for (const char* name :
         {"sphere_s10", "lecture_both", "spot_plane", "local_viewer", "lowpoly_gouraud",
          "lowpoly_flat", "back_material", "textured_linear_phong", "textured_linear_gouraud"}) {
        for (auto [metallic, roughness, suffix] :
             {std::tuple{0.0f, 0.6f, "_pbr_dielectric"}, std::tuple{1.0f, 0.3f, "_pbr_metal"}}) {
            ConformanceScene c = conformance_scene(name);
            c.name += suffix;
            c.scene.render.model = scene::IlluminationModel::Phong;  // unclamped
            for (scene::Material& m : c.scene.materials) {
                m.pbr = scene::PbrMaterial{glm::clamp(m.diffuse, Color(0.0f), Color(1.0f)),
                                           metallic, roughness};
                m.emission += Color(0.05f, 0.1f, 0.0f);  // added after the texture for pbr
            }
            out.push_back(std::move(c));
        }
    }
    // The viewer culls the back faces of closed surfaces seen from outside; from inside a
    // sphere, and with the near plane cutting into one, they are what is seen.
    {
        ConformanceScene inside = conformance_scene("sphere_s10");
        inside.name = "inside_sphere";
        inside.scene.camera.eye = Vec3(0.0f, 0.2f, 0.3f);
        inside.scene.camera.target = Vec3(0.3f, -0.2f, -1.0f);
        inside.scene.camera.near = 0.05f;
        inside.scene.camera.fov = 70.0f;
        inside.scene.render.two_sided = true;
        out.push_back(std::move(inside));
        ConformanceScene cut = conformance_scene("sphere_s10");
        cut.name = "near_plane_cuts_sphere";
        cut.scene.camera.eye = Vec3(0.0f, 0.0f, 3.0f);
        cut.scene.camera.target = Vec3(0.0f, 0.0f, 0.0f);
        cut.scene.camera.near = 2.2f;  // the plane z = 0.8 cuts a hole in the unit sphere
        cut.scene.render.two_sided = true;
        out.push_back(std::move(cut));
    }
    // Shadow maps (raster/shadow_map.h in GLSL): the example's point, spot and directional
    // lights in every shading mode, two-sided, textured-free and pbr, with every filter.
    {
        const scene::Scene shadows =
            io::load_scene(std::string(ILLUM_SOURCE_DIR) + "/examples/lecture/shadows.toml");
        auto add = [&](const char* name, auto&& change) {
            ConformanceScene c{name, shadows};
            c.scene.image.width = 320;
            c.scene.image.height = 240;
            change(c.scene);
            out.push_back(std::move(c));
        };
        using scene::ShadingMode;
        add("shadows_phong", [](scene::Scene&) {});
        add("shadows_gouraud", [](scene::Scene& s) { s.render.shading = ShadingMode::Gouraud; });
        add("shadows_flat_face", [](scene::Scene& s) {
            s.render.shading = ShadingMode::Flat;
            s.render.flat_rule = scene::FlatRule::Face;
        });
        add("shadows_flat_provoking", [](scene::Scene& s) {
            s.render.shading = ShadingMode::Flat;
            s.render.flat_rule = scene::FlatRule::Provoking;
        });
        add("shadows_gouraud_two_sided_opengl", [](scene::Scene& s) {
            s.render.shading = ShadingMode::Gouraud;
            s.render.two_sided = true;
            s.render.model = scene::IlluminationModel::OpenGL;
        });
        add("shadows_filter0_wide_spot", [](scene::Scene& s) {
            s.render.shadow_filter = 0;
            s.lights[1].spot_cutoff = 75.0f;  // a cube map for a spot
        });
        add("shadows_filter4_small_map", [](scene::Scene& s) {
            s.render.shadow_filter = 4;
            s.render.shadow_map_size = 128;
        });
        {
            // A textured floor: the texel modulates the shadowed primary colour.
            std::string text = io::read_scene_text(std::string(ILLUM_SOURCE_DIR) +
                                                   "/examples/lecture/shadows.toml");
            text.replace(text.find("[material.floor]"), 16,
                         "[material.floor]\ntexture = \"../textures/uv-grid.png\"");
            ConformanceScene c{
                "shadows_textured_gouraud",
                io::parse_scene(text, "shadows.toml",
                                std::string(ILLUM_SOURCE_DIR) + "/examples/lecture")};
            c.scene.image.width = 320;
            c.scene.image.height = 240;
            c.scene.render.shading = ShadingMode::Gouraud;
            out.push_back(std::move(c));
        }
        add("shadows_pbr", [](scene::Scene& s) {
            for (scene::Material& m : s.materials)
                m.pbr =
                    scene::PbrMaterial{glm::clamp(m.diffuse, Color(0.0f), Color(1.0f)), 0.5f, 0.4f};
        });
    }
    // illum's own flat rule (OpenGL has none): the face normal at the centroid.
    for (const char* name : {"lowpoly_flat", "depth_flat", "two_sided_gouraud",
                             "back_material_gouraud", "textured_linear_flat", "ellipsoid"}) {
        ConformanceScene c = conformance_scene(name);
        c.name += "_face";
        c.scene.render.shading = scene::ShadingMode::Flat;
        c.scene.render.flat_rule = scene::FlatRule::Face;
        out.push_back(std::move(c));
        ConformanceScene p = conformance_scene(name);
        if (p.scene.render.shading != scene::ShadingMode::Flat) {
            p.name += "_provoking";
            p.scene.render.shading = scene::ShadingMode::Flat;
            out.push_back(std::move(p));
        }
    }
    return out;
}

std::vector<std::string> case_names() {
    std::vector<std::string> names;
    for (const ConformanceScene& c : cases()) names.push_back(c.name);
    return names;
}

ConformanceScene find_case(const std::string& name) {
    for (ConformanceScene& c : cases()) {
        if (c.name == name) return std::move(c);
    }
    throw std::out_of_range(name);
}

class ViewerMatchesRasterizer : public ::testing::TestWithParam<std::string> {};

TEST_P(ViewerMatchesRasterizer, Scene) {
    Gl& g = gl();
    if (!g.renderer) GTEST_SKIP() << "no OpenGL 3.3 context: " << g.why_not;
    ConformanceScene c = find_case(GetParam());
    image::Image viewer = quantize_unorm8(g.renderer->render(c.scene));
    image::Image illum = quantize_unorm8(raster::render(c.scene));
    ASSERT_EQ(viewer.width, illum.width);
    ASSERT_EQ(viewer.height, illum.height);
    Comparison cmp = compare_unorm8(viewer, illum);
    std::printf("%-34s %s\n", c.name.c_str(), cmp.to_string().c_str());
    RecordProperty("fraction_within", std::to_string(cmp.fraction_within));
    RecordProperty("max_error_levels", cmp.max_levels);
    // Minified textures: the mipmap level comes from the 2x2 quad's differences on the GPU
    // and from exact derivatives in illum, so the level (and the colour, by a few levels) can
    // differ; the same criterion as the OpenGL conformance test for these scenes.
    bool passes = c.minified ? cmp.fraction_within_4 >= 0.99 && cmp.mean_levels <= 0.5
                             : cmp.fraction_within >= viewer_required_fraction;
    const char* keep = std::getenv("ILLUM_CONFORMANCE_IMAGES");
    if (!passes || (keep != nullptr && std::string(keep) == "1")) {
        write_comparison_images(test_output_dir(), viewer, illum);
    }
    EXPECT_TRUE(passes) << c.name << ": " << cmp.to_string() << "; images (illum.png = viewer, "
                        << "gl.png = rasterizer) in " << test_output_dir().string();
}

INSTANTIATE_TEST_SUITE_P(Scenes, ViewerMatchesRasterizer, ::testing::ValuesIn(case_names()),
                         [](const auto& info) { return info.param; });

// The viewer keeps its shadow maps while only the camera moves (DrawOptions::reuse_shadow_maps)
// and draws them again when a light, an object's transform or a caster changes: each frame of
// such a sequence, drawn without a new upload, equals the rasterizer's render of it.
TEST(ViewerShadows, ReusedMapsFollowEveryChange) {
    Gl& g = gl();
    if (!g.renderer) GTEST_SKIP() << "no OpenGL 3.3 context: " << g.why_not;
    scene::Scene s =
        io::load_scene(std::string(ILLUM_SOURCE_DIR) + "/examples/lecture/shadows.toml");
    s.image.width = 240;
    s.image.height = 180;
    g.renderer->upload(s);
    auto expect_matches = [&](const char* what) {
        g.renderer->draw(s, s.image.width, s.image.height);
        Comparison cmp = compare_unorm8(quantize_unorm8(g.renderer->read_back()),
                                        quantize_unorm8(raster::render(s)));
        EXPECT_GE(cmp.fraction_within, viewer_required_fraction) << what << ": " << cmp.to_string();
    };
    expect_matches("first frame");
    s.camera.eye = Vec3(1.0f, 3.0f, 7.0f);
    expect_matches("camera moved (maps kept)");
    s.lights[0].position.x -= 1.5f;
    expect_matches("point light moved");
    s.objects[1].translate.x += 0.6f;
    expect_matches("ball moved");
    for (scene::Material& m : s.materials) {
        if (m.name == "blue") m.transmission = Color(1.0f);  // the box turns to glass
    }
    expect_matches("box no longer casts");
    s.render.shadow_map_size = 512;
    expect_matches("map size changed");
}

// A shader that does not compile is reported with the driver's log, and the renderer keeps
// drawing with the programs it had (issue 5, item 7).
TEST(ViewerShaders, CompileErrorKeepsTheOldPrograms) {
    Gl& g = gl();
    if (!g.renderer) GTEST_SKIP() << "no OpenGL 3.3 context: " << g.why_not;
    view::ShaderSources broken = view::builtin_shader_sources();
    broken["scene.frag"] += "\nthis is not GLSL;\n";
    try {
        g.renderer->set_shader_sources(broken);
        FAIL() << "a broken shader compiled";
    } catch (const view::ShaderError& e) {
        EXPECT_NE(std::string(e.what()).find("scene.frag"), std::string::npos) << e.what();
    }
    ConformanceScene c = conformance_scene("sphere_s10");
    Comparison cmp = compare_unorm8(quantize_unorm8(g.renderer->render(c.scene)),
                                    quantize_unorm8(raster::render(c.scene)));
    EXPECT_GE(cmp.fraction_within, viewer_required_fraction) << cmp.to_string();
}

// The window shows the linear frame through present.frag's sRGB encoding (a fit, cheaper than
// pow on llvmpipe): on a ramp of every linear value from -0.1 to 1.1, its 8-bit output is
// io::write_image's (image::srgb_from_linear) within one level, and equal on nearly all.
TEST(ViewerPresent, SrgbEncodingMatchesTheImageWriter) {
    Gl& g = gl();
    if (!g.renderer) GTEST_SKIP() << "no OpenGL 3.3 context: " << g.why_not;
    constexpr int w = 4096, h = 2;
    ConformanceScene c = conformance_scene("sphere_s10");
    g.renderer->upload(c.scene);
    g.renderer->draw(c.scene, w, h);  // makes the w x h frame texture
    std::vector<float> ramp(4 * w * h);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            float v = -0.1f + 1.2f * static_cast<float>(x) / (w - 1);
            for (int ch = 0; ch < 3; ++ch) {  // the channels offset, so each sees other values
                ramp[4 * (y * w + x) + ch] = v + 0.0001f * static_cast<float>(ch + 3 * y);
            }
            ramp[4 * (y * w + x) + 3] = 1.0f;
        }
    }
    glBindTexture(GL_TEXTURE_2D, g.renderer->color_texture());
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, GL_FLOAT, ramp.data());
    glBindTexture(GL_TEXTURE_2D, 0);

    GLuint fbo = 0, target = 0;
    glGenTextures(1, &target);
    glBindTexture(GL_TEXTURE_2D, target);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glBindTexture(GL_TEXTURE_2D, 0);
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, target, 0);
    ASSERT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER),
              static_cast<GLenum>(GL_FRAMEBUFFER_COMPLETE));
    g.renderer->present(Encoding::Srgb, 0, 0, w, h);
    std::vector<unsigned char> shown(4 * w * h);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, shown.data());
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteFramebuffers(1, &fbo);
    glDeleteTextures(1, &target);

    int max_levels = 0;
    size_t equal = 0, total = 0;
    for (int i = 0; i < w * h; ++i) {
        for (int ch = 0; ch < 3; ++ch) {
            float v = std::clamp(ramp[4 * i + ch], 0.0f, 1.0f);
            int expected = image::unorm8_from_float(image::srgb_from_linear(v));
            int got = shown[4 * i + ch];
            max_levels = std::max(max_levels, std::abs(got - expected));
            equal += got == expected;
            ++total;
        }
    }
    EXPECT_LE(max_levels, 1);
    EXPECT_GE(static_cast<double>(equal) / static_cast<double>(total), 0.99)
        << equal << " of " << total << " equal";
}

}  // namespace
}  // namespace illum::test
