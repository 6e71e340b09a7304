#include "scene/normals.h"

#include "scene/primitives.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

using namespace illum;
using namespace illum::scene;

namespace {

constexpr NormalWeighting all_weightings[] = {NormalWeighting::Average, NormalWeighting::Area,
                                              NormalWeighting::Angle};

void expect_vec_near(const Vec3& got, const Vec3& want, float tol, const std::string& what = "") {
    EXPECT_NEAR(got.x, want.x, tol)
        << what << " got " << to_string(got) << " want " << to_string(want);
    EXPECT_NEAR(got.y, want.y, tol)
        << what << " got " << to_string(got) << " want " << to_string(want);
    EXPECT_NEAR(got.z, want.z, tol)
        << what << " got " << to_string(got) << " want " << to_string(want);
}

void expect_unit_normals(const Mesh& m) {
    ASSERT_EQ(m.normals.size(), m.positions.size());
    for (size_t i = 0; i < m.normals.size(); ++i) {
        ASSERT_TRUE(is_finite(m.normals[i])) << "vertex " << i;
        EXPECT_NEAR(glm::length(m.normals[i]), 1.0f, 1e-6f) << "vertex " << i;
    }
}

// The cube [-1, 1]^3 with 8 shared vertices (index = 4 [x > 0] + 2 [y > 0] + [z > 0]). Each face
// is split along the diagonal joining its two even-parity corners, so every corner has the same
// number of triangles (and the same area) on each of its three faces: then all three weightings
// give the exact diagonal at 180 degrees.
Mesh welded_cube() {
    Mesh m;
    for (int i = 0; i < 8; ++i) {
        m.positions.emplace_back(i & 4 ? 1 : -1, i & 2 ? 1 : -1, i & 1 ? 1 : -1);
    }
    const Vec3 faces[6][3] = {
        {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
        {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
    };
    auto index = [](Vec3 p) {
        return static_cast<uint32_t>((p.x > 0 ? 4 : 0) + (p.y > 0 ? 2 : 0) + (p.z > 0 ? 1 : 0));
    };
    auto even = [](uint32_t i) { return ((i >> 2) + ((i >> 1) & 1) + (i & 1)) % 2 == 0; };
    for (const auto& f : faces) {
        uint32_t q[4];
        int k = 0;
        for (Vec2 c : {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)}) {
            q[k++] = index(f[0] + c.x * f[1] + c.y * f[2]);
        }
        if (even(q[0])) {
            m.indices.insert(m.indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
        } else {
            m.indices.insert(m.indices.end(), {q[1], q[2], q[3], q[1], q[3], q[0]});
        }
    }
    return m;
}

// Two triangles folded 90 degrees along the edge O-(0,1,0): A in z = 0 facing +z (angle 90 and
// double area 1 at O), B in x = 0 facing +x (angle 135 and double area 2 at O).
Mesh skewed_fold() {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -2, 2}};
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

}  // namespace

TEST(Normals, CubeWithCreaseBelow90DegreesGivesAxisNormalsOnEveryFace) {
    for (NormalWeighting w : all_weightings) {
        for (float crease : {0.0f, 30.0f, 89.0f}) {
            Mesh m = welded_cube();
            std::vector<uint32_t> dup = compute_normals(m, w, crease);
            SCOPED_TRACE(to_string(w) + " crease " + std::to_string(crease));
            // Each corner is split into its three faces' vertices: 8 + 16 new.
            ASSERT_EQ(m.positions.size(), 24u);
            ASSERT_EQ(dup.size(), 16u);
            for (size_t i = 0; i < dup.size(); ++i) {
                EXPECT_EQ(m.positions[8 + i], m.positions[dup[i]]);
            }
            Mesh original = welded_cube();
            for (size_t i = 0; i < 8; ++i) EXPECT_EQ(m.positions[i], original.positions[i]);
            expect_unit_normals(m);
            for (size_t t = 0; t < m.triangle_count(); ++t) {
                Vec3 axis = m.face_normal(t);
                EXPECT_EQ(glm::length(glm::abs(axis) - Vec3(1, 0, 0)) == 0.0f ||
                              glm::length(glm::abs(axis) - Vec3(0, 1, 0)) == 0.0f ||
                              glm::length(glm::abs(axis) - Vec3(0, 0, 1)) == 0.0f,
                          true)
                    << to_string(axis);
                for (int k = 0; k < 3; ++k) {
                    EXPECT_EQ(m.normals[m.indices[3 * t + k]], axis) << "triangle " << t;
                }
            }
        }
    }
}

TEST(Normals, PerFaceCubeKeepsItsVerticesAndAxisNormalsBelow90Degrees) {
    // make_cube already has a vertex per face: welding joins them for the computation, the crease
    // splits them again, so nothing is duplicated.
    for (NormalWeighting w : all_weightings) {
        Mesh m = make_cube();
        Mesh expected = make_cube();
        m.normals.clear();
        EXPECT_TRUE(compute_normals(m, w, 60.0f).empty());
        EXPECT_EQ(m.positions.size(), 24u);
        EXPECT_EQ(m.indices, expected.indices);
        for (size_t i = 0; i < 24; ++i) EXPECT_EQ(m.normals[i], expected.normals[i]);
    }
}

TEST(Normals, CubeAt180DegreesGivesTheNormalisedCornerDiagonals) {
    const float s = 1.0f / std::sqrt(3.0f);
    for (NormalWeighting w : all_weightings) {
        Mesh m = welded_cube();
        EXPECT_TRUE(compute_normals(m, w, 180.0f).empty());
        ASSERT_EQ(m.positions.size(), 8u);
        for (size_t i = 0; i < 8; ++i) {
            expect_vec_near(m.normals[i], s * m.positions[i], 1e-6f, to_string(w));
        }
    }
    // Angle weighting does not depend on the triangulation: make_cube's diagonals are not
    // symmetric, yet every welded corner gets the diagonal.
    Mesh m = make_cube();
    compute_normals(m, NormalWeighting::Angle, 180.0f);
    ASSERT_EQ(m.positions.size(), 24u);
    for (size_t i = 0; i < 24; ++i) expect_vec_near(m.normals[i], s * m.positions[i], 1e-6f);
}

TEST(Normals, AtTheCreaseAngleTheFoldSplitsOnlyWhenSharper) {
    // The fold is 90 degrees.
    Mesh split = skewed_fold();
    EXPECT_EQ(compute_normals(split, NormalWeighting::Average, 80.0f).size(), 2u);
    EXPECT_EQ(split.normals[0], Vec3(0, 0, 1));
    EXPECT_EQ(split.normals[split.indices[3]], Vec3(1, 0, 0));
    Mesh joined = skewed_fold();
    EXPECT_TRUE(compute_normals(joined, NormalWeighting::Average, 100.0f).empty());
    expect_vec_near(joined.normals[0], glm::normalize(Vec3(1, 0, 1)), 1e-6f);
}

TEST(Normals, SphereNormalsAreWithinOneDegreeOfTheAnalyticOnes) {
    for (NormalWeighting w : all_weightings) {
        Mesh m = make_sphere(2.0f, 32, 64);
        m.normals.clear();
        EXPECT_TRUE(compute_normals(m, w, 30.0f).empty()) << "a smooth sphere needs no split";
        expect_unit_normals(m);
        float worst = 0.0f;
        for (size_t i = 0; i < m.positions.size(); ++i) {
            float c = glm::dot(m.normals[i], glm::normalize(m.positions[i]));
            worst = std::max(worst, degrees(std::acos(std::min(c, 1.0f))));
        }
        EXPECT_LT(worst, 1.0f) << to_string(w);
        // The seam's duplicated vertices are welded, so both sides agree.
        for (int ring = 1; ring < 32; ++ring) {
            size_t a = static_cast<size_t>(ring) * 65, b = a + 64;
            expect_vec_near(m.normals[a], m.normals[b], 1e-6f, "seam");
        }
    }
}

TEST(Normals, TheThreeWeightingsDifferOnASkewedFan) {
    // At O: A has unit normal z, angle pi/2, double area 1; B has x, angle 3 pi/4, double area 2.
    Mesh average = skewed_fold(), area = skewed_fold(), angle = skewed_fold();
    compute_normals(average, NormalWeighting::Average);
    compute_normals(area, NormalWeighting::Area);
    compute_normals(angle, NormalWeighting::Angle);
    expect_vec_near(average.normals[0], Vec3(1, 0, 1) / std::sqrt(2.0f), 1e-6f, "average");
    expect_vec_near(area.normals[0], Vec3(2, 0, 1) / std::sqrt(5.0f), 1e-6f, "area");
    expect_vec_near(angle.normals[0], Vec3(3, 0, 2) / std::sqrt(13.0f), 1e-6f, "angle");
    // At (0,1,0): angle 45 degrees in A, atan(2/3) in B (edges (0,-1,0) and (0,-3,2)).
    expect_vec_near(average.normals[2], Vec3(1, 0, 1) / std::sqrt(2.0f), 1e-6f, "average");
    expect_vec_near(area.normals[2], Vec3(2, 0, 1) / std::sqrt(5.0f), 1e-6f, "area");
    expect_vec_near(angle.normals[2], glm::normalize(Vec3(std::atan(2.0f / 3.0f), 0.0f, pi / 4.0f)),
                    1e-6f, "angle");
    // Vertices of one face only get that face's normal.
    for (const Mesh* m : {&average, &area, &angle}) {
        EXPECT_EQ(m->normals[1], Vec3(0, 0, 1));
        EXPECT_EQ(m->normals[3], Vec3(1, 0, 0));
    }
}

TEST(Normals, TheThreeWeightingsAgreeOnASymmetricFan) {
    // A square pyramid without its base: apex (0,0,1), four equal faces.
    Mesh pyramid;
    pyramid.positions = {{0, 0, 1}, {1, 1, 0}, {-1, 1, 0}, {-1, -1, 0}, {1, -1, 0}};
    pyramid.indices = {0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1};
    Mesh results[3] = {pyramid, pyramid, pyramid};
    for (int i = 0; i < 3; ++i) compute_normals(results[i], all_weightings[i]);
    for (const Mesh& m : results) {
        expect_vec_near(m.normals[0], Vec3(0, 0, 1), 1e-6f, "apex");
        for (size_t v = 1; v < 5; ++v) {
            expect_vec_near(m.normals[v], results[0].normals[v], 1e-6f, "base corner");
            // Symmetric about the corner's diagonal plane: no component across it.
            Vec3 n = m.normals[v], p = m.positions[v];
            EXPECT_NEAR(n.x * p.y - n.y * p.x, 0.0f, 1e-6f);
        }
    }
}

TEST(Normals, DegenerateTrianglesAndIsolatedVerticesGiveFiniteUnitNormals) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    Mesh m;
    m.positions = {
        {0, 0, 0},   {1, 0, 0}, {0, 1, 0},  // 0-2: a proper triangle facing +z
        {2, 0, 0},   {3, 0, 0},             // 3, 4: only in a collinear (zero-area) triangle
        {5, 5, 5},                          // 5: isolated, old normal (0, 2, 0)
        {6, 6, 6},                          // 6: isolated, no usable old normal
        {nan, 0, 0},                        // 7: not a number, in a triangle with 0 and 1
        {0, 0, 0},                          // 8: a copy of 0 used only by a degenerate triangle
    };
    m.normals = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0},
                 {0, 2, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    m.indices = {0, 1, 2, 3, 4, 1, 2, 2, 4, 0, 1, 7, 8, 8, 3};
    EXPECT_TRUE(compute_normals(m, NormalWeighting::Angle).empty());
    expect_unit_normals(m);
    for (uint32_t v : {0u, 1u, 2u, 8u}) EXPECT_EQ(m.normals[v], Vec3(0, 0, 1)) << v;
    EXPECT_EQ(m.normals[5], Vec3(0, 1, 0));
    EXPECT_EQ(m.normals[6], Vec3(0, 0, 1));

    // Two faces that cancel exactly (back to back) still give a unit normal.
    Mesh sheet;
    sheet.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    sheet.indices = {0, 1, 2, 0, 2, 1};
    compute_normals(sheet, NormalWeighting::Average, 180.0f);
    expect_unit_normals(sheet);
    // With any crease below 180 the two sides split.
    Mesh two_sided = sheet;
    compute_normals(two_sided, NormalWeighting::Average, 179.0f);
    EXPECT_EQ(two_sided.positions.size(), 6u);
    EXPECT_EQ(two_sided.normals[0], Vec3(0, 0, 1));
    EXPECT_EQ(two_sided.normals[two_sided.indices[3]], Vec3(0, 0, -1));
}

