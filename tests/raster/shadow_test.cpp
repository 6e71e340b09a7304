// The rasterizer's shadow maps (render.shadows, raster/shadow_map.h) against the Whitted
// tracer's exact shadow rays: on the same scenes, for point, spot and directional lights and
// every shading mode, the lit / shadowed classification of each pixel agrees on at least 99 %
// of the pixels outside a 2-pixel band around the tracer's shadow edges (issue 14, item 5).
// Also the maps' own depths against the analytic distance, and the bias rule on a lit plane.
#include "core/sanitizers.h"
#include "io/image_io.h"
#include "io/scene_toml.h"
#include "raster/rasterizer.h"
#include "raster/shadow_map.h"
#include "trace/whitted.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace illum::raster {
namespace {

// Under the thread sanitizer (under_thread_sanitizer) one shading mode and the small maps: the
// threads are the same.

/// A floor, a sphere and a turned box under one light (`light`: the [[light]] table's keys),
/// with only global ambient besides: a shadowed pixel is ambient only.
std::string shadow_scene(const std::string& light, const std::string& render = "") {
    return R"([camera]
eye = [0.0, 4.0, 8.0]
target = [0.0, 0.5, 0.0]
up = [0.0, 1.0, 0.0]
fov = 45
[image]
width = 320
height = 240
[render]
global_ambient = 0.2
)" + render +
           R"(
[material.floor]
diffuse = 0.8
specular = 0.0
[material.red]
diffuse = [0.8, 0.2, 0.2]
specular = 0.5
shininess = 40
[material.blue]
diffuse = [0.2, 0.3, 0.9]
[[object]]
shape = "plane"
material = "floor"
scale = [6, 1, 6]
subdivide = 4
[[object]]
shape = "sphere"
radius = 0.8
stacks = 32
slices = 64
translate = [-1.2, 0.8, 0.0]
material = "red"
[[object]]
shape = "cube"
translate = [1.3, 0.5, 0.5]
rotate = [0, 30, 0]
material = "blue"
[[light]]
ambient = 0
)" + light;
}

scene::Scene parse(const std::string& text) { return io::parse_scene(text, "shadow.toml", "."); }

/// Per pixel: 1 lit, 0 shadowed, -1 where the light adds (almost) nothing to the pixel, so
/// that no shadow can be told.
std::vector<int> classify(const image::Image& img, const image::Image& full,
                          const image::Image& ambient) {
    std::vector<int> out(img.pixels.size(), -1);
    for (size_t i = 0; i < img.pixels.size(); ++i) {
        Color lit = full.pixels[i] - ambient.pixels[i];
        float contrast = lit.x + lit.y + lit.z;
        if (contrast < 0.05f) continue;
        Color d = img.pixels[i] - ambient.pixels[i];
        out[i] = (d.x + d.y + d.z) > 0.5f * contrast ? 1 : 0;
    }
    return out;
}

struct Agreement {
    size_t compared = 0, agreeing = 0, shadowed = 0;
    double fraction() const { return compared ? double(agreeing) / double(compared) : 0.0; }
};

/// The classifications' agreement outside a `band`-pixel band around `reference`'s edges
/// (pixels whose neighbourhood holds another class).
Agreement agreement(const std::vector<int>& test, const std::vector<int>& reference, int width,
                    int height, int band) {
    Agreement a;
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            size_t i = static_cast<size_t>(y) * width + x;
            // Only where the light adds to the pixel in both: elsewhere there is no shadow to
            // tell (a flat face outside a spot's cone, say).
            if (reference[i] < 0 || test[i] < 0) continue;
            bool near_edge = false;
            for (int dy = -band; dy <= band && !near_edge; ++dy) {
                for (int dx = -band; dx <= band; ++dx) {
                    int u = x + dx, v = y + dy;
                    if (u < 0 || v < 0 || u >= width || v >= height) continue;
                    if (reference[static_cast<size_t>(v) * width + u] != reference[i]) {
                        near_edge = true;
                        break;
                    }
                }
            }
            if (near_edge) continue;
            ++a.compared;
            a.shadowed += reference[i] == 0;
            a.agreeing += test[i] == reference[i];
        }
    }
    return a;
}

