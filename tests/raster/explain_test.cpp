// raster::explain_pixel must reconstruct exactly what the rasterizer computes: for every
// shading mode, flat rule, model, viewer and two-sided setting, its final colour equals the
// rendered pixel.
#include "raster/explain.h"

#include "core/sanitizers.h"
#include "raster/rasterizer.h"
#include "raster_test_util.h"
#include "scene/primitives.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace illum::raster {
namespace {

using scene::FlatRule;
using scene::IlluminationModel;
using scene::ShadingMode;

/// A low-poly sphere in front of a large plane that faces away from the camera (so its back
/// face shows), lit by a spot point light and a directional light.
scene::Scene test_scene() {
    scene::Scene s;
    s.image.width = 48;
    s.image.height = 36;
    s.image.background = Color(0.05f, 0.1f, 0.15f);
    s.camera.eye = Vec3(0.3f, 0.8f, 4.0f);
    s.camera.fov = 50.0f;
    scene::Light spot;
    spot.position = Vec4(1.0f, 2.0f, 3.0f, 1.0f);
    spot.ambient = Color(0.1f);
    spot.attenuation = Vec3(1.0f, 0.1f, 0.02f);
    spot.spot_direction = Vec3(-0.3f, -0.6f, -1.0f);
    spot.spot_cutoff = 35.0f;
    spot.spot_exponent = 4.0f;
    scene::Light sun;
    sun.position = Vec4(-1.0f, 1.0f, 0.5f, 0.0f);
    sun.diffuse = Color(0.4f, 0.4f, 0.6f);
    sun.specular = Color(0.5f);
    s.lights = {spot, sun};
    scene::Material shiny;
    shiny.name = "shiny";
    shiny.diffuse = Color(0.7f, 0.3f, 0.2f);
    shiny.specular = Color(0.8f);
    shiny.shininess = 20.0f;
    shiny.emission = Color(0.02f, 0.0f, 0.0f);
    scene::Material wall;
    wall.name = "wall";
    wall.diffuse = Color(0.3f, 0.6f, 0.3f);
    wall.specular = Color(0.3f);
    wall.shininess = 5.0f;
    s.materials = {scene::Material{}, shiny, wall};

    scene::Object ball;
    ball.name = "ball";
    ball.shape = scene::ShapeKind::Sphere;
    ball.mesh = scene::make_sphere(1.0f, 6, 10);
    ball.scale = Vec3(1.0f, 1.2f, 0.9f);  // non-uniform: normals need the inverse transpose
    ball.rotate = Vec3(10.0f, 20.0f, 0.0f);
    ball.material = 1;
    scene::Object back;
    back.name = "back wall";
    back.shape = scene::ShapeKind::Plane;
    back.mesh = scene::make_plane();
    back.scale = Vec3(4.0f, 1.0f, 4.0f);
    back.rotate = Vec3(-90.0f, 0.0f, 0.0f);  // +y normal turned to -z: facing away
    back.translate = Vec3(0.0f, 0.0f, -1.5f);
    back.material = 2;
    s.objects = {ball, back};
    return s;
}

struct Config {
    ShadingMode shading;
    FlatRule rule;
    IlluminationModel model;
    bool two_sided;
    bool local_viewer;
};

std::string label(const Config& c) {
    return scene::to_string(c.shading) + "/" + scene::to_string(c.rule) + "/" +
           scene::to_string(c.model) + (c.two_sided ? "/two-sided" : "") +
           (c.local_viewer ? "/local" : "");
}

/// test_scene() with c's settings.
scene::Scene configured(const Config& c) {
    scene::Scene s = test_scene();
    s.render.shading = c.shading;
    s.render.flat_rule = c.rule;
    s.render.model = c.model;
    s.render.two_sided = c.two_sided;
    s.render.local_viewer = c.local_viewer;
    return s;
}

TEST(Explain, FinalColourEqualsTheRenderedPixel) {
    const Config configs[] = {
        {ShadingMode::Phong, FlatRule::Face, IlluminationModel::Phong, false, false},
        {ShadingMode::Phong, FlatRule::Face, IlluminationModel::OpenGL, true, true},
        {ShadingMode::Phong, FlatRule::Face, IlluminationModel::BlinnPhong, true, false},
        {ShadingMode::Gouraud, FlatRule::Face, IlluminationModel::OpenGL, false, false},
        {ShadingMode::Gouraud, FlatRule::Face, IlluminationModel::Phong, true, true},
        {ShadingMode::Gouraud, FlatRule::Face, IlluminationModel::Lambert, true, false},
        {ShadingMode::Flat, FlatRule::Face, IlluminationModel::BlinnPhong, false, true},
        {ShadingMode::Flat, FlatRule::Face, IlluminationModel::OpenGL, true, false},
        {ShadingMode::Flat, FlatRule::Provoking, IlluminationModel::OpenGL, false, false},
        {ShadingMode::Flat, FlatRule::Provoking, IlluminationModel::Phong, true, true},
    };
    for (const Config& c : configs) {
        scene::Scene s = configured(c);
        Rasterizer r;
        image::Image img = r.render(s, {2, 1});
        int hits = 0, back_faces = 0;
        for (int y = 0; y < s.image.height; y += 2) {
            for (int x = 0; x < s.image.width; x += 2) {
                ExplainResult e = explain_pixel(r, s, x, y, {2, 1});
                const Color& px = img.at(x, y);
                // Same inputs, same operations: equal up to floating-point contraction.
                for (int k = 0; k < 3; ++k) {
                    ASSERT_NEAR(e.color[k], px[k], 1e-6f * std::max(1.0f, std::abs(px[k])))
                        << label(c) << " pixel " << x << "," << y << " channel " << k
                        << (e.hit ? " on " + e.object_name : " background");
                }
                if (!e.hit) {
                    EXPECT_EQ(e.color, s.image.background);
                    continue;
                }
                ++hits;
                back_faces += e.back_facing;
                EXPECT_EQ(e.terms.total, e.color);
                EXPECT_EQ(e.evaluations.size(), c.shading == ShadingMode::Gouraud ? 3u : 1u);
                EXPECT_EQ(e.terms.lights.size(), s.lights.size());
                EXPECT_EQ(e.material.name, s.materials[s.objects[e.object].material].name);
            }
        }
        EXPECT_GT(hits, 100) << label(c);
        EXPECT_GT(back_faces, 10) << label(c) << ": the back wall should show";
    }
}

TEST(Explain, WithShadowMapsTheFinalColourEqualsTheRenderedPixel) {
    // The ball shadows the wall (lit from behind the camera, seen two-sided) in every mode.
    const Config configs[] = {
        {ShadingMode::Phong, FlatRule::Face, IlluminationModel::Phong, true, false},
        {ShadingMode::Phong, FlatRule::Face, IlluminationModel::OpenGL, true, true},
        {ShadingMode::Gouraud, FlatRule::Face, IlluminationModel::OpenGL, true, false},
        {ShadingMode::Gouraud, FlatRule::Face, IlluminationModel::BlinnPhong, true, true},
        {ShadingMode::Flat, FlatRule::Face, IlluminationModel::Phong, true, false},
        {ShadingMode::Flat, FlatRule::Provoking, IlluminationModel::OpenGL, true, false},
    };
    for (const Config& c : configs) {
        scene::Scene s = configured(c);
        s.render.shadows = true;
        s.render.shadow_map_size = 256;
        Rasterizer r;
        image::Image img = r.render(s, {2, 1});
        // Every pixel draws the shadow maps again: every other one, and (under the thread
        // sanitizer) every fourth.
        const int step = under_thread_sanitizer ? 4 : 2;
        int shadowed = 0;
        for (int y = 0; y < s.image.height; y += step) {
            for (int x = 0; x < s.image.width; x += step) {
                ExplainResult e = explain_pixel(r, s, x, y, {2, 1});
                const Color& px = img.at(x, y);
                for (int k = 0; k < 3; ++k) {
                    ASSERT_NEAR(e.color[k], px[k], 1e-6f * std::max(1.0f, std::abs(px[k])))
                        << label(c) << " pixel " << x << "," << y << " channel " << k;
                }
                if (!e.hit) continue;
                ASSERT_TRUE(e.shadows);
                ASSERT_EQ(e.visibility.size(), s.lights.size());
                for (int k = 0; k < 3; ++k) {
                    EXPECT_NEAR(e.terms.total[k], e.color[k], 1e-5f) << label(c);
                }
                for (size_t i = 0; i < e.visibility.size(); ++i) {
                    const shading::LightTerm& t = e.terms.lights[i];
                    shadowed += e.visibility[i] < 1.0f && t.n_dot_l > 0.0f;
                }
            }
        }
        EXPECT_GT(shadowed, 20) << label(c) << ": the ball's shadow should fall on the wall";
    }
}

TEST(Explain, ColourMatchesWithAntiAliasingOffAndOneThread) {
    // The options' thread count changes nothing; aa is ignored by explain (the centre sample).
    scene::Scene s = test_scene();
    image::Image img = render(s, {1, 1});
    ExplainResult e = explain_pixel(s, 24, 18, {1, 4});
    ASSERT_TRUE(e.hit);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(e.color[k], img.at(24, 18)[k], 1e-6f);
}

TEST(Explain, PhongEvaluatesAtTheInterpolatedPoint) {
    scene::Scene s = test_scene();
    s.render.shading = ShadingMode::Phong;
    ExplainResult e = explain_pixel(s, 24, 18);
    ASSERT_TRUE(e.hit);
    EXPECT_EQ(e.object_name, "ball");
    const Vec3& b = e.barycentric;
    Vec3 p = b.x * e.triangle_vertices[0].position + b.y * e.triangle_vertices[1].position +
             b.z * e.triangle_vertices[2].position;
    EXPECT_NEAR(glm::length(e.evaluations[0].point.position - p), 0.0f, 1e-6f);
    EXPECT_NEAR(glm::length(e.evaluations[0].point.normal), 1.0f, 1e-6f);
    // Infinite viewer: v is the camera's backward axis wherever the point is.
    EXPECT_NEAR(glm::length(e.evaluations[0].view - s.camera.backward()), 0.0f, 1e-6f);
    // The world vertices are the mesh's, transformed.
    Mat4 world = s.objects[e.object].world_from_object();
    Vec3 v0 = Vec3(world * Vec4(s.objects[e.object].mesh.positions[e.vertices[0]], 1.0f));
    EXPECT_NEAR(glm::length(e.triangle_vertices[0].position - v0), 0.0f, 1e-6f);
}

TEST(Explain, GouraudBlendsTheVertexColours) {
    scene::Scene s = test_scene();
    s.render.shading = ShadingMode::Gouraud;
    s.render.model = IlluminationModel::OpenGL;
    ExplainResult e = explain_pixel(s, 24, 18);
    ASSERT_TRUE(e.hit);
    ASSERT_EQ(e.evaluations.size(), 3u);
    Color blend(0.0f);
    for (int k = 0; k < 3; ++k) {
        const Evaluation& v = e.evaluations[static_cast<size_t>(k)];
        EXPECT_EQ(v.point.position, e.triangle_vertices[static_cast<size_t>(k)].position);
        blend += e.barycentric[k] * v.breakdown.total;
    }
    EXPECT_NEAR(glm::length(blend - e.color), 0.0f, 1e-6f);
}

TEST(Explain, FlatFaceRuleUsesTheCentroidAndFaceNormal) {
    scene::Scene s = test_scene();
    s.render.shading = ShadingMode::Flat;
    s.render.flat_rule = FlatRule::Face;
    ExplainResult e = explain_pixel(s, 24, 18);
    ASSERT_TRUE(e.hit);
    const auto& t = e.triangle_vertices;
    Vec3 centroid = (t[0].position + t[1].position + t[2].position) / 3.0f;
    Vec3 n =
        glm::normalize(glm::cross(t[1].position - t[0].position, t[2].position - t[0].position));
    EXPECT_NEAR(glm::length(e.evaluations[0].point.position - centroid), 0.0f, 1e-6f);
    EXPECT_NEAR(glm::length(e.evaluations[0].point.normal - n), 0.0f, 1e-6f);

    s.render.flat_rule = FlatRule::Provoking;
    ExplainResult p = explain_pixel(s, 24, 18);
    EXPECT_EQ(p.evaluations[0].point.position, p.triangle_vertices[2].position);
    EXPECT_EQ(p.evaluations[0].point.normal, p.triangle_vertices[2].normal);
}

TEST(Explain, TwoSidedLightingFlipsTheNormalOfABackFace) {
    // Find a pixel on the back wall; with two-sided lighting its normal faces the camera.
    scene::Scene s = test_scene();
    s.render.shading = ShadingMode::Phong;
    for (bool two_sided : {false, true}) {
        s.render.two_sided = two_sided;
        ExplainResult e = explain_pixel(s, 2, 2);
        ASSERT_TRUE(e.hit);
        ASSERT_EQ(e.object_name, "back wall");
        EXPECT_TRUE(e.back_facing);
        float facing = glm::dot(e.evaluations[0].point.normal, e.evaluations[0].view);
        if (two_sided) {
            EXPECT_GT(facing, 0.0f);
        } else {
            EXPECT_LT(facing, 0.0f);
        }
    }
}

TEST(Explain, ABackFaceWithTwoSidedLightingShowsTheBackMaterial) {
    scene::Scene s = test_scene();
    s.render.shading = ShadingMode::Phong;
    const uint32_t wall = s.objects.back().material;
    s.materials[wall].back = scene::FaceColors{Color(0.3f, 0.0f, 0.0f), Color(0.9f, 0.1f, 0.1f),
                                               Color(0.5f), Color(0.05f, 0.0f, 0.0f), 7.0f};
    for (bool two_sided : {false, true}) {
        s.render.two_sided = two_sided;
        ExplainResult e = explain_pixel(s, 2, 2);
        ASSERT_EQ(e.object_name, "back wall");
        ASSERT_TRUE(e.back_facing);
        EXPECT_EQ(e.back_material, two_sided);
        const scene::FaceColors expected =
            two_sided ? *s.materials[wall].back : s.materials[wall].front();
        EXPECT_EQ(e.material.front(), expected);
        // The evaluation used those colours: its emission term is the back's (or front's).
        EXPECT_EQ(e.terms.emission, expected.emission);
        // ... and it is what the rasterizer drew.
        const image::Image image = render(s, {1, 1});
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(e.color[k], image.at(2, 2)[k], 1e-6f);
    }
}

// A pbr material: explain evaluates glTF's BRDF (its D, V and Schlick terms are kept), and the
// colour is what the rasterizer drew.
TEST(Explain, APbrMaterialKeepsTheTermsOfGltfsBrdf) {
    scene::Scene s = test_scene();
    s.render.shading = ShadingMode::Phong;
    for (scene::Material& m : s.materials) m.pbr = scene::PbrMaterial{m.diffuse, 0.5f, 0.4f};
    const image::Image image = render(s, {1, 1});
    ExplainResult e = explain_pixel(s, 24, 18);
    ASSERT_TRUE(e.hit);
    ASSERT_TRUE(e.material.pbr.has_value());
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(e.color[k], image.at(24, 18)[k], 1e-6f);
    ASSERT_FALSE(e.terms.lights.empty());
    const shading::LightTerm& t = e.terms.lights[0];
    ASSERT_TRUE(t.highlight);
    EXPECT_GT(t.pbr.d, 0.0f);
    EXPECT_GT(t.pbr.v, 0.0f);
    // The light's terms are pi Ld (base a, b) n.l att spot, as shading/pbr.h defines them.
    const scene::Light& light = s.lights[0];
    const float scale = pi * t.n_dot_l * t.attenuation * t.spot;
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(t.diffuse[k],
                    scale * light.diffuse[k] * e.material.pbr->base_color[k] * t.pbr.a, 1e-5f);
        EXPECT_NEAR(t.specular[k], scale * light.diffuse[k] * t.pbr.b, 1e-5f);
    }
}

TEST(Explain, BackgroundPixel) {
    scene::Scene s = test_scene();
    s.objects.pop_back();  // no wall: the corners show the background
    ExplainResult e = explain_pixel(s, 0, 0);
    EXPECT_FALSE(e.hit);
    EXPECT_EQ(e.color, s.image.background);
    EXPECT_TRUE(e.evaluations.empty());
}

TEST(Explain, PixelOutsideTheImageThrows) {
    scene::Scene s = test_scene();
    EXPECT_THROW(explain_pixel(s, 48, 0), std::out_of_range);
    EXPECT_THROW(explain_pixel(s, 0, -1), std::out_of_range);
}

}  // namespace
}  // namespace illum::raster
