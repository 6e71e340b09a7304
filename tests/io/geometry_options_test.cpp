// The [[object]] keys that post-process geometry: normals, crease_angle, subdivide, scheme.
#include "core/error.h"
#include "io/scene_toml.h"

#include <gtest/gtest.h>

#include <string>

namespace illum::io {
namespace {

scene::Scene parse(const std::string& object_keys) {
    return parse_scene("[[object]]\nshape = \"cube\"\n" + object_keys, "test.toml", ".");
}

std::string first_error(const std::string& object_keys) {
    try {
        parse(object_keys);
    } catch (const InputError& e) {
        return e.diagnostics().front().loc.to_string() + ": " + e.diagnostics().front().message;
    }
    return "no error";
}

TEST(GeometryOptions, DefaultsKeepTheShapesOwnNormalsAndNoSubdivision) {
    scene::Scene s = parse("");
    const scene::Object& o = s.objects[0];
    EXPECT_FALSE(o.normals.has_value());
    EXPECT_EQ(o.crease_angle, 180.0f);
    EXPECT_EQ(o.subdivide, 0);
    EXPECT_EQ(o.scheme, scene::SubdivisionScheme::Midpoint);
    EXPECT_EQ(o.mesh.triangle_count(), 12u);
    EXPECT_EQ(o.mesh.vertex_count(), 24u);
}

TEST(GeometryOptions, AngleWeightedNormalsWithoutCreaseSmoothTheCube) {
    // make_cube has a vertex per face corner; welded, each corner meets three faces with 90
    // degrees of corner angle each (however a face is split into triangles), so the
    // angle-weighted normal is the normalised diagonal (1, 1, 1) / sqrt(3). (The unweighted
    // average counts a face twice where both of its triangles touch the corner.)
    scene::Scene s = parse("normals = \"angle\"\n");
    for (const Vec3& n : s.objects[0].mesh.normals) {
        EXPECT_NEAR(std::abs(n.x), 1.0f / std::sqrt(3.0f), 1e-5f);
        EXPECT_NEAR(std::abs(n.y), 1.0f / std::sqrt(3.0f), 1e-5f);
        EXPECT_NEAR(std::abs(n.z), 1.0f / std::sqrt(3.0f), 1e-5f);
    }
}

TEST(GeometryOptions, CreaseAngleBelowNinetyKeepsTheFaceNormals) {
    scene::Scene s = parse("normals = \"angle\"\ncrease_angle = 60\n");
    for (const Vec3& n : s.objects[0].mesh.normals) {
        EXPECT_FLOAT_EQ(std::abs(n.x) + std::abs(n.y) + std::abs(n.z), 1.0f);
    }
}

TEST(GeometryOptions, SubdivisionMultipliesTrianglesByFourPerLevel) {
    EXPECT_EQ(parse("subdivide = 2\n").objects[0].mesh.triangle_count(), 12u * 16u);
    EXPECT_EQ(parse("subdivide = 1\nscheme = \"loop\"\n").objects[0].mesh.triangle_count(), 48u);
}

TEST(GeometryOptions, MidpointKeepsTheCubeLoopRoundsIt) {
    // Midpoint subdivision moves no vertex: every position stays on the cube's surface.
    scene::Scene midpoint = parse("subdivide = 1\n");
    for (const Vec3& p : midpoint.objects[0].mesh.positions) {
        EXPECT_FLOAT_EQ(std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}), 1.0f);
    }
    // Loop pulls the corners in.
    float max_len = 0.0f;
    scene::Scene loop = parse("subdivide = 2\nscheme = \"loop\"\n");
    for (const Vec3& p : loop.objects[0].mesh.positions) {
        max_len = std::max(max_len, glm::length(p));
    }
    EXPECT_LT(max_len, std::sqrt(3.0f) - 0.1f);
}

TEST(GeometryOptions, BadValuesNameTheKeyAndTheRange) {
    EXPECT_EQ(first_error("normals = \"smooth\"\n"),
              "test.toml:3:11: object[0].normals: unknown value \"smooth\"; expected one of: "
              "file, average, area, angle");
    EXPECT_EQ(first_error("crease_angle = 200\n"),
              "test.toml:3:16: object[0].crease_angle: 200 is out of range; allowed [0, 180]");
    EXPECT_EQ(first_error("subdivide = 9\n"),
              "test.toml:3:13: object[0].subdivide: 9 is out of range; allowed [0, 8]");
    EXPECT_EQ(first_error("scheme = \"catmull\"\n"),
              "test.toml:3:10: object[0].scheme: unknown value \"catmull\"; expected one of: "
              "midpoint, loop");
}

TEST(GeometryOptions, TooManyTrianglesAfterSubdivisionIsAnError) {
    std::string text =
        "[[object]]\nshape = \"sphere\"\nstacks = 4096\nslices = 4096\nsubdivide = 2\n";
    try {
        parse_scene(text, "test.toml", ".");
        FAIL() << "expected an error";
    } catch (const InputError& e) {
        EXPECT_NE(e.diagnostics().front().message.find("object[0].subdivide: 2 levels would make"),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace illum::io