Agreement raster_against_whitted(const std::string& name, const std::string& light,
                                 const std::string& shading) {
    const std::string mode = "shading = \"" + shading + "\"\n";
    scene::Scene shadowed = parse(shadow_scene(light, mode + "shadows = true\n"));
    scene::Scene full = parse(shadow_scene(light, mode));
    scene::Scene ambient = full;
    ambient.lights[0].diffuse = ambient.lights[0].specular = Color(0.0f);
    image::Image raster_full = render(full), raster_ambient = render(ambient);
    image::Image raster = render(shadowed);
    image::Image whitted = trace::render_whitted(full);
    // The tracer's own unshadowed shading is the rasterizer's Phong shading (whitted_test).
    scene::Scene phong_full = full, phong_ambient = ambient;
    phong_full.render.shading = phong_ambient.render.shading = scene::ShadingMode::Phong;
    std::vector<int> reference = classify(whitted, render(phong_full), render(phong_ambient));
    std::vector<int> test = classify(raster, raster_full, raster_ambient);
    if (const char* dir = std::getenv("ILLUM_SHADOW_DUMP")) {
        std::string base = std::string(dir) + "/" + name + "-" + shading;
        io::write_image(raster, base + "-raster.png", Encoding::Raw);
        io::write_image(whitted, base + "-whitted.png", Encoding::Raw);
    }
    return agreement(test, reference, full.image.width, full.image.height, 2);
}

struct Case {
    const char* name;
    const char* light;
};

// Lights behind the objects, so that their shadows fall towards the camera (and the box's on
// the sphere for the point light).
const Case cases[] = {
    {"point", "position = [2.5, 2.5, -2.5, 1.0]\ndiffuse = 0.9\nspecular = 0.9\n"},
    {"directional", "position = [0.5, 1.0, -1.0, 0.0]\ndiffuse = 0.9\nspecular = 0.9\n"},
    {"spot",
     "position = [-1.0, 4.0, -3.0, 1.0]\nspot_direction = [0.2, -1.0, 0.9]\n"
     "spot_cutoff = 40\ndiffuse = 1.0\nspecular = 1.0\n"},
    {"wide-spot",
     "position = [0.0, 2.5, -2.0, 1.0]\nspot_direction = [0.0, -1.0, 0.3]\n"
     "spot_cutoff = 80\ndiffuse = 1.0\nspecular = 1.0\n"},
};

TEST(ShadowMap, AgreesWithWhittedShadowRays) {
    for (const Case& c : cases) {
        for (const char* shading : {"phong", "gouraud", "flat"}) {
            if (under_thread_sanitizer && std::string(shading) != "gouraud") continue;
            Agreement a = raster_against_whitted(c.name, c.light, shading);
            std::printf("%-12s %-8s agree %.4f of %zu pixels (%zu shadowed)\n", c.name, shading,
                        a.fraction(), a.compared, a.shadowed);
            EXPECT_GT(a.compared, 30000u) << c.name << " " << shading;
            EXPECT_GT(a.shadowed, 3000u) << c.name << " " << shading;
            EXPECT_GE(a.fraction(), 0.99) << c.name << " " << shading;
        }
    }
}

/// A scene with only `objects` (TOML [[object]] tables) and one light.
scene::Scene bare_scene(const std::string& objects, const std::string& light,
                        const std::string& render = "shadows = true\n") {
    return parse(R"([camera]
eye = [0.0, 3.0, 6.0]
target = [0.0, 0.0, 0.0]
fov = 50
[image]
width = 160
height = 120
[render]
global_ambient = 0.1
)" + render + R"(
[material.grey]
diffuse = 0.8
specular = 0.5
shininess = 20
[material.glass]
diffuse = 0.0
specular = 0.0
transmission = 1.0
ior = 1.5
)" + objects + "[[light]]\n" +
                 light);
}

const char* const floor_object = R"([[object]]
shape = "plane"
material = "grey"
scale = [4, 1, 4]
)";

TEST(ShadowMap, StoresTheDepthAlongEachViewsAxis) {
    // A floor 2 below a point light: the cube's -y face sees it at depth 2 in every texel it
    // covers, and the other faces (looking sideways from the light) see it beyond.
    scene::Scene s = bare_scene(floor_object, "position = [0.5, 2.0, -0.5, 1.0]\n");
    auto lights = shading::prepare_lights(s.lights);
    ShadowMaps maps = ShadowMaps::plan(s, lights);
    maps.draw(s);
    ASSERT_EQ(maps.views().size(), 6u);
    auto down = maps.depths(3);  // -y
    size_t covered = 0;
    for (float d : down) {
        if (!std::isfinite(d)) continue;
        ++covered;
        ASSERT_NEAR(d, 2.0f, 2e-5f);
    }
    // The floor (8 x 8 at distance 2) covers the whole face: |x|, |z| <= 2 from the light.
    EXPECT_EQ(covered, down.size());
    // The +y face looks away from the floor: nothing.
    for (float d : maps.depths(2)) ASSERT_FALSE(std::isfinite(d));

    // A directional light straight down: the depth along -y of the floor is one constant, and
    // a box on it is nearer by its height.
    scene::Scene d = bare_scene(std::string(floor_object) + R"([[object]]
shape = "cube"
scale = 0.5
translate = [0.0, 0.5, 0.0]
material = "grey"
)",
                                "position = [0.0, 1.0, 0.0, 0.0]\n");
    lights = shading::prepare_lights(d.lights);
    maps = ShadowMaps::plan(d, lights);
    maps.draw(d);
    ASSERT_EQ(maps.views().size(), 1u);
    const ShadowView& view = maps.views()[0];
    float floor_depth = (view.map_from_world * Vec4(3.0f, 0.0f, 3.0f, 1.0f)).z;
    float top_depth = (view.map_from_world * Vec4(0.0f, 1.0f, 0.0f, 1.0f)).z;
    EXPECT_NEAR(floor_depth - top_depth, 1.0f, 1e-5f);
    size_t floor_texels = 0, top_texels = 0;
    for (float x : maps.depths(0)) {
        if (!std::isfinite(x)) continue;
        if (std::abs(x - floor_depth) < 1e-4f)
            ++floor_texels;
        else if (std::abs(x - top_depth) < 1e-4f)
            ++top_texels;
        else
            ADD_FAILURE() << "depth " << x;
    }
    // The box's top is 1 x 1 of the floor's 8 x 8.
    ASSERT_GT(floor_texels, 0u);
    EXPECT_NEAR(double(top_texels) / double(floor_texels + top_texels), 1.0 / 64.0, 0.002);
}

