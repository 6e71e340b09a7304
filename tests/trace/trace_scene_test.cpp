// TraceScene (Embree geometry, exact spheres, robust offsets) and camera rays. Expected values
// are closed forms: ray-sphere distances, make_sphere's (s, t), the rasterizer's own probe.
#include "trace/trace_scene.h"

#include "core/frame.h"
#include "raster/rasterizer.h"
#include "scene/primitives.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace illum::trace {
namespace {

scene::Object sphere_object(float radius, Vec3 translate, Vec3 scale = Vec3(1.0f),
                            Vec3 rotate = Vec3(0.0f), uint32_t material = 0) {
    scene::Object o;
    o.name = "sphere";
    o.shape = scene::ShapeKind::Sphere;
    o.radius = radius;
    o.mesh = scene::make_sphere(radius, 8, 16);
    o.translate = translate;
    o.scale = scale;
    o.rotate = rotate;
    o.material = material;
    return o;
}

scene::Object plane_object(Vec3 translate, Vec3 scale, Vec3 rotate = Vec3(0.0f),
                           uint32_t material = 0) {
    scene::Object o;
    o.name = "plane";
    o.shape = scene::ShapeKind::Plane;
    o.mesh = scene::make_plane();
    o.translate = translate;
    o.scale = scale;
    o.rotate = rotate;
    o.material = material;
    return o;
}

scene::Object cube_object(Vec3 translate, Vec3 scale, uint32_t material = 0) {
    scene::Object o;
    o.name = "cube";
    o.shape = scene::ShapeKind::Cube;
    o.mesh = scene::make_cube();
    o.translate = translate;
    o.scale = scale;
    o.material = material;
    return o;
}

scene::Scene base_scene() {
    scene::Scene s;
    s.materials.resize(1);
    return s;
}

Ray make_ray(Vec3 o, Vec3 d) {
    Ray r;
    r.origin = o;
    r.direction = glm::normalize(d);
    return r;
}

TEST(TraceScene, SphereHitDistanceIsExact) {
    scene::Scene s = base_scene();
    s.objects.push_back(sphere_object(2.0f, {1, 2, 3}));
    TraceScene ts(s);
    auto h = ts.intersect(make_ray({1, 2, 10}, {0, 0, -1}));
    ASSERT_TRUE(h);
    EXPECT_FLOAT_EQ(h->t, 5.0f);  // 10 - 3 - 2
    EXPECT_NEAR(h->position.z, 5.0f, 1e-6f);
    EXPECT_NEAR(h->geometric_normal.z, 1.0f, 1e-6f);
    EXPECT_TRUE(h->front_face);
    // Off-centre: the ray x = 1 + 1.2 meets the sphere at z = 3 + sqrt(4 - 1.44) = 3 + 1.6.
    h = ts.intersect(make_ray({2.2f, 2, 10}, {0, 0, -1}));
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 10.0f - 4.6f, 2e-6f);
    // From inside: the far side, seen from the back.
    h = ts.intersect(make_ray({1, 2, 3}, {0, 1, 0}));
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 2.0f, 1e-6f);
    EXPECT_FALSE(h->front_face);
    // A miss by a hair: tangent distance 2 + 1e-4.
    EXPECT_FALSE(ts.intersect(make_ray({3.0001f, 2, 10}, {0, 0, -1})));
}

