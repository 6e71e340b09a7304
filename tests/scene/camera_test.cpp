#include "scene/camera.h"

#include <gtest/gtest.h>

using namespace illum;
using namespace illum::scene;

TEST(Camera, LookAtMapsTheTargetOntoTheNegativeZAxis) {
    Camera c;
    c.eye = {3.0f, 4.0f, 5.0f};
    c.target = {1.0f, 1.0f, 1.0f};
    Vec4 t = c.view_from_world() * Vec4(c.target, 1.0f);
    EXPECT_NEAR(t.x, 0.0f, 1e-5f);
    EXPECT_NEAR(t.y, 0.0f, 1e-5f);
    EXPECT_NEAR(t.z, -glm::length(c.eye - c.target), 1e-5f);
}

TEST(Camera, PerspectiveMapsNearAndFarToMinusOneAndOne) {
    Camera c;
    c.near = 0.5f;
    c.far = 20.0f;
    Mat4 p = c.clip_from_view(1.5f);
    Vec4 n = p * Vec4(0, 0, -0.5f, 1), f = p * Vec4(0, 0, -20.0f, 1);
    EXPECT_NEAR(n.z / n.w, -1.0f, 1e-5f);
    EXPECT_NEAR(f.z / f.w, 1.0f, 1e-5f);
    // The top of the vertical field of view maps to y = 1.
    float top = 0.5f * std::tan(radians(c.fov) / 2.0f);
    Vec4 y = p * Vec4(0, top, -0.5f, 1);
    EXPECT_NEAR(y.y / y.w, 1.0f, 1e-5f);
}

TEST(Camera, OrthographicSpansOrthoHeight) {
    Camera c;
    c.projection = Projection::Orthographic;
    c.ortho_height = 4.0f;
    Mat4 p = c.clip_from_view(2.0f);
    Vec4 corner = p * Vec4(4.0f, 2.0f, -1.0f, 1.0f);
    EXPECT_NEAR(corner.x, 1.0f, 1e-5f);
    EXPECT_NEAR(corner.y, 1.0f, 1e-5f);
}

TEST(Camera, BackwardIsTheInfiniteViewer) {
    Camera c;
    c.eye = {0, 0, 7};
    EXPECT_EQ(c.backward(), Vec3(0, 0, 1));
}