/// The render with shadows against the one without, for filters 0, 1, 4 and map sizes
/// `sizes`: no pixel may differ by more than `max_difference` in any channel (the bias rule
/// leaves lit surfaces lit: no acne), whatever the filter and the light's angle.
void expect_no_acne(const std::string& objects, const std::string& light, float max_difference,
                    std::initializer_list<int> sizes) {
    for (int filter : {0, 1, 4}) {
        for (int size : sizes) {
            if (under_thread_sanitizer && (filter == 1 || size > 256)) continue;
            std::string settings = "shadows = true\nshadow_filter = " + std::to_string(filter) +
                                   "\nshadow_map_size = " + std::to_string(size) + "\n";
            image::Image a = render(bare_scene(objects, light, settings));
            image::Image b = render(bare_scene(objects, light, ""));
            float worst = 0.0f;
            for (size_t i = 0; i < a.pixels.size(); ++i) {
                Color d = glm::abs(a.pixels[i] - b.pixels[i]);
                worst = std::max({worst, d.x, d.y, d.z});
            }
            EXPECT_LE(worst, max_difference)
                << "filter " << filter << ", size " << size << ", light " << light;
        }
    }
}

TEST(ShadowMap, BiasRuleKeepsLitSurfacesLit) {
    // A floor alone casts on nothing: no pixel may darken, the light at any angle down to
    // 10 degrees above the horizon, and the map as coarse as it may be.
    for (const char* light :
         {"position = [0.0, 1.0, 0.0, 0.0]\n", "position = [1.0, 0.18, 0.3, 0.0]\n",
          "position = [3.0, 0.55, 0.0, 1.0]\n", "position = [0.3, 3.0, 0.2, 1.0]\n",
          "position = [0.0, 4.0, 0.0, 1.0]\nspot_direction = [0.3, -1.0, 0.0]\n"
          "spot_cutoff = 30\n"}) {
        // (1e-6: the shadowed sum adds the terms in another order.)
        expect_no_acne(floor_object, light, 1e-6f, {64, 2048});
    }
    // A smooth sphere shadows only its own night side, where the light adds nothing anyway;
    // the filter's penumbra reaches just past the terminator, where n.l (and so the light's
    // term, at most 1.2 on this sphere) is small.
    const std::string sphere = R"([[object]]
shape = "sphere"
stacks = 64
slices = 128
material = "grey"
)";
    expect_no_acne(sphere, "position = [1.0, 1.0, 0.5, 0.0]\n", 0.05f, {2048});
    expect_no_acne(sphere, "position = [3.0, 2.0, 3.0, 1.0]\n", 0.05f, {2048});
}

TEST(ShadowMap, TransmissiveSurfacesCastNone) {
    // As the Whitted tracer's shadow rays pass through glass.
    std::string objects = std::string(floor_object) + R"([[object]]
shape = "sphere"
translate = [0.0, 1.2, 0.0]
material = "glass"
)";
    const std::string light = "position = [0.0, 4.0, 0.0, 1.0]\n";
    image::Image with = render(bare_scene(objects, light));
    image::Image without = render(bare_scene(objects, light, ""));
    EXPECT_EQ(with.pixels, without.pixels);
}

TEST(ShadowMap, RefusesMapsBeyondTheMemoryLimit) {
    std::string lights;
    for (int i = 0; i < 8; ++i) lights += "[[light]]\nposition = [0, 3, 0, 1]\n";
    scene::Scene s = bare_scene(floor_object, "position = [0, 3, 0, 1]\n" + lights,
                                "shadows = true\nshadow_map_size = 8192\n");
    try {
        render(s);
        FAIL() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("render.shadow_map_size"), std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace illum::raster