TEST(TraceScene, InfinitePlaneIsHitAtAnyDistance) {
    // A plane at y = -1, scaled 2 in x and z (its texture mapping), tilted by nothing: a ray
    // from (0, 0, 0) nearly parallel to it meets it 10^8 units away, where a finite plane of
    // the same scale ends long before.
    scene::Scene s = base_scene();
    scene::Object plane;
    plane.shape = scene::ShapeKind::Plane;
    plane.infinite = true;
    plane.scale = {2.0f, 1.0f, 2.0f};
    plane.translate = {0.0f, -1.0f, 0.0f};
    plane.mesh = scene::make_plane();
    s.objects.push_back(plane);
    TraceScene ts(s);
    ASSERT_NE(ts.plane(0), nullptr);
    auto h = ts.intersect(make_ray({0, 0, 0}, {0, -1, 0}));
    ASSERT_TRUE(h);
    EXPECT_FLOAT_EQ(h->t, 1.0f);
    EXPECT_TRUE(h->front_face);
    EXPECT_NEAR(h->geometric_normal.y, 1.0f, 1e-6f);
    EXPECT_NEAR(h->position.y, -1.0f, 1e-6f);
    // Texture coordinates continue make_plane's: s = (x / 2 + 1) / 2, t = (1 - z / 2) / 2.
    h = ts.intersect(make_ray({6, 0, -10}, {0, -1, 0}));
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->uv.x, (3.0f + 1.0f) / 2.0f, 1e-5f);
    EXPECT_NEAR(h->uv.y, (1.0f + 5.0f) / 2.0f, 1e-5f);
    const Ray far_ray = make_ray({0, 0, 0}, {1, -1e-8f, 0});
    h = ts.intersect(far_ray);
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t / 1e8f, 1.0f, 1e-3f);
    EXPECT_NEAR(h->position.y, -1.0f, 1e-3f);
    EXPECT_TRUE(ts.occluded(far_ray));
    // From below: the back; upwards from above and parallel: nothing.
    h = ts.intersect(make_ray({0, -3, 0}, {0, 1, 0}));
    ASSERT_TRUE(h);
    EXPECT_FALSE(h->front_face);
    EXPECT_FALSE(ts.intersect(make_ray({0, 0, 0}, {0, 1, 0})));
    EXPECT_FALSE(ts.intersect(make_ray({0, 0, 0}, {1, 0, 0})));
    // Packets agree with single rays.
    Ray rays[3] = {make_ray({0, 0, 0}, {0, -1, 0}), far_ray, make_ray({0, 0, 0}, {0, 1, 0})};
    std::optional<SurfaceHit> hits[3];
    ts.intersect8(rays, 3, hits);
    ASSERT_TRUE(hits[0] && hits[1]);
    EXPECT_FALSE(hits[2]);
    EXPECT_EQ(hits[1]->t, ts.intersect(far_ray)->t);
    // The finite plane of the same placement ends at |x| = 2.
    s.objects[0].infinite = false;
    TraceScene finite(s);
    EXPECT_EQ(finite.plane(0), nullptr);
    EXPECT_FALSE(finite.intersect(far_ray));
    EXPECT_TRUE(finite.intersect(make_ray({0, 0, 0}, {0, -1, 0})));
}

TEST(TraceScene, ScaledAndRotatedSphereIsAnExactEllipsoid) {
    scene::Scene s = base_scene();
    // Radius 1 scaled (3, 1, 1), rotated 90 degrees about z: the long axis is along y.
    s.objects.push_back(sphere_object(1.0f, {0, 0, 0}, {3, 1, 1}, {0, 0, 90}));
    TraceScene ts(s);
    auto h = ts.intersect(make_ray({0, 10, 0}, {0, -1, 0}));
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 7.0f, 1e-5f);
    EXPECT_NEAR(h->geometric_normal.y, 1.0f, 1e-5f);
    h = ts.intersect(make_ray({10, 0, 0}, {-1, 0, 0}));
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 9.0f, 1e-5f);
    // Ellipsoid x^2 + (y/3)^2 + z^2 = 1 along the line y = 1.5 from +x: x = sqrt(0.75).
    h = ts.intersect(make_ray({10, 1.5f, 0}, {-1, 0, 0}));
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 10.0f - std::sqrt(0.75f), 1e-5f);
    // The normal of the implicit surface: gradient (2x, 2y/9, 2z), normalised.
    Vec3 g = glm::normalize(Vec3(std::sqrt(0.75f), 1.5f / 9.0f, 0.0f));
    EXPECT_NEAR(glm::dot(h->geometric_normal, g), 1.0f, 1e-5f);
}

