// Textures in the rasterizer: texel lookup against hand-computed positions, GL_MODULATE's
// identity (a white texture changes nothing), the texture-coordinate derivatives against
// finite differences of ray-cast coordinates, thread-count independence, and `explain`.
#include "raster/explain.h"
#include "raster/rasterizer.h"
#include "raster_test_util.h"
#include "scene/primitives.h"
#include "scene/texture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace illum::raster {
namespace {

using namespace illum::test;

/// A width x height texture whose texel (i, j) has the colour ((i + 1) / 8, (j + 1) / 8, 0.5).
scene::Texture index_texture(int width, int height) {
    std::vector<Color> texels;
    for (int j = 0; j < height; ++j) {
        for (int i = 0; i < width; ++i) {
            texels.emplace_back(static_cast<float>(i + 1) / 8.0f, static_cast<float>(j + 1) / 8.0f,
                                0.5f);
        }
    }
    return scene::Texture::from_texels("index", width, height, std::move(texels));
}

/// make_plane() turned to face the camera (+z): s along +x, t along +y, scaled to
/// half_size, textured with `texture` through an emission-only material, so that every pixel
/// is emission * texel.
scene::Scene textured_square(scene::Texture texture, float half_size,
                             scene::TextureSampler sampler) {
    scene::Scene s = unlit_scene(64, 64);
    pixel_exact_ortho_camera(s);
    s.textures.push_back(std::move(texture));
    scene::Material m;
    m.name = "textured";
    m.ambient = m.diffuse = m.specular = Color(0.0f);
    m.emission = Color(1.0f);
    m.texture.file = "index";
    m.texture.index = 0;
    m.texture.sampler = sampler;
    s.materials.push_back(m);
    scene::Object o;
    o.name = "square";
    o.mesh = scene::make_plane();
    o.rotate = Vec3(90.0f, 0.0f, 0.0f);  // +y normal to +z; -z (t = 1) to +y
    o.scale = Vec3(half_size);
    o.material = 1;
    s.objects.push_back(std::move(o));
    return s;
}

TEST(Texture, NearestTexelPerPixelMatchesTheHandComputedMapping) {
    scene::TextureSampler nearest;
    nearest.min_filter = nearest.mag_filter = scene::TextureFilter::Nearest;
    // 32 x 32 world units over a 4 x 4 texture: each texel covers 16 x 16 pixels; the square
    // covers pixels [16, 48) in both directions (world x = pixel x + 0.5 - 32).
    scene::Scene s = textured_square(index_texture(4, 4), 16.0f, nearest);
    image::Image img = render(s);
    for (int y = 0; y < 64; ++y) {
        for (int x = 0; x < 64; ++x) {
            double wx = x + 0.5 - 32.0, wy = 32.0 - (y + 0.5);
            Color expected(0.0f);
            if (std::abs(wx) < 16.0 && std::abs(wy) < 16.0) {
                int i = static_cast<int>((wx + 16.0) / 8.0),
                    j = static_cast<int>((wy + 16.0) / 8.0);
                expected =
                    Color(static_cast<float>(i + 1) / 8.0f, static_cast<float>(j + 1) / 8.0f, 0.5f);
            }
            ASSERT_EQ(img.at(x, y), expected) << "pixel " << x << "," << y;
        }
    }
}

// glTF's emission is not the base colour's: a pbr material's texture modulates its tinted
// terms only, so the emission-only square is the emission on every pixel it covers, in every
// shading mode; the lecture's material (above) gets emission * texel (GL_MODULATE).
TEST(Texture, APbrMaterialsEmissionIsNotModulated) {
    for (auto mode :
         {scene::ShadingMode::Flat, scene::ShadingMode::Gouraud, scene::ShadingMode::Phong}) {
        scene::Scene s = textured_square(index_texture(4, 4), 16.0f, {});
        s.render.shading = mode;
        s.materials[1].pbr = scene::PbrMaterial{Color(1.0f), 0.0f, 0.5f};
        s.materials[1].ambient = Color(0.0f);
        s.materials[1].emission = Color(0.25f, 0.5f, 0.75f);
        image::Image img = render(s);
        for (auto [x, y] : {std::pair{32, 32}, std::pair{20, 44}}) {
            for (int c = 0; c < 3; ++c) {  // Gouraud interpolates: to a few ulps
                EXPECT_NEAR(img.at(x, y)[c], s.materials[1].emission[c], 1e-6f)
                    << scene::to_string(mode) << " pixel " << x << "," << y;
            }
        }
    }
}

TEST(Texture, WhiteTextureLeavesEveryShadingModelUnchanged) {
    // GL_MODULATE by 1 is the identity; Gouraud then interpolates primary and secondary apart,
    // which for the unclamped phong model is the same sum.
    for (auto mode :
         {scene::ShadingMode::Flat, scene::ShadingMode::Gouraud, scene::ShadingMode::Phong}) {
        scene::Scene s;
        s.image.width = 96;
        s.image.height = 72;
        s.render.shading = mode;
        s.render.model = scene::IlluminationModel::Phong;
        scene::Light l;
        l.position = Vec4(2, 3, 4, 1);
        l.specular = Color(1.0f);
        s.lights = {l};
        scene::Material m;
        m.specular = Color(0.7f);
        m.shininess = 20.0f;
        s.materials = {m};
        scene::Object o;
        o.mesh = scene::make_sphere(1.0f, 12, 24);
        s.objects = {o};
        s.camera.eye = Vec3(0, 0, 4);
        image::Image plain = render(s);
        s.textures.push_back(
            scene::Texture::from_texels("white", 2, 2, std::vector<Color>(4, Color(1.0f))));
        s.materials[0].texture.file = "white";
        s.materials[0].texture.index = 0;
        image::Image textured = render(s);
        for (size_t i = 0; i < plain.pixels.size(); ++i) {
            for (int c = 0; c < 3; ++c) {
                ASSERT_NEAR(textured.pixels[i][c], plain.pixels[i][c], 1e-5f)
                    << scene::to_string(mode) << " pixel " << i;
            }
        }
    }
}

TEST(Texture, DerivativesMatchFiniteDifferencesOfRayCastCoordinates) {
    // A floor seen at a grazing angle: uv changes fastest far away. At pixels along the image,
    // d uv / dx from the probe against central differences of uv ray-cast (in double) at the
    // neighbouring pixel centres.
    scene::Scene s;
    s.image.width = 160;
    s.image.height = 120;
    s.camera.eye = Vec3(0.3f, 1.0f, 3.0f);
    s.camera.target = Vec3(0.0f, 0.0f, -4.0f);
    s.camera.fov = 50.0f;
    s.textures.push_back(index_texture(8, 8));
    scene::Material m;
    m.texture.file = "index";
    m.texture.index = 0;
    s.materials = {m};
    scene::Object o;
    o.mesh = scene::make_plane();
    o.scale = Vec3(10.0f);
    s.objects = {o};
    auto uv_at = [&](double x,
                     double y) {  // ray-cast onto y = 0: uv = ((X + 10) / 20, (10 - Z) / 20)
        Ray r = pixel_ray(s, x, y);
        double t = -r.origin.y / r.direction.y;
        DVec3 p = r.origin + t * r.direction;
        return glm::dvec2((p.x + 10.0) / 20.0, (10.0 - p.z) / 20.0);
    };
    Rasterizer rasterizer;
    int checked = 0;
    for (int y = 70; y < 120; y += 7) {
        for (int x = 5; x < 160; x += 17) {
            std::optional<PixelProbe> p = rasterizer.probe(s, x, y);
            ASSERT_TRUE(p && p->textured) << x << "," << y;
            glm::dvec2 uv = uv_at(x + 0.5, y + 0.5);
            glm::dvec2 dx = (uv_at(x + 1.5, y + 0.5) - uv_at(x - 0.5, y + 0.5)) / 2.0;
            glm::dvec2 dy = (uv_at(x + 0.5, y + 1.5) - uv_at(x + 0.5, y - 0.5)) / 2.0;
            EXPECT_NEAR(p->uv.x, uv.x, 1e-4) << x << "," << y;
            EXPECT_NEAR(p->uv.y, uv.y, 1e-4) << x << "," << y;
            // Central differences are exact to second order; 2 % covers that and float.
            for (int k = 0; k < 2; ++k) {
                EXPECT_NEAR(std::abs(p->duv_dx[k]), std::abs(dx[k]), 0.02 * glm::length(dx) + 1e-7)
                    << x << "," << y;
                EXPECT_NEAR(std::abs(p->duv_dy[k]), std::abs(dy[k]), 0.02 * glm::length(dy) + 1e-7)
                    << x << "," << y;
            }
            ++checked;
        }
    }
    EXPECT_GT(checked, 50);
}

TEST(Texture, SameImageWithOneAndTwoThreads) {
    scene::TextureSampler trilinear;
    scene::Scene s = textured_square(index_texture(16, 8), 20.0f, trilinear);
    s.objects[0].rotate = Vec3(60.0f, 20.0f, 0.0f);  // minified along one axis
    Rasterizer r;
    image::Image one = r.render(s, {1, 1});
    image::Image two = r.render(s, {2, 1});
    EXPECT_EQ(one.pixels, two.pixels);
}

TEST(Texture, ExplainGivesTheTexelAndTheRenderedColour) {
    for (auto mode :
         {scene::ShadingMode::Flat, scene::ShadingMode::Gouraud, scene::ShadingMode::Phong}) {
        scene::TextureSampler linear;
        scene::Scene s = textured_square(index_texture(4, 4), 16.0f, linear);
        s.render.shading = mode;
        s.render.model = scene::IlluminationModel::OpenGL;
        s.materials[1].diffuse = Color(0.8f);
        s.materials[1].specular = Color(0.5f);
        s.materials[1].shininess = 10.0f;
        scene::Light l;
        l.position = Vec4(0, 0, 1, 0);
        s.lights = {l};
        Rasterizer r;
        image::Image img = r.render(s);
        ExplainResult e = explain_pixel(r, s, 30, 20);
        ASSERT_TRUE(e.hit);
        ASSERT_TRUE(e.textured);
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(e.color[k], img.at(30, 20)[k], 1e-6f) << scene::to_string(mode);
            EXPECT_NEAR(e.color[k],
                        std::min(1.0f, e.split.primary[k] * e.texel[k] + e.split.secondary[k]),
                        1e-6f);
        }
    }
}

}  // namespace
}  // namespace illum::raster
