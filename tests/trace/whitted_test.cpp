// The Whitted ray tracer and the optics it uses. Expected values are hand calculations and
// closed forms (Snell's law, Fresnel's equations, the lateral shift through a slab).
#include "trace/whitted.h"

#include "image/metrics.h"
#include "io/scene_toml.h"
#include "report/whitted_report.h"
#include "scene/primitives.h"
#include "shading/optics.h"

#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <csignal>

namespace illum::trace {
namespace {

// ---- optics -------------------------------------------------------------------------------

TEST(Optics, FresnelHandValues) {
    // Normal incidence: ((n - 1) / (n + 1))^2 = (0.5 / 2.5)^2 = 0.04.
    EXPECT_NEAR(shading::fresnel_dielectric(1.0f, 1.5f), 0.04f, 1e-6f);
    // Leaving the glass at normal incidence: the same.
    EXPECT_NEAR(shading::fresnel_dielectric(1.0f, 1.0f / 1.5f), 0.04f, 1e-6f);
    // Grazing: everything is reflected.
    EXPECT_NEAR(shading::fresnel_dielectric(0.0f, 1.5f), 1.0f, 1e-6f);
    // 45 degrees into glass, by hand: cos_t = sqrt(1 - 0.5 / 2.25) = 0.881917;
    // rs = ((0.707107 - 1.5 * 0.881917) / (0.707107 + 1.322876))^2 = 0.092013,
    // rp = ((1.5 * 0.707107 - 0.881917) / (1.060660 + 0.881917))^2 = 0.008466, F = 0.050240.
    shading::FresnelTerms f = shading::fresnel_dielectric_terms(std::sqrt(0.5f), 1.5f);
    EXPECT_NEAR(f.rs, 0.092013f, 2e-6f);
    EXPECT_NEAR(f.rp, 0.008466f, 2e-6f);
    EXPECT_NEAR(f.unpolarised(), 0.050240f, 2e-6f);
    // Brewster's angle tan(theta_B) = n: the p polarisation is not reflected at all.
    float cos_b = std::cos(std::atan(1.5f));
    EXPECT_NEAR(shading::fresnel_dielectric_terms(cos_b, 1.5f).rp, 0.0f, 1e-7f);
}

TEST(Optics, FresnelMatchesTheCookTorranceClosedForm) {
    // whitted.json's formula: F = 1/2 (g - c)^2 / (g + c)^2 (1 + (c (g + c) - 1)^2 /
    // (c (g - c) + 1)^2), g = sqrt(eta^2 + c^2 - 1).
    for (float eta : {1.5f, 1.0f / 1.5f, 2.4f}) {
        for (float c = 0.05f; c <= 1.0f; c += 0.05f) {
            double g2 = double(eta) * eta + double(c) * c - 1.0;
            double expected = 1.0;
            if (g2 > 0) {
                double g = std::sqrt(g2);
                double a = (g - c) / (g + c), b = (c * (g + c) - 1) / (c * (g - c) + 1);
                expected = 0.5 * a * a * (1 + b * b);
            }
            EXPECT_NEAR(shading::fresnel_dielectric(c, eta), expected, 2e-6)
                << "eta " << eta << " cos " << c;
        }
    }
}

TEST(Optics, SnellsLaw) {
    const Vec3 n(0, 1, 0);
    for (float eta : {1.5f, 1.0f / 1.5f, 1.33f}) {
        for (float deg : {0.0f, 10.0f, 30.0f, 40.0f, 60.0f, 80.0f}) {
            float th = radians(deg);
            Vec3 d(std::sin(th), -std::cos(th), 0);  // arriving from above at angle th
            std::optional<Vec3> t = shading::refract(d, n, eta);
            float sin_t = std::sin(th) / eta;  // n1 sin(th1) = n2 sin(th2)
            if (sin_t >= 1.0f) {
                EXPECT_FALSE(t) << eta << " " << deg;
                continue;
            }
            ASSERT_TRUE(t) << eta << " " << deg;
            EXPECT_NEAR(glm::length(*t), 1.0f, 1e-6f);
            EXPECT_NEAR(t->x, sin_t, 1e-6f);  // in the plane of incidence, on the far side
            EXPECT_NEAR(t->y, -std::sqrt(1.0f - sin_t * sin_t), 1e-6f);
            EXPECT_EQ(t->z, 0.0f);
        }
    }
}

TEST(Optics, TotalInternalReflectionBeyondTheCriticalAngle) {
    // Glass to air: critical angle asin(1 / 1.5) = 41.81 degrees.
    float critical = std::asin(1.0f / 1.5f);
    for (float th : {critical + 0.01f, radians(50.0f), radians(80.0f)}) {
        Vec3 d(std::sin(th), -std::cos(th), 0);
        EXPECT_FALSE(shading::refract(d, Vec3(0, 1, 0), 1.0f / 1.5f));
        shading::FresnelTerms f = shading::fresnel_dielectric_terms(std::cos(th), 1.0f / 1.5f);
        EXPECT_TRUE(f.total_internal_reflection);
        EXPECT_EQ(f.unpolarised(), 1.0f);
    }
    float th = critical - 0.01f;
    EXPECT_TRUE(shading::refract(Vec3(std::sin(th), -std::cos(th), 0), Vec3(0, 1, 0), 1 / 1.5f));
    EXPECT_LT(shading::fresnel_dielectric(std::cos(th), 1.0f / 1.5f), 1.0f);
}

// ---- the renderer -------------------------------------------------------------------------

scene::Scene empty_scene(int w = 1, int h = 1) {
    scene::Scene s;
    s.materials.resize(1);
    s.image.width = w;
    s.image.height = h;
    s.render.global_ambient = Color(0.0f);
    return s;
}

scene::Object object(scene::ShapeKind shape, uint32_t material, Vec3 translate = Vec3(0.0f),
                     Vec3 scale = Vec3(1.0f), Vec3 rotate = Vec3(0.0f)) {
    scene::Object o;
    o.shape = shape;
    o.mesh = shape == scene::ShapeKind::Plane  ? scene::make_plane()
             : shape == scene::ShapeKind::Cube ? scene::make_cube()
                                               : scene::make_sphere(1.0f, 8, 16);
    o.translate = translate;
    o.scale = scale;
    o.rotate = rotate;
    o.material = material;
    return o;
}

uint32_t add_material(scene::Scene& s, scene::Material m) {
    s.materials.push_back(m);
    return static_cast<uint32_t>(s.materials.size() - 1);
}

scene::Material black() {
    scene::Material m;
    m.ambient = m.diffuse = m.specular = Color(0.0f);
    return m;
}

void expect_color_near(const Color& a, const Color& b, float tol = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

/// A mirror facing the camera (z = 0, normal +z) under an orthographic camera at z = 5.
scene::Scene mirror_scene() {
    scene::Scene s = empty_scene(3, 3);
    s.camera.projection = scene::Projection::Orthographic;
    s.camera.eye = {0, 0, 5};
    s.camera.target = {0, 0, 0};
    s.camera.ortho_height = 1.0f;
    s.image.background = Color(0.1f, 0.3f, 0.7f);
    scene::Material mirror = black();
    mirror.reflectivity = Color(0.9f);
    s.objects.push_back(object(scene::ShapeKind::Plane, add_material(s, mirror), {0, 0, 0},
                               Vec3(3.0f), {90, 0, 0}));
    return s;
}

TEST(Whitted, MirrorReflectsTheBackground) {
    image::Image img = render_whitted(mirror_scene(), {1, 1});
    expect_color_near(img.at(1, 1), 0.9f * Color(0.1f, 0.3f, 0.7f));
}

TEST(Whitted, MirrorReflectsAnEmissiveWall) {
    scene::Scene s = mirror_scene();
    scene::Material wall = black();
    wall.emission = Color(0.2f, 0.4f, 0.6f);
    // Behind the camera, facing it (-z): primary rays (towards -z) never see it.
    s.objects.push_back(object(scene::ShapeKind::Plane, add_material(s, wall), {0, 0, 10},
                               Vec3(5.0f), {-90, 0, 0}));
    image::Image img = render_whitted(s, {1, 1});
    for (int y = 0; y < 3; ++y) {
        for (int x = 0; x < 3; ++x) expect_color_near(img.at(x, y), 0.9f * wall.emission);
    }
}

TEST(Whitted, MaxDepthCountsRaySegments) {
    scene::Scene s = mirror_scene();
    s.render.max_depth = 1;  // the camera ray only: the reflected ray returns black
    expect_color_near(render_whitted(s, {1, 1}).at(1, 1), Color(0.0f));
    s.render.max_depth = 2;
    expect_color_near(render_whitted(s, {1, 1}).at(1, 1), 0.9f * s.image.background);
    // Two parallel mirrors (z = 0 and a second one behind the camera, facing it): the ray
    // bounces until the depth runs out; each segment but the last is a mirror, 0.9 each.
    scene::Material mirror = black();
    mirror.reflectivity = Color(0.9f);
    s.objects.push_back(object(scene::ShapeKind::Plane, add_material(s, mirror), {0, 0, 10},
                               Vec3(5.0f), {-90, 0, 0}));
    for (int depth : {1, 2, 5}) {
        s.render.max_depth = depth;
        expect_color_near(render_whitted(s, {1, 1}).at(1, 1), Color(0.0f));
    }
}

/// A floor (y = 0) seen from straight above by an orthographic camera, lit by a point light
/// low on the +x side; optionally a box on the way to the light, out of the camera's view.
scene::Scene shadow_scene(bool blocker, Color blocker_transmission = Color(0.0f)) {
    scene::Scene s = empty_scene(1, 1);
    s.camera.projection = scene::Projection::Orthographic;
    s.camera.eye = {0, 5, 0};
    s.camera.target = {0, 0, 0};
    s.camera.up = {0, 0, -1};
    s.camera.ortho_height = 0.1f;
    s.render.global_ambient = Color(0.2f);
    scene::Light light;
    light.position = {10, 1, 0, 1};
    light.ambient = Color(0.1f);
    light.diffuse = Color(1.0f);
    light.specular = Color(1.0f);
    s.lights.push_back(light);
    scene::Material floor;
    floor.ambient = Color(0.5f, 0.25f, 1.0f);
    floor.diffuse = Color(0.8f);
    floor.specular = Color(0.0f);
    floor.emission = Color(0.01f, 0.02f, 0.03f);
    s.objects.push_back(
        object(scene::ShapeKind::Plane, add_material(s, floor), {0, 0, 0}, Vec3(20.0f)));
    if (blocker) {
        scene::Material box = black();
        box.transmission = blocker_transmission;
        box.ior = 1.5f;
        s.objects.push_back(object(scene::ShapeKind::Cube, add_material(s, box), {5, 1, 0},
                                   Vec3(0.2f, 1.0f, 0.2f)));
    }
    return s;
}

TEST(Whitted, ShadowedPointGetsAmbientAndEmissionOnly) {
    // emission + global ambient ka + La ka; the diffuse term kd Ld n.l would add
    // 0.8 / sqrt(101) (l = (10, 1, 0) / sqrt(101)).
    Color ka(0.5f, 0.25f, 1.0f);
    Color ambient_only = Color(0.01f, 0.02f, 0.03f) + 0.2f * ka + 0.1f * ka;
    expect_color_near(render_whitted(shadow_scene(true), {1, 1}).at(0, 0), ambient_only);
    Color lit = ambient_only + Color(0.8f / std::sqrt(101.0f));
    expect_color_near(render_whitted(shadow_scene(false), {1, 1}).at(0, 0), lit);
    // A transmissive (glass) box does not block the shadow ray.
    expect_color_near(render_whitted(shadow_scene(true, Color(1.0f)), {1, 1}).at(0, 0), lit);
    // explain says why.
    WhittedExplanation e = explain_whitted(shadow_scene(true), 0, 0);
    ASSERT_FALSE(e.nodes.empty());
    ASSERT_EQ(e.nodes[0].lights.size(), 1u);
    EXPECT_TRUE(e.nodes[0].lights[0].shadow_ray);
    EXPECT_FALSE(e.nodes[0].lights[0].visible);
    expect_color_near(e.color, ambient_only);
}

/// A glass slab of the given thickness whose top face is y = 0, and a 1x1 camera whose
/// only ray arrives at the origin at angle theta.
scene::Scene slab_scene(float theta, float thickness) {
    scene::Scene s = empty_scene(1, 1);
    scene::Material glass = black();
    glass.transmission = Color(1.0f);
    glass.ior = 1.5f;
    s.objects.push_back(object(scene::ShapeKind::Cube, add_material(s, glass),
                               {0, -thickness / 2, 0}, Vec3(50.0f, thickness / 2, 50.0f)));
    Vec3 d(std::sin(theta), -std::cos(theta), 0.0f);
    s.camera.eye = -5.0f * d;
    s.camera.target = {0, 0, 0};
    s.camera.up = {0, 0, -1};
    s.camera.near = 0.01f;
    return s;
}

TEST(Whitted, RefractionThroughASlabFollowsSnellAndShiftsTheRay) {
    const float thickness = 0.5f;
    for (float deg : {15.0f, 30.0f, 45.0f, 60.0f}) {
        float th = radians(deg);
        WhittedExplanation e = explain_whitted(slab_scene(th, thickness), 0, 0);
        ASSERT_GE(e.nodes.size(), 3u);
        const WhittedNode& top = e.nodes[0];
        ASSERT_TRUE(top.hit);
        EXPECT_NEAR(top.eta, 1.5f, 1e-6f);
        EXPECT_NEAR(top.cos_i, std::cos(th), 1e-5f);
        EXPECT_NEAR(top.fresnel, shading::fresnel_dielectric(std::cos(th), 1.5f), 1e-6f);
        ASSERT_GE(top.refracted_child, 0);
        const WhittedNode& inside = e.nodes[static_cast<size_t>(top.refracted_child)];
        float sin_t = std::sin(th) / 1.5f;  // Snell
        EXPECT_NEAR(inside.ray.direction.x, sin_t, 1e-5f);
        ASSERT_TRUE(inside.hit);
        EXPECT_FALSE(inside.hit->front_face);  // the bottom face, from inside
        EXPECT_NEAR(inside.eta, 1.0f / 1.5f, 1e-6f);
        ASSERT_GE(inside.refracted_child, 0);
        const WhittedNode& out = e.nodes[static_cast<size_t>(inside.refracted_child)];
        // Leaves parallel to the incident ray, shifted sideways by d sin(th - th_t) / cos(th_t).
        Vec3 d(std::sin(th), -std::cos(th), 0.0f);
        EXPECT_NEAR(glm::dot(out.ray.direction, d), 1.0f, 1e-6f);
        float th_t = std::asin(sin_t);
        float shift = thickness * std::sin(th - th_t) / std::cos(th_t);
        float measured = glm::length(glm::cross(out.ray.origin - Vec3(0.0f), d));
        EXPECT_NEAR(measured, shift, 1e-4f) << deg << " degrees";
    }
}

TEST(Whitted, TotalInternalReflectionInsideGlass) {
    // The camera inside a glass slab looks up at the top face at 60 degrees (> 41.8).
    scene::Scene s = empty_scene(1, 1);
    scene::Material glass = black();
    glass.transmission = Color(1.0f);
    glass.ior = 1.5f;
    s.objects.push_back(object(scene::ShapeKind::Cube, add_material(s, glass), {0, -1, 0},
                               Vec3(50.0f, 1.0f, 50.0f)));
    float th = radians(60.0f);
    s.camera.eye = {-std::sin(th) * 0.5f, -0.5f * std::cos(th), 0};
    s.camera.target = {0, 0, 0};
    s.camera.near = 0.01f;
    WhittedExplanation e = explain_whitted(s, 0, 0);
    const WhittedNode& n = e.nodes[0];
    ASSERT_TRUE(n.hit);
    EXPECT_FALSE(n.hit->front_face);
    EXPECT_TRUE(n.total_internal_reflection);
    EXPECT_EQ(n.fresnel, 1.0f);
    EXPECT_EQ(n.refracted_child, -1);
    EXPECT_GE(n.reflected_child, 0);
    expect_color_near(n.reflected_weight, Color(1.0f), 0.0f);
}

TEST(Whitted, ImageIsTheSameAtAnyThreadCount) {
    scene::Scene s = io::load_scene(ILLUM_SOURCE_DIR "/examples/whitted/whitted.toml");
    s.image.width = 192;
    s.image.height = 108;
    image::Image a = render_whitted(s, {1, 2});
    image::Image b = render_whitted(s, {2, 2});
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    EXPECT_TRUE(a.pixels == b.pixels);
}

// examples/whitted/whitted.toml's floor against whitted.json's rule: color_a where
// floor(x) + floor(z) is even, color_b where odd.
TEST(WhittedScene, CheckerFloorFollowsTheJsonRule) {
    scene::Scene s = io::load_scene(ILLUM_SOURCE_DIR "/examples/whitted/whitted.toml");
    TraceScene ts(s);
    const Color color_a(1.0f, 0.85f, 0.1f), color_b(0.8f, 0.1f, 0.1f);
    int checked = 0;
    for (float x = -7.75f; x < 8.0f; x += 0.5f) {
        for (float z = -7.9f; z < 6.0f; z += 0.4f) {
            Ray r;
            r.origin = {x, 10.0f, z};
            r.direction = {0, -1, 0};
            auto h = ts.intersect(r);
            ASSERT_TRUE(h);
            if (s.objects[h->object].name != "ground") continue;  // a sphere in the way
            const scene::Material& m = s.materials[h->material];
            ASSERT_TRUE(m.texture.loaded());
            Color texel = s.textures[static_cast<size_t>(m.texture.index)].sample(
                m.texture.sampler, h->uv * m.texture.scale + m.texture.offset, 0.0f);
            bool even =
                (static_cast<int>(std::floor(x)) + static_cast<int>(std::floor(z))) % 2 == 0;
            expect_color_near(texel, even ? color_a : color_b, 1e-4f);
            ++checked;
        }
    }
    EXPECT_GT(checked, 900);
}

TEST(Whitted, ExplainJsonAndTextNameTheTerms) {
    scene::Scene s = shadow_scene(true);
    WhittedExplanation e = explain_whitted(s, 0, 0);
    std::string text = report::whitted_explain_text(e, s);
    EXPECT_NE(text.find("BLOCKED"), std::string::npos);
    std::string json = report::whitted_explain_json(e, s);
    EXPECT_NE(json.find("\"visible\": false"), std::string::npos);
    EXPECT_NE(json.find("\"renderer\": \"whitted\""), std::string::npos);
}

// ---- pruning: the cost of a pixel is bounded ----------------------------------------------

/// tests/data/scenes/whitted_worst_case.toml: nested cubes with reflectivity 1, transmission 1,
/// ior 2.5, max_depth 64. No branch's weight ever falls below min_weight (a hit's two weights
/// sum to 2), so only the ray budget bounds the tree.
scene::Scene worst_case(int width, int height) {
    scene::Scene s = io::load_scene(ILLUM_SOURCE_DIR "/tests/data/scenes/whitted_worst_case.toml");
    s.image.width = width;
    s.image.height = height;
    return s;
}

constexpr WhittedLimits unlimited{0.0f, INT_MAX};

TEST(WhittedPruning, WorstCaseStaysWithinTheRayBudgetOfEverySample) {
    scene::Scene s = worst_case(8, 6);
    ASSERT_EQ(s.render.max_depth, 64);
    const WhittedLimits limits;
    const int aa = 2;
    const uint64_t samples = 8 * 6 * aa * aa;
    WhittedOptions options;
    options.aa = aa;
    WhittedStats stats;
    render_whitted(s, options, &stats);  // finishes: without the budget it would not
    EXPECT_EQ(stats.camera_rays, samples);
    // The budget binds (every sample here would trace more) and is never exceeded.
    EXPECT_EQ(stats.max_sample_rays, static_cast<uint64_t>(limits.ray_budget));
    EXPECT_LE(stats.secondary_rays, samples * static_cast<uint64_t>(limits.ray_budget));
    EXPECT_GT(stats.pruned_by_budget, 0u);
    // At most one shadow ray per light and intersection query.
    EXPECT_LE(stats.shadow_rays,
              (stats.camera_rays + stats.secondary_rays) * static_cast<uint64_t>(s.lights.size()));
}

TEST(WhittedPruning, WithoutTheBudgetTheWorstCaseGrowsExponentiallyWithDepth) {
    // What the budget prevents: from max_depth 12 to 14 the unpruned tree of the costliest
    // sample grows about 3x (a full binary tree would grow 4x; some rays leave the cubes); at
    // 64 it would be astronomical.
    uint64_t most[2] = {0, 0};
    for (int i = 0; i < 2; ++i) {
        scene::Scene s = worst_case(4, 3);
        s.render.max_depth = 12 + 2 * i;
        WhittedOptions options;
        options.limits = unlimited;
        WhittedStats stats;
        render_whitted(s, options, &stats);
        most[i] = stats.max_sample_rays;
        EXPECT_EQ(stats.pruned_by_weight + stats.pruned_by_budget, 0u);
    }
    EXPECT_GT(most[0], 512u);
    EXPECT_GT(most[1], 2 * most[0] + most[0] / 2);  // exponential
    EXPECT_GT(most[1], static_cast<uint64_t>(WhittedLimits{}.ray_budget));
}

TEST(WhittedPruning, RenderAndExplainSpendTheBudgetOnTheSameRays) {
    // The packets of a render and explain's one ray at a time decide every child in the same
    // order: the same pixels, ray counts and pruning, at any thread count.
    scene::Scene s = worst_case(8, 6);
    image::Image a = render_whitted(s, {1, 1});
    image::Image b = render_whitted(s, {2, 1});
    EXPECT_TRUE(a.pixels == b.pixels);
    for (int y = 0; y < s.image.height; ++y) {
        for (int x = 0; x < s.image.width; ++x) {
            WhittedExplanation e = explain_whitted(s, x, y);
            EXPECT_LE(e.rays, static_cast<uint64_t>(e.limits.ray_budget));
            Color d = glm::abs(e.color - a.at(x, y));
            float scale = std::max({1.0f, e.color.x, e.color.y, e.color.z});
            EXPECT_LE(std::max({d.x, d.y, d.z}), 1e-4f * scale) << x << ", " << y;
        }
    }
}

TEST(WhittedPruning, ExplainStatesTheBudgetPruning) {
    scene::Scene s = worst_case(8, 6);
    WhittedExplanation e = explain_whitted(s, 4, 3);
    EXPECT_EQ(e.rays, static_cast<uint64_t>(e.limits.ray_budget));
    EXPECT_GT(e.pruned_by_budget, 0u);
    // Depth first, reflected subtree first: the budget runs out before the refracted branches
    // near the camera ray, which are listed as pruned.
    bool listed = false;
    for (const WhittedNode& n : e.nodes) listed |= n.pruned == WhittedPrune::Budget;
    EXPECT_TRUE(listed);
    std::string text = report::whitted_explain_text(e, s);
    EXPECT_NE(text.find("ray budget (1024 reflected and refracted rays) is spent"),
              std::string::npos);
    EXPECT_NE(text.find("the whole tree: 1024 reflected and refracted rays traced"),
              std::string::npos);
    std::string json = report::whitted_explain_json(e, s);
    EXPECT_NE(json.find("\"pruned\": \"ray_budget\""), std::string::npos);
    EXPECT_NE(json.find("\"ray_budget\": 1024, \"rays\": 1024"), std::string::npos);
}

TEST(WhittedPruning, NegligibleInternalReflectionsArePrunedByWeight) {
    // Inside a glass slab each internal reflection has F ~ 0.04: the chain's weight falls
    // below min_weight = 1/8192 within a few segments. What is dropped is under min_weight
    // times the background.
    scene::Scene s = slab_scene(radians(30.0f), 0.5f);
    s.image.background = Color(1.0f);
    WhittedExplanation e = explain_whitted(s, 0, 0);
    EXPECT_GT(e.pruned_by_weight, 0u);
    EXPECT_EQ(e.pruned_by_budget, 0u);
    std::string text = report::whitted_explain_text(e, s);
    EXPECT_NE(text.find("below min_weight 0.00012207"), std::string::npos) << text;
    EXPECT_NE(report::whitted_explain_json(e, s).find("_pruned\": \"weight\""), std::string::npos);
    WhittedExplanation full = explain_whitted(s, 0, 0, unlimited);
    EXPECT_EQ(full.pruned_by_weight, 0u);
    EXPECT_GT(full.rays, e.rays);
    expect_color_near(e.color, full.color, 1.0f / 8192.0f);
    // The render prunes the same.
    expect_color_near(render_whitted(s, {1, 1}).at(0, 0), e.color, 0.0f);
}

TEST(WhittedPruning, ExampleSceneIsWithinBothLimits) {
    // examples/whitted: the budget never binds (the costliest sample traces a few dozen rays).
    scene::Scene s = io::load_scene(ILLUM_SOURCE_DIR "/examples/whitted/whitted.toml");
    s.image.width = 192;
    s.image.height = 108;
    WhittedStats stats;
    image::Image pruned = render_whitted(s, {0, 1}, &stats);
    EXPECT_EQ(stats.pruned_by_budget, 0u);
    EXPECT_LT(stats.max_sample_rays, 100u);
    WhittedOptions options;
    options.limits = unlimited;
    image::Image full = render_whitted(s, options);
    EXPECT_LT(image::max_error(pruned, full), 1e-3);
}

TEST(WhittedPruning, LimitsOutOfRangeAreRefused) {
    scene::Scene s = mirror_scene();
    WhittedOptions options;
    options.limits.min_weight = -1.0f;
    EXPECT_THROW(render_whitted(s, options), std::invalid_argument);
    options.limits = {};
    options.limits.ray_budget = -1;
    EXPECT_THROW(render_whitted(s, options), std::invalid_argument);
}

TEST(WhittedStop, ARaisedStopFlagEndsTheRenderAtOnce) {
    scene::Scene s = worst_case(64, 48);
    volatile std::sig_atomic_t flag = SIGINT;
    WhittedOptions options;
    options.aa = 4;
    options.stop = &flag;
    WhittedStats stats;
    render_whitted(s, options, &stats);
    EXPECT_TRUE(stats.stopped);
    EXPECT_EQ(stats.secondary_rays, 0u);  // not one block of camera samples was traced
    flag = 0;
    options.aa = 1;
    s.image.width = 4;
    s.image.height = 3;
    render_whitted(s, options, &stats);
    EXPECT_FALSE(stats.stopped);
    EXPECT_GT(stats.secondary_rays, 0u);
}

}  // namespace
}  // namespace illum::trace