TEST(TraceScene, SphereUvIsMakeSpheres) {
    scene::Scene s = base_scene();
    s.objects.push_back(sphere_object(1.0f, {0, 0, 0}));
    TraceScene ts(s);
    // make_sphere: s = longitude / 360 from +z towards +x, t = 0 at -y to 1 at +y.
    auto h = ts.intersect(make_ray({0, 0, 5}, {0, 0, -1}));  // the +z point: s = 0, t = 1/2
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->uv.x, 0.0f, 1e-6f);
    EXPECT_NEAR(h->uv.y, 0.5f, 1e-6f);
    h = ts.intersect(make_ray({5, 0, 0}, {-1, 0, 0}));  // +x: a quarter turn
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->uv.x, 0.25f, 1e-6f);
    h = ts.intersect(make_ray({0, 0, -5}, {0, 0, 1}));  // -z: half a turn
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->uv.x, 0.5f, 1e-6f);
    float y = std::sin(radians(30.0f));  // latitude 30 degrees north: t = 1 - 60/180
    h = ts.intersect(make_ray({0, y, 5}, {0, 0, -1}));
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->uv.y, 1.0f - 60.0f / 180.0f, 1e-5f);
}

TEST(TraceScene, TriangleFrontSideIsCounterClockwise) {
    scene::Scene s = base_scene();
    s.objects.push_back(plane_object({0, 0, 0}, {2, 1, 2}));  // faces +y
    TraceScene ts(s);
    auto h = ts.intersect(make_ray({0.5f, 3, 0.25f}, {0, -1, 0}));
    ASSERT_TRUE(h);
    EXPECT_FLOAT_EQ(h->t, 3.0f);
    EXPECT_EQ(h->geometric_normal, Vec3(0, 1, 0));
    EXPECT_TRUE(h->front_face);
    EXPECT_FLOAT_EQ(h->barycentric.x + h->barycentric.y + h->barycentric.z, 1.0f);
    // make_plane: s = (x / 2 + 1) / 2 along +x, t = (1 - z / 2) / 2 along -z (scale 2).
    EXPECT_NEAR(h->uv.x, (0.25f + 1.0f) / 2.0f, 1e-6f);
    EXPECT_NEAR(h->uv.y, (1.0f - 0.125f) / 2.0f, 1e-6f);
    h = ts.intersect(make_ray({0.5f, -3, 0.25f}, {0, 1, 0}));
    ASSERT_TRUE(h);
    EXPECT_EQ(h->geometric_normal, Vec3(0, 1, 0));  // not flipped
    EXPECT_FALSE(h->front_face);
}

TEST(TraceScene, WorldMeshHasTransformsApplied) {
    scene::Scene s = base_scene();
    s.objects.push_back(plane_object({1, 2, 3}, {2, 1, 4}, {90, 0, 0}));  // faces +z after Rx
    TraceScene ts(s);
    const WorldMesh& m = ts.mesh(0);
    ASSERT_EQ(m.positions.size(), 4u);
    ASSERT_EQ(m.normals.size(), 4u);
    EXPECT_NEAR(m.normals[0].z, 1.0f, 1e-6f);
    // (-1, 0, 1) scaled to (-2, 0, 4), rotated 90 about x to (-2, -4, 0), then + (1, 2, 3).
    EXPECT_NEAR(m.positions[0].x, -1.0f, 1e-5f);
    EXPECT_NEAR(m.positions[0].y, -2.0f, 1e-5f);
    EXPECT_NEAR(m.positions[0].z, 3.0f, 1e-5f);
    EXPECT_EQ(ts.sphere(0), nullptr);
}

/// Random unit vector on the hemisphere about n.
Vec3 hemisphere(std::mt19937& rng, const Vec3& n) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    float z = u(rng), phi = 2.0f * pi * u(rng);
    float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    return Frame::from_normal(n).to_world({r * std::cos(phi), r * std::sin(phi), z});
}

