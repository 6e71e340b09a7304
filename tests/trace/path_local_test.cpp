// One light for the local model and the path tracer: the path tracer's direct lighting
// (max_depth 2, delta lights only, no ambient) of a Lambertian scene must equal the rasterizer's
// diffuse term, kd Ld f_att spot max(n.l, 0) per pixel (Phong shading), for point, spot and
// directional lights with OpenGL's attenuation (docs/path-tracing.md, "Lights").
#include "core/sanitizers.h"
#include "path_test_util.h"
#include "render/render.h"
#include "scene/normals.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <span>
#include <vector>

namespace illum::trace {
namespace {

/// A floor (kd 0.6, 0.5, 0.4) at 96 x 72, seen from above at an angle, filling the view; no
/// ambient anywhere, one light, nothing to cast a shadow (the rasterizer has none).
scene::Scene lit_scene(const scene::Light& light) {
    scene::Scene s;
    s.image.width = 96;
    s.image.height = 72;
    s.image.background = Color(0.0f);
    s.camera.eye = {0.0f, 4.0f, 5.0f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    s.camera.up = {0.0f, 1.0f, 0.0f};
    s.camera.fov = 45.0f;
    s.render.model = scene::IlluminationModel::Lambert;
    s.render.shading = scene::ShadingMode::Phong;
    s.render.global_ambient = Color(0.0f);
    s.render.max_depth = 2;  // the camera ray and one bounce: direct light only
    s.materials = {test::lambert_material("floor", Color(0.6f, 0.5f, 0.4f))};
    s.objects.push_back(
        test::quad_object("floor", {-4, 0, -4}, {-4, 0, 4}, {4, 0, 4}, {4, 0, -4}, 0));
    scene::compute_normals(s.objects[0].mesh, scene::NormalWeighting::Average);  // the rasterizer's
    scene::Light l = light;
    l.ambient = Color(0.0f);
    s.lights = {l};
    return s;
}

float max_channel(const Color& c) { return std::max({c.x, c.y, c.z}); }

struct Comparison {
    double mean_abs = 0.0;  ///< mean |path - raster| over the channels
    double mean = 0.0;      ///< mean of the rasterizer's image
    double within = 0.0;    ///< fraction of pixels within 0.004 + 2 % of each other
};

Comparison compare(const scene::Scene& s) {
    render::RenderOptions raster;
    raster.aa = 8;  // 64 samples a pixel, box-filtered: the pixel's mean, as the path tracer's
    const image::Image gl = render::render(s, render::Renderer::Raster, raster).image;
    render::RenderOptions path;
    path.spp = 64;
    path.seed = 1;
    const image::Image pt = render::render(s, render::Renderer::Path, path).image;
    Comparison c;
    size_t close = 0;
    for (size_t i = 0; i < gl.pixels.size(); ++i) {
        const Color d = glm::abs(pt.pixels[i] - gl.pixels[i]);
        c.mean_abs += (d.x + d.y + d.z) / 3.0;
        c.mean += (gl.pixels[i].x + gl.pixels[i].y + gl.pixels[i].z) / 3.0;
        const float tolerance = 0.004f + 0.02f * max_channel(gl.pixels[i]);
        close += max_channel(d) <= tolerance;
    }
    const double n = static_cast<double>(gl.pixels.size());
    c.mean_abs /= n;
    c.mean /= n;
    c.within = static_cast<double>(close) / n;
    return c;
}

void expect_equal_lighting(const scene::Scene& s, const char* what) {
    const Comparison c = compare(s);
    std::printf("%s: raster mean %.4f, mean |path - raster| %.5f, %.2f %% of pixels within\n", what,
                c.mean, c.mean_abs, 100.0 * c.within);
    EXPECT_GT(c.mean, 0.02) << what;  // lit
    EXPECT_LT(c.mean_abs, 0.01 * c.mean) << what;
    EXPECT_GT(c.within, 0.98) << what;  // all but a spot's cone edge
}
void expect_equal_lighting(const scene::Light& light, const char* what) {
    expect_equal_lighting(lit_scene(light), what);
}

TEST(PathLocal, PointLightWithAttenuation) {
    scene::Light l;
    l.position = {1.0f, 2.0f, 0.5f, 1.0f};
    l.diffuse = Color(1.5f, 1.2f, 1.0f);
    l.attenuation = {0.5f, 0.3f, 0.2f};
    expect_equal_lighting(l, "point, attenuation [0.5, 0.3, 0.2]");
    l.attenuation = {0.0f, 0.0f, 1.0f};  // the inverse-square law
    l.diffuse = Color(4.0f);
    expect_equal_lighting(l, "point, inverse square");
    l.attenuation = {1.0f, 0.0f, 0.0f};  // OpenGL's default: no fall-off
    l.diffuse = Color(0.8f);
    expect_equal_lighting(l, "point, no attenuation");
}

TEST(PathLocal, SpotLightWithAttenuation) {
    scene::Light l;
    l.position = {-1.0f, 3.0f, 1.0f, 1.0f};
    l.diffuse = Color(2.0f);
    l.attenuation = {1.0f, 0.4f, 0.0f};
    l.spot_direction = glm::normalize(Vec3(0.5f, -1.0f, -0.3f));
    l.spot_cutoff = 35.0f;
    l.spot_exponent = 6.0f;
    expect_equal_lighting(l, "spot, attenuation [1, 0.4, 0]");
    l.spot_inner_cutoff = 15.0f;  // glTF's smooth falloff
    expect_equal_lighting(l, "spot, glTF falloff 15 to 35 degrees");
}

TEST(PathLocal, DirectionalLight) {
    scene::Light l;
    l.position = {0.4f, 1.0f, 0.7f, 0.0f};
    l.diffuse = Color(0.9f, 0.8f, 0.6f);
    l.attenuation = {0.5f, 0.3f, 0.2f};  // OpenGL ignores it for w = 0, and so does the tracer
    expect_equal_lighting(l, "directional");
}

// glTF's metallic-roughness BRDF is one equation for all three renderers: the path tracer's
// direct light (its BSDF under a delta light) equals the rasterizer's local model (pi Ld f n.l),
// and Whitted's equals the rasterizer's per pixel; a rough dielectric and a smoother metal.
TEST(PathLocal, PbrMaterialUnderPointAndDirectionalLights) {
    struct Pbr {
        scene::PbrMaterial material;
        const char* what;
    };
    const Pbr cases[] = {
        {{Color(0.8f, 0.5f, 0.3f), 0.0f, 0.7f}, "pbr dielectric, roughness 0.7"},
        {{Color(0.9f, 0.7f, 0.4f), 1.0f, 0.35f}, "pbr metal, roughness 0.35"},
        {{Color(0.3f, 0.6f, 0.9f), 0.4f, 0.5f}, "pbr metallic 0.4, roughness 0.5"},
    };
    scene::Light point;
    point.position = {0.5f, 1.5f, 1.5f, 1.0f};
    point.diffuse = Color(3.0f);
    point.attenuation = {0.0f, 0.0f, 1.0f};
    scene::Light sun;
    sun.position = {0.2f, 1.0f, -0.9f, 0.0f};  // its mirror direction in view: a highlight
    sun.diffuse = Color(0.6f, 0.55f, 0.5f);
    const size_t n_cases = under_thread_sanitizer ? 1 : std::size(cases);
    for (const Pbr& c : std::span(cases, n_cases)) {
        for (const scene::Light& light :
             under_thread_sanitizer ? std::vector{point} : std::vector{point, sun}) {
            scene::Scene s = lit_scene(light);
            s.materials[0].pbr = c.material;
            s.render.local_viewer = true;  // v towards the eye, as the tracers' rays have it
            expect_equal_lighting(s, c.what);
            const image::Image raster = render::render(s, render::Renderer::Raster, {}).image;
            const image::Image whitted = render::render(s, render::Renderer::Whitted, {}).image;
            double worst = 0.0, peak = 0.0;
            for (size_t i = 0; i < raster.pixels.size(); ++i) {
                worst = std::max<double>(
                    worst, max_channel(glm::abs(whitted.pixels[i] - raster.pixels[i])));
                peak = std::max<double>(peak, max_channel(raster.pixels[i]));
            }
            EXPECT_LT(worst, 1e-4 * (1.0 + peak)) << c.what << ": Whitted against the rasterizer";
        }
    }
}

// OpenGL's back material with two-sided lighting: the floor turned over (its front faces
// down, the camera and the light above see its back), with back colours unlike the front's.
// The rasterizer lights it with -n and the back colours, the path tracer scatters with the
// back's BSDF, and the Whitted tracer (no occluder: no shadow) equals the rasterizer per pixel.
TEST(PathLocal, BackMaterialWithTwoSidedLighting) {
    scene::Light l;
    l.position = {1.0f, 2.0f, 0.5f, 1.0f};
    l.diffuse = Color(1.5f, 1.2f, 1.0f);
    l.attenuation = {0.0f, 0.0f, 1.0f};
    scene::Scene s = lit_scene(l);
    scene::Mesh& m = s.objects[0].mesh;
    m.indices = {0, 2, 1, 0, 3, 2};
    scene::compute_normals(m, scene::NormalWeighting::Average);
    s.materials[0].back =
        scene::FaceColors{Color(0.0f), Color(0.1f, 0.3f, 0.7f), Color(0.0f), Color(0.0f), 0.0f};
    s.render.two_sided = true;
    expect_equal_lighting(s, "back material, two-sided");
    // The back's colour, not the front's: blue over red.
    const image::Image back = render::render(s, render::Renderer::Raster, {}).image;
    const Color centre = back.at(back.width / 2, back.height / 2);
    EXPECT_GT(centre.z, 2.0f * centre.x);

    const image::Image whitted = render::render(s, render::Renderer::Whitted, {}).image;
    double worst = 0.0;
    for (size_t i = 0; i < back.pixels.size(); ++i) {
        worst = std::max<double>(worst, max_channel(glm::abs(whitted.pixels[i] - back.pixels[i])));
    }
    EXPECT_LT(worst, 1e-4) << "Whitted against the rasterizer, largest channel difference";

    // Two-sided lighting off: OpenGL never reads GL_BACK, nor does any renderer here. (The
    // rasterizer then lights the back with +n, away from the light: black.)
    s.render.two_sided = false;
    const image::Image front_only = render::render(s, render::Renderer::Path, {}).image;
    const Color c = front_only.at(front_only.width / 2, front_only.height / 2);
    EXPECT_GT(c.x, c.z) << "the front's colour (0.6, 0.5, 0.4)";
}

}  // namespace
}  // namespace illum::trace