TEST(Normals, SmoothingGroupsSplitFacesInDifferentGroups) {
    const uint32_t same[] = {1, 1}, different[] = {1, 2}, flat[] = {0, 0};
    Mesh smooth = skewed_fold();
    EXPECT_TRUE(compute_normals(smooth, NormalWeighting::Average, 180.0f, same).empty());
    expect_vec_near(smooth.normals[0], Vec3(1, 0, 1) / std::sqrt(2.0f), 1e-6f);
    for (auto groups : {std::span<const uint32_t>(different), std::span<const uint32_t>(flat)}) {
        Mesh m = skewed_fold();
        std::vector<uint32_t> dup = compute_normals(m, NormalWeighting::Average, 180.0f, groups);
        // O and (0,1,0) are duplicated for B; A keeps the original indices.
        EXPECT_EQ(dup, (std::vector<uint32_t>{0, 2}));
        EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 4, 5, 3}));
        for (uint32_t v : {0u, 1u, 2u}) EXPECT_EQ(m.normals[v], Vec3(0, 0, 1));
        for (uint32_t v : {3u, 4u, 5u}) EXPECT_EQ(m.normals[v], Vec3(1, 0, 0));
    }
    // A group number per triangle or none.
    Mesh m = skewed_fold();
    const uint32_t one[] = {1};
    EXPECT_THROW(compute_normals(m, NormalWeighting::Average, 180.0f, one), std::invalid_argument);
}