// Shadow acne: a ray leaving a convex surface (or a plane) through its outside can never hit it
// again. Every scale from 1e-3 to 1e5, objects at a distance of their own size from the origin.
TEST(TraceScene, OffsetRayOriginsNeverSelfIntersect) {
    for (float scale : {1e-3f, 1.0f, 1e3f, 1e5f}) {
        scene::Scene s = base_scene();
        s.objects.push_back(plane_object(Vec3(scale, 0.5f * scale, -scale), Vec3(10 * scale)));
        s.objects.push_back(sphere_object(scale, Vec3(3 * scale, 2 * scale, 2 * scale)));
        TraceScene ts(s);
        std::mt19937 rng(7);
        std::uniform_real_distribution<float> u(-1.0f, 1.0f);
        int false_hits = 0, hits = 0, inside_errors = 0;
        for (int i = 0; i < 4000; ++i) {
            int target = i % 2;
            Vec3 aim = target == 0 ? Vec3(scale, 0.5f * scale, -scale) +
                                         scale * Vec3(5 * u(rng), 0, 5 * u(rng))
                                   : Vec3(3 * scale, 2 * scale, 2 * scale) +
                                         0.9f * scale * Vec3(u(rng), u(rng), u(rng));
            Vec3 from = aim + 20.0f * scale * glm::normalize(Vec3(u(rng), 1.0f, u(rng)));
            auto h = ts.intersect(make_ray(from, aim - from));
            if (!h || h->object != static_cast<uint32_t>(target)) continue;
            ++hits;
            Vec3 ng = h->front_face ? h->geometric_normal : -h->geometric_normal;
            Vec3 d = hemisphere(rng, ng);  // leaves through the side the ray came from
            Ray out = make_ray(offset_ray_origin(h->position, ng, d), d);
            auto again = ts.intersect(out);
            if (again && again->object == h->object) ++false_hits;
            if (target == 1) {
                // Into the sphere: the first hit is the far side (seen from inside), not the
                // surface just left; at the chord length 2 r cos, give or take the offset over
                // the cosine.
                Vec3 in = -hemisphere(rng, ng);
                Ray r = make_ray(offset_ray_origin(h->position, ng, in), in);
                auto far = ts.intersect(r);
                float cos = glm::dot(-in, h->geometric_normal);
                float chord = 2.0f * scale * cos;
                float offset = std::max(4e-5f, 3e-5f * 3.0f * scale);  // >= 256 ulp * sqrt 3
                bool ok = far && far->object == 1u && !far->front_face &&
                          std::fabs(far->t - chord) <= 1e-4f * scale + 2.0f * offset / cos;
                if (!ok) ++inside_errors;
            }
        }
        EXPECT_GT(hits, 3000) << "scale " << scale;
        EXPECT_EQ(false_hits, 0) << "scale " << scale;
        EXPECT_EQ(inside_errors, 0) << "scale " << scale;
    }
}

// Light leaks: a cube standing on a floor, the light inside the cube. Points on the floor just
// outside the cube's wall must be in shadow, however close to the seam where wall meets floor.
TEST(TraceScene, NoLightLeaksThroughTouchingSurfaces) {
    for (float scale : {1e-3f, 1.0f, 1e3f, 1e5f}) {
        scene::Scene s = base_scene();
        Vec3 base(scale, scale, scale);
        s.objects.push_back(plane_object(base, Vec3(10 * scale, 1, 10 * scale)));
        s.objects.push_back(cube_object(base + Vec3(0, scale, 0), Vec3(scale)));
        TraceScene ts(s);
        Vec3 light = base + Vec3(0.0f, 0.3f * scale, 0.0f);
        int leaks = 0, tests = 0;
        for (float eps : {1e-5f, 1e-4f, 1e-3f, 1e-2f, 0.1f}) {
            for (float z = -0.9f; z <= 0.9f; z += 0.05f) {
                // Hit the floor from above just outside the wall x = 1.
                Vec3 aim = base + scale * Vec3(1.0f + eps, 0.0f, z);
                auto h = ts.intersect(make_ray(aim + Vec3(0, scale, 0), {0, -1, 0}));
                if (!h || h->object != 0u) continue;
                ++tests;
                Vec3 to_light = light - h->position;
                Ray r;
                r.origin = offset_ray_origin(h->position, h->geometric_normal, to_light);
                r.direction = glm::normalize(light - r.origin);
                r.tmax = glm::length(light - r.origin);
                if (!ts.occluded(r)) ++leaks;
            }
        }
        EXPECT_GT(tests, 150) << "scale " << scale;
        EXPECT_EQ(leaks, 0) << "scale " << scale;
    }
}

