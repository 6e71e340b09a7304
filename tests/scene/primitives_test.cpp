#include "scene/primitives.h"

#include "scene/scene.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace illum;
using namespace illum::scene;

namespace {

// Every triangle's face normal points the same way as its vertices' normals (so the winding is
// counter-clockwise seen from outside, the front).
void expect_outward_winding(const Mesh& mesh) {
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
        Vec3 n = mesh.face_normal(t);
        ASSERT_GT(glm::length(n), 0.0f) << "degenerate triangle " << t;
        Vec3 vertex_normals = mesh.normals[mesh.indices[3 * t]] +
                              mesh.normals[mesh.indices[3 * t + 1]] +
                              mesh.normals[mesh.indices[3 * t + 2]];
        EXPECT_GT(glm::dot(n, vertex_normals), 0.0f) << "triangle " << t << " winds inwards";
    }
}

}  // namespace

TEST(Sphere, TriangleCountIsTwoSlicesPerBandButOneAtThePoles) {
    // The benchmark's sphere: 501 stacks x 1000 slices = 1,000,000 triangles.
    EXPECT_EQ(make_sphere(1.0f, 501, 1000).triangle_count(), 1000000u);
    EXPECT_EQ(make_sphere(1.0f, 64, 128).triangle_count(), 2u * 128u * 63u);
    EXPECT_EQ(make_sphere(1.0f, 2, 3).triangle_count(), 6u);
}

TEST(Sphere, VerticesLieOnTheSphereWithAnalyticNormals) {
    Mesh m = make_sphere(2.5f, 7, 11);
    ASSERT_EQ(m.positions.size(), m.normals.size());
    for (size_t i = 0; i < m.positions.size(); ++i) {
        EXPECT_NEAR(glm::length(m.positions[i]), 2.5f, 1e-5f);
        EXPECT_NEAR(glm::length(m.normals[i]), 1.0f, 1e-5f);
        EXPECT_NEAR(glm::length(m.positions[i] / 2.5f - m.normals[i]), 0.0f, 1e-5f);
    }
    EXPECT_FLOAT_EQ(m.positions.front().y, 2.5f);  // the first ring is the north pole, +y
}

TEST(Sphere, WindsCounterClockwiseFromOutside) { expect_outward_winding(make_sphere(1, 6, 9)); }

TEST(Sphere, TextureCoordinatesRunAroundFromTheSeamAndUpFromTheSouthPole) {
    Mesh m = make_sphere(2.0f, 4, 8);
    ASSERT_EQ(m.uvs.size(), m.positions.size());
    for (size_t i = 0; i < m.positions.size(); ++i) {
        Vec3 d = m.positions[i] / 2.0f;
        // t from the height: y = cos(pi (1 - t)) = -cos(pi t).
        EXPECT_NEAR(m.uvs[i].y, std::acos(-d.y) / pi, 1e-5f) << i;
        if (std::abs(d.y) < 0.999f) {
            // s from the longitude: atan2(x, z) / 2 pi, in [0, 1), with the seam at s = 1 too.
            float s = std::atan2(d.x, d.z) / (2.0f * pi);
            if (s < 0.0f) s += 1.0f;
            float u = m.uvs[i].x == 1.0f ? 0.0f : m.uvs[i].x;
            EXPECT_NEAR(u, s, 1e-5f) << i;
        }
    }
    // Ring 1 (first below the north pole), vertex 2: a quarter of the way round, t = 3/4.
    EXPECT_EQ(m.uvs[1 * 9 + 2], Vec2(0.25f, 0.75f));
}

TEST(Plane, TextureCoversItOnceWithTTowardsMinusZ) {
    Mesh m = make_plane();
    ASSERT_EQ(m.uvs.size(), 4u);
    for (size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(m.uvs[i],
                  Vec2((m.positions[i].x + 1.0f) / 2.0f, (1.0f - m.positions[i].z) / 2.0f));
    }
}

TEST(Cube, EachFaceShowsTheWholeTexture) {
    Mesh m = make_cube();
    ASSERT_EQ(m.uvs.size(), m.positions.size());
    for (size_t f = 0; f < 6; ++f) {
        std::vector<Vec2> corners(m.uvs.begin() + static_cast<long>(4 * f),
                                  m.uvs.begin() + static_cast<long>(4 * f + 4));
        EXPECT_EQ(corners, (std::vector<Vec2>{{0, 0}, {1, 0}, {1, 1}, {0, 1}})) << "face " << f;
    }
}

TEST(Plane, IsTheUnitSquareFacingUp) {
    Mesh m = make_plane();
    EXPECT_EQ(m.triangle_count(), 2u);
    for (const Vec3& p : m.positions) EXPECT_EQ(p.y, 0.0f);
    EXPECT_EQ(m.face_normal(0), Vec3(0, 1, 0));
    EXPECT_EQ(m.face_normal(1), Vec3(0, 1, 0));
}

TEST(Cube, HasSixFacesWithAxisNormals) {
    Mesh m = make_cube();
    EXPECT_EQ(m.triangle_count(), 12u);
    EXPECT_EQ(m.vertex_count(), 24u);
    expect_outward_winding(m);
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        Vec3 n = m.face_normal(t);
        EXPECT_FLOAT_EQ(std::abs(n.x) + std::abs(n.y) + std::abs(n.z), 1.0f);
    }
}

TEST(Object, TransformAppliesScaleThenRotationThenTranslation) {
    Object o;
    o.scale = Vec3(2.0f);
    o.rotate = Vec3(0.0f, 90.0f, 0.0f);  // +x turns to -z
    o.translate = Vec3(1.0f, 2.0f, 3.0f);
    Vec4 p = o.world_from_object() * Vec4(1.0f, 0.0f, 0.0f, 1.0f);
    EXPECT_NEAR(p.x, 1.0f, 1e-5f);
    EXPECT_NEAR(p.y, 2.0f, 1e-5f);
    EXPECT_NEAR(p.z, 1.0f, 1e-5f);
}

TEST(Light, KindFollowsWAndCutoffAsInOpenGL) {
    Light l;  // GL_LIGHT0's defaults
    EXPECT_EQ(l.kind(), LightKind::Directional);
    EXPECT_EQ(l.position, Vec4(0, 0, 1, 0));
    EXPECT_EQ(l.ambient, Color(0.0f));
    EXPECT_EQ(l.diffuse, Color(1.0f));
    EXPECT_EQ(l.specular, Color(1.0f));
    l.position.w = 1.0f;
    EXPECT_EQ(l.kind(), LightKind::Point);
    l.spot_cutoff = 30.0f;
    EXPECT_EQ(l.kind(), LightKind::Spot);
}

TEST(Material, DefaultsAreOpenGLs) {
    Material m;
    EXPECT_EQ(m.ambient, Color(0.2f));
    EXPECT_EQ(m.diffuse, Color(0.8f));
    EXPECT_EQ(m.specular, Color(0.0f));
    EXPECT_EQ(m.emission, Color(0.0f));
    EXPECT_EQ(m.shininess, 0.0f);
}