TEST(Normals, BadInputThrows) {
    Mesh m = skewed_fold();
    EXPECT_THROW(compute_normals(m, NormalWeighting::Area, 200.0f), std::invalid_argument);
    EXPECT_THROW(compute_normals(m, NormalWeighting::Area, -1.0f), std::invalid_argument);
    EXPECT_THROW(compute_normals(m, NormalWeighting::Area, std::nanf("")), std::invalid_argument);
    m.indices.push_back(9);
    EXPECT_THROW(compute_normals(m, NormalWeighting::Area), std::invalid_argument);
    m.indices.insert(m.indices.end(), {0, 1});
    EXPECT_THROW(compute_normals(m, NormalWeighting::Area), std::invalid_argument);
}

TEST(Normals, NamesRoundTrip) {
    for (NormalWeighting w : all_weightings) {
        EXPECT_EQ(parse_enum<NormalWeighting>(to_string(w)), w);
    }
    EXPECT_EQ(parse_enum<NormalWeighting>("file"), std::nullopt);
    EXPECT_EQ(std::size(normal_weighting_names), 3u);
}

TEST(Weld, JoinsPositionsWithinTheToleranceOnly) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    // Bounding-box diagonal 10: tolerance 1e-5.
    std::vector<Vec3> p = {{0, 0, 0},       {10, 0, 0},  {0, 0, 4e-6f}, {0, 0, 5e-5f},
                           {10, 0, -3e-6f}, {nan, 0, 0}, {nan, 0, 0},   {0, 0, 0}};
    std::vector<uint32_t> weld = weld_positions(p);
    EXPECT_EQ(weld, (std::vector<uint32_t>{0, 1, 0, 3, 1, 5, 6, 0}));
    // Near-duplicates in random places (so many straddle the welding grid's cells) still weld;
    // box diagonal sqrt(3), tolerance 1.7e-6, offsets up to 1e-6 per axis.
    std::vector<Vec3> q = {{0, 0, 0}, {1, 1, 1}};
    std::mt19937 rng(7);
    auto unit = [&rng] { return static_cast<float>(rng() >> 8) * 0x1p-24f; };
    for (int i = 0; i < 2000; ++i) {
        Vec3 a(0.1f + 0.8f * unit(), 0.1f + 0.8f * unit(), 0.1f + 0.8f * unit());
        Vec3 d = 2e-6f * Vec3(unit(), unit(), unit()) - Vec3(1e-6f);
        q.push_back(a);
        q.push_back(a + d);
    }
    weld = weld_positions(q);
    for (size_t i = 2; i < q.size(); i += 2) {
        EXPECT_EQ(weld[i], i);
        EXPECT_EQ(weld[i + 1], i);
    }
}