// Watertightness (the enlarged triangles of trace_scene.h): rays from inside a closed box
// aimed exactly at its edges, where two faces meet at a right angle or two triangles of a face
// meet, always hit it. With the triangles as they are, Embree's fast triangle test lets about
// 2 % of these rays through (4,085 of 200,000), each a light leak in a closed room.
TEST(TraceScene, RaysAimedAtEdgesOfAClosedBoxNeverSlipThrough) {
    scene::Scene s;
    scene::Object box;
    box.shape = scene::ShapeKind::Cube;
    box.mesh = scene::make_cube();
    box.scale = Vec3(3.7f, 2.3f, 5.1f);
    box.translate = Vec3(0.3f, -0.2f, 0.7f);
    s.objects = {box};
    s.materials = {scene::Material{}};
    TraceScene ts(s);
    const Mat4 m = box.world_from_object();
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    int misses = 0;
    constexpr int rays = 200000;
    for (int i = 0; i < rays; ++i) {
        Vec3 origin = Vec3(m * Vec4(0.9f * u(rng), 0.9f * u(rng), 0.9f * u(rng), 1.0f));
        // A point on one of the four edges parallel to x, in object space, then world space.
        Vec3 edge(u(rng), (i & 1) ? 1.0f : -1.0f, (i & 2) ? 1.0f : -1.0f);
        Vec3 target = Vec3(m * Vec4(edge, 1.0f));
        if (!ts.intersect(Ray{origin, glm::normalize(target - origin), 0.0f, 1e30f})) ++misses;
    }
    EXPECT_EQ(misses, 0) << "of " << rays;
}

// The same for a closed tessellated sphere (a mesh, not the analytic sphere): rays from inside
// aimed at its vertices, where up to 64 triangles meet (the poles), and at its edges' midpoints,
// hit it, and so do shadow rays from inside to points outside.
TEST(TraceScene, RaysAimedAtVerticesAndEdgesOfAClosedMeshNeverSlipThrough) {
    scene::Scene s;
    scene::Object ball;
    ball.shape = scene::ShapeKind::Mesh;
    ball.mesh = scene::make_sphere(1.0f, 24, 64);
    ball.scale = Vec3(2.1f, 1.3f, 1.7f);
    ball.translate = Vec3(-0.4f, 0.9f, 0.2f);
    s.objects = {ball};
    s.materials = {scene::Material{}};
    TraceScene ts(s);
    const WorldMesh& m = ts.mesh(0);
    const Vec3 centre = Vec3(ball.world_from_object() * Vec4(0.0f, 0.0f, 0.0f, 1.0f));
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-0.5f, 0.5f);
    int misses = 0, unblocked = 0, rays = 0;
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        const Vec3 p0 = m.positions[m.indices[3 * t]], p1 = m.positions[m.indices[3 * t + 1]];
        for (const Vec3& target : {p0, 0.5f * (p0 + p1)}) {
            for (int k = 0; k < 4; ++k) {
                Vec3 origin = centre + Vec3(u(rng), u(rng), u(rng));
                Vec3 d = glm::normalize(target - origin);
                ++rays;
                if (!ts.intersect(Ray{origin, d, 0.0f, 1e30f})) ++misses;
                if (!ts.occluded(Ray{origin, d, 0.0f, 2.0f * glm::length(target - origin)}))
                    ++unblocked;
            }
        }
    }
    EXPECT_GT(rays, 10000);
    EXPECT_EQ(misses, 0) << "of " << rays;
    EXPECT_EQ(unblocked, 0) << "of " << rays;
}

TEST(TraceScene, OpaqueOccludersIgnoreTransmissiveSurfaces) {
    scene::Scene s = base_scene();
    scene::Material glass;
    glass.name = "glass";
    glass.transmission = Color(1.0f);
    glass.ior = 1.5f;
    s.materials.push_back(glass);
    s.objects.push_back(sphere_object(1.0f, {0, 0, 0}, Vec3(1.0f), Vec3(0.0f), 1));
    s.objects.push_back(plane_object({0, 3, 0}, Vec3(1.0f), Vec3(0.0f), 1));  // glass triangles
    TraceScene ts(s);
    EXPECT_TRUE(ts.transmissive(0));
    Ray through_sphere = make_ray({0, -5, 0}, {0, 1, 0});
    through_sphere.tmax = 7.5f;  // through the sphere, stopping below the glass plane
    EXPECT_TRUE(ts.occluded(through_sphere));
    EXPECT_FALSE(ts.occluded(through_sphere, Occluders::Opaque));
    Ray through_both = make_ray({0, -5, 0}, {0, 1, 0});
    EXPECT_TRUE(ts.occluded(through_both));
    EXPECT_FALSE(ts.occluded(through_both, Occluders::Opaque));
    // intersect() still sees glass.
    auto h = ts.intersect(through_both);
    ASSERT_TRUE(h);
    EXPECT_EQ(h->object, 0u);
    EXPECT_EQ(h->material, 1u);
}

TEST(TraceScene, PacketsGiveTheOneRayResults) {
    // Spheres (one scaled and rotated), an opaque cube and a glass plane; random rays from
    // random origins, in packets of every size 1..8: intersect8 and occluded8 agree with the
    // one-ray calls lane by lane (Embree's packet kernels may break a tie on an edge shared by
    // two triangles the other way; the rays here avoid exact ties by being random).
    scene::Scene s = base_scene();
    scene::Material glass;
    glass.transmission = Color(1.0f);
    s.materials.push_back(glass);
    s.objects.push_back(sphere_object(1.0f, {0, 0, 0}));
    s.objects.push_back(
        sphere_object(0.7f, {2.5f, 0.5f, 0}, Vec3(1.0f, 2.0f, 0.5f), Vec3(20.0f, 40.0f, 0.0f), 1));
    s.objects.push_back(cube_object({-2.5f, 0, 0}, Vec3(1.0f)));
    s.objects.push_back(plane_object({0, -1.5f, 0}, Vec3(10.0f), Vec3(0.0f), 1));
    TraceScene ts(s);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    int hits = 0, blocked = 0;
    for (int round = 0; round < 200; ++round) {
        int count = 1 + round % 8;
        Ray rays[8];
        Vec3 eye(6.0f * u(rng), 6.0f * u(rng), 8.0f + u(rng));
        for (int i = 0; i < count; ++i) {
            Vec3 aim(3.0f * u(rng), 2.0f * u(rng), u(rng));
            rays[i] = make_ray(eye, aim - eye);
            if (i % 3 == 2) rays[i].tmax = glm::length(aim - eye) * (0.5f + 0.5f * u(rng) + 0.5f);
        }
        for (HitUv uv : {HitUv::Always, HitUv::TexturedOnly}) {
            std::optional<SurfaceHit> packet[8];
            ts.intersect8(rays, count, packet, uv);
            for (int i = 0; i < count; ++i) {
                std::optional<SurfaceHit> one = ts.intersect(rays[i], uv);
                ASSERT_EQ(one.has_value(), packet[i].has_value()) << round << " " << i;
                if (!one) continue;
                hits += uv == HitUv::Always;
                EXPECT_EQ(one->object, packet[i]->object);
                EXPECT_EQ(one->primitive, packet[i]->primitive);
                EXPECT_FLOAT_EQ(one->t, packet[i]->t);
                EXPECT_EQ(one->position, packet[i]->position);
                EXPECT_EQ(one->shading_normal, packet[i]->shading_normal);
                EXPECT_EQ(one->uv, packet[i]->uv);
                EXPECT_EQ(one->front_face, packet[i]->front_face);
            }
        }
        for (Occluders occ : {Occluders::All, Occluders::Opaque}) {
            bool packet[8];
            ts.occluded8(rays, count, packet, occ);
            for (int i = 0; i < count; ++i) {
                EXPECT_EQ(ts.occluded(rays[i], occ), packet[i]) << round << " " << i;
                blocked += packet[i];
            }
        }
    }
    EXPECT_GT(hits, 100);
    EXPECT_GT(blocked, 100);
    Ray nine[9];
    std::optional<SurfaceHit> h9[9];
    EXPECT_THROW(ts.intersect8(nine, 9, h9), std::invalid_argument);
}