TEST(Weld, ABoxTooLargeForFloatWeldsExactDuplicatesOnly) {
    // Corners near +-3e38 (found by fuzz_ply): the diagonal overflows to infinity, and the
    // welding grid's cells with it; exact duplicates still weld, nothing else does, and no
    // NaN reaches an integer conversion (UBSan reported it).
    const float big = 3e38f;
    std::vector<Vec3> p = {{-big, 0, 0}, {big, 0, 0},  {1, 2, 3},
                           {-big, 0, 0}, {1, 2, 3.5f}, {1, 2, 3}};
    EXPECT_EQ(weld_positions(p), (std::vector<uint32_t>{0, 1, 2, 0, 4, 2}));
}

// ---- closed surfaces (the viewer's back-face culling) ----------------------------------------

TEST(ClosedSurface, SpheresAndCubesAreClosedPlanesAreNot) {
    EXPECT_TRUE(is_closed_surface(make_sphere(1.0f, 16, 32)));  // seam and poles welded
    EXPECT_TRUE(is_closed_surface(make_sphere(2.0f, 2, 3)));
    EXPECT_TRUE(is_closed_surface(make_cube()));  // a vertex per face, welded by position
    EXPECT_FALSE(is_closed_surface(make_plane()));
    EXPECT_FALSE(is_closed_surface(Mesh{}));
}

TEST(ClosedSurface, AHoleOrAFlippedTriangleOpensIt) {
    Mesh holed = make_cube();
    holed.indices.resize(holed.indices.size() - 3);  // one triangle less
    EXPECT_FALSE(is_closed_surface(holed));
    Mesh flipped = make_cube();
    std::swap(flipped.indices[0], flipped.indices[1]);  // inconsistent orientation
    EXPECT_FALSE(is_closed_surface(flipped));
    Mesh doubled = make_cube();  // every face twice: edges used twice in one direction
    std::vector<uint32_t> copy = doubled.indices;
    doubled.indices.insert(doubled.indices.end(), copy.begin(), copy.end());
    EXPECT_FALSE(is_closed_surface(doubled));
}