TEST(TraceScene, TexturedOnlyUvSkipsUntexturedSpheres) {
    scene::Scene s = base_scene();
    s.objects.push_back(sphere_object(1.0f, {0, 0, 0}));
    TraceScene ts(s);
    Ray r = make_ray({5, 0, 0}, {-1, 0, 0});  // +x: uv (1/4, 1/2)
    auto all = ts.intersect(r, HitUv::Always);
    auto some = ts.intersect(r, HitUv::TexturedOnly);
    ASSERT_TRUE(all && some);
    EXPECT_NEAR(all->uv.x, 0.25f, 1e-6f);
    EXPECT_EQ(some->uv, Vec2(0.0f));  // no texture on the material
    EXPECT_EQ(all->position, some->position);
    EXPECT_EQ(all->geometric_normal, some->geometric_normal);
    EXPECT_EQ(all->front_face, some->front_face);
}

TEST(TraceScene, IsMovable) {
    scene::Scene s = base_scene();
    s.objects.push_back(sphere_object(1.0f, {0, 0, 0}));
    TraceScene a(s);
    TraceScene b(std::move(a));
    auto h = b.intersect(make_ray({0, 0, 5}, {0, 0, -1}));
    ASSERT_TRUE(h);
    EXPECT_FLOAT_EQ(h->t, 4.0f);
}

TEST(TraceScene, InvalidGeometryThrows) {
    scene::Scene s = base_scene();
    scene::Object o = plane_object({0, 0, 0}, Vec3(1.0f));
    o.mesh.indices.push_back(99);
    o.mesh.indices.push_back(0);
    o.mesh.indices.push_back(1);
    s.objects.push_back(o);
    EXPECT_THROW(TraceScene ts(s), std::invalid_argument);
    s.objects[0] = plane_object({0, 0, 0}, Vec3(1.0f));
    s.objects[0].material = 5;
    EXPECT_THROW(TraceScene ts(s), std::invalid_argument);
}

TEST(TraceScene, DeviceErrorIsAnException) {
    scene::Scene s = base_scene();
    TraceSceneOptions bad;
    bad.device_config = "threads=abc";  // Embree rejects it: rtcNewDevice fails
    EXPECT_THROW(TraceScene ts(s, bad), EmbreeError);
}

TEST(TraceScene, EmptySceneHitsNothing) {
    scene::Scene s = base_scene();
    TraceScene ts(s);
    EXPECT_FALSE(ts.intersect(make_ray({0, 0, 0}, {0, 0, -1})));
    EXPECT_FALSE(ts.occluded(make_ray({0, 0, 0}, {0, 0, -1})));
}

// The ray through each pixel centre hits what the rasterizer's probe sees there.
void expect_rays_match_probe(const scene::Scene& s, double min_triangle_agreement) {
    TraceScene ts(s);
    raster::Rasterizer rasterizer;
    int pixels = 0, object_same = 0, triangle_same = 0, coverage_same = 0;
    for (int y = 0; y < s.image.height; ++y) {
        for (int x = 0; x < s.image.width; ++x) {
            auto probe = rasterizer.probe(s, x, y);
            auto hit = ts.intersect(primary_ray(s.camera, s.image.width, s.image.height,
                                                {float(x) + 0.5f, float(y) + 0.5f}));
            ++pixels;
            if (probe.has_value() == hit.has_value()) ++coverage_same;
            if (probe && hit && probe->object == hit->object) {
                ++object_same;
                if (probe->triangle == hit->primitive) ++triangle_same;
            } else if (!probe && !hit) {
                ++object_same;
                ++triangle_same;
            }
        }
    }
    EXPECT_GE(double(coverage_same) / pixels, min_triangle_agreement);
    EXPECT_GE(double(object_same) / pixels, min_triangle_agreement);
    EXPECT_GE(double(triangle_same) / pixels, min_triangle_agreement);
}

scene::Scene probe_scene() {
    scene::Scene s = base_scene();
    s.image.width = 96;
    s.image.height = 64;
    s.camera.eye = {1.5f, 2.5f, 6.0f};
    s.camera.target = {0, 0.5f, 0};
    s.objects.push_back(plane_object({0, 0, 0}, {4, 1, 4}));
    s.objects.push_back(cube_object({-1.2f, 0.6f, 0}, Vec3(0.6f)));
    scene::Object tess;  // a tessellated sphere as a plain mesh: the same triangles in both
    tess.shape = scene::ShapeKind::Mesh;
    tess.mesh = scene::make_sphere(0.8f, 12, 24);
    tess.translate = {1.0f, 0.8f, 0.5f};
    s.objects.push_back(tess);
    return s;
}

TEST(CameraRays, PerspectiveRaysHitWhatTheRasterizerSees) {
    // Edges: the rasterizer snaps vertices to 1/256 pixel, so a pixel centre within that of an
    // edge may fall on either side; everything else agrees.
    expect_rays_match_probe(probe_scene(), 0.99);
}

TEST(CameraRays, OrthographicRaysHitWhatTheRasterizerSees) {
    scene::Scene s = probe_scene();
    s.camera.projection = scene::Projection::Orthographic;
    s.camera.ortho_height = 5.0f;
    expect_rays_match_probe(s, 0.99);
}

TEST(CameraRays, CentreRayIsTheViewDirection) {
    scene::Camera c;
    c.eye = {1, 2, 3};
    c.target = {4, -2, 3};
    Ray r = primary_ray(c, 101, 51, {50.5f, 25.5f});
    EXPECT_NEAR(glm::dot(r.direction, glm::normalize(c.target - c.eye)), 1.0f, 1e-6f);
    EXPECT_EQ(r.origin, c.eye);
    // The top-left pixel's centre: ndc (-1 + 1/W, 1 - 1/H), at the vertical fov's edge.
    Ray corner = primary_ray(c, 101, 51, {0.5f, 0.5f});
    scene::Camera straight;  // looking down -z from the origin
    straight.eye = {0, 0, 0};
    straight.target = {0, 0, -1};
    Ray s = primary_ray(straight, 100, 50, {0.5f, 0.5f});
    float t = std::tan(radians(straight.fov) / 2.0f);
    Vec3 expected =
        glm::normalize(Vec3((-1.0f + 1.0f / 100.0f) * t * 2.0f, (1.0f - 1.0f / 50.0f) * t, -1.0f));
    EXPECT_NEAR(glm::dot(s.direction, expected), 1.0f, 1e-6f);
    EXPECT_GT(glm::length(corner.direction), 0.99f);
}

}  // namespace
}  // namespace illum::trace
