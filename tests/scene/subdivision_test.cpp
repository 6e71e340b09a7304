#include "scene/subdivision.h"

#include "scene/normals.h"
#include "scene/primitives.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <utility>

using namespace illum;
using namespace illum::scene;

namespace {

constexpr SubdivisionScheme both_schemes[] = {SubdivisionScheme::Midpoint, SubdivisionScheme::Loop};

void expect_vec_near(const Vec3& got, const Vec3& want, float tol) {
    EXPECT_NEAR(got.x, want.x, tol) << to_string(got) << " want " << to_string(want);
    EXPECT_NEAR(got.y, want.y, tol) << to_string(got) << " want " << to_string(want);
    EXPECT_NEAR(got.z, want.z, tol) << to_string(got) << " want " << to_string(want);
}

// The octahedron with vertices on the axes, faces counter-clockwise seen from outside, normals
// the analytic ones of its circumscribed sphere (position / radius).
Mesh octahedron() {
    Mesh m;
    m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    m.normals = m.positions;
    for (uint32_t x : {0u, 1u}) {
        for (uint32_t y : {2u, 3u}) {
            for (uint32_t z : {4u, 5u}) {
                bool positive = ((x == 0) == (y == 2)) == (z == 4);  // sign product +1
                if (positive) {
                    m.indices.insert(m.indices.end(), {x, y, z});
                } else {
                    m.indices.insert(m.indices.end(), {x, z, y});
                }
            }
        }
    }
    return m;
}

// The regular tetrahedron with alternate corners of the cube [-1, 1]^3 (centroid at 0).
Mesh tetrahedron() {
    Mesh m;
    m.positions = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
    m.indices = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};
    return m;
}

// The square [-1, 1]^2 in the xz-plane as a 2 x 2 grid of quads (9 vertices, 8 triangles), each
// quad split along the same diagonal, facing +y. Vertex (i, j) is 3 j + i at (i - 1, 0, j - 1).
Mesh grid_plane() {
    Mesh m;
    for (int j = 0; j < 3; ++j) {
        for (int i = 0; i < 3; ++i) m.positions.emplace_back(i - 1, 0, j - 1);
    }
    m.normals.assign(9, Vec3(0, 1, 0));
    for (uint32_t j = 0; j < 2; ++j) {
        for (uint32_t i = 0; i < 2; ++i) {
            uint32_t a = 3 * j + i, b = a + 1, c = a + 4, d = a + 3;
            // +x then +z: (1,0,0) x (0,0,1) = -y, so go a, d, c (z first) for +y.
            m.indices.insert(m.indices.end(), {a, d, c, a, c, b});
        }
    }
    return m;
}

// Directed edge counts over welded positions: index ids from weld_positions.
std::map<std::pair<uint32_t, uint32_t>, int> directed_edges(const Mesh& m) {
    std::vector<uint32_t> weld = weld_positions(m.positions);
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        for (int k = 0; k < 3; ++k) {
            uint32_t a = weld[m.indices[3 * t + k]], b = weld[m.indices[3 * t + (k + 1) % 3]];
            ++edges[{a, b}];
        }
    }
    return edges;
}

// Closed and consistently oriented: every directed edge once, and its reverse once.
void expect_watertight(const Mesh& m) {
    auto edges = directed_edges(m);
    for (const auto& [e, count] : edges) {
        EXPECT_EQ(count, 1) << "edge " << e.first << "-" << e.second;
        auto reverse = edges.find({e.second, e.first});
        ASSERT_NE(reverse, edges.end()) << "boundary edge " << e.first << "-" << e.second;
        EXPECT_EQ(reverse->second, 1);
    }
}

size_t boundary_edge_count(const Mesh& m) {
    auto edges = directed_edges(m);
    size_t boundary = 0;
    for (const auto& [e, count] : edges) {
        EXPECT_EQ(count, 1) << "edge " << e.first << "-" << e.second;
        if (!edges.contains({e.second, e.first})) ++boundary;
    }
    return boundary;
}

std::pair<double, double> radius_mean_and_relative_deviation(const Mesh& m) {
    double sum = 0.0, sum2 = 0.0;
    for (const Vec3& p : m.positions) {
        double r = glm::length(p);
        sum += r;
        sum2 += r * r;
    }
    double n = static_cast<double>(m.positions.size());
    double mean = sum / n;
    return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean)) / mean};
}

}  // namespace

TEST(Subdivision, EachLevelQuadruplesTheTriangles) {
    for (SubdivisionScheme s : both_schemes) {
        for (int levels = 0; levels <= 3; ++levels) {
            size_t factor = size_t{1} << (2 * levels);
            EXPECT_EQ(subdivide(octahedron(), s, levels).triangle_count(), 8 * factor);
            EXPECT_EQ(subdivide(make_cube(), s, levels).triangle_count(), 12 * factor);
            EXPECT_EQ(subdivide(grid_plane(), s, levels).triangle_count(), 8 * factor);
        }
        // The octahedron: V + E new vertices per level (6, 12 edges -> 18; 48 edges -> 66).
        EXPECT_EQ(subdivide(octahedron(), s, 1).vertex_count(), 18u);
        EXPECT_EQ(subdivide(octahedron(), s, 2).vertex_count(), 66u);
    }
}

TEST(Subdivision, ZeroLevelsIsACopyAndNegativeLevelsThrow) {
    Mesh m = octahedron();
    Mesh same = subdivide(m, SubdivisionScheme::Loop, 0);
    EXPECT_EQ(same.positions, m.positions);
    EXPECT_EQ(same.normals, m.normals);
    EXPECT_EQ(same.indices, m.indices);
    EXPECT_THROW(subdivide(m, SubdivisionScheme::Midpoint, -1), std::invalid_argument);
    m.indices.push_back(17);
    m.indices.insert(m.indices.end(), {0, 1});
    EXPECT_THROW(subdivide(m, SubdivisionScheme::Midpoint, 1), std::invalid_argument);
}

TEST(Midpoint, KeepsOldVerticesAndPutsNewOnesAtEdgeMidpointsWithInterpolatedNormals) {
    Mesh m = make_sphere(1.0f, 4, 8);
    Mesh out = subdivide(m, SubdivisionScheme::Midpoint, 1);
    for (size_t i = 0; i < m.vertex_count(); ++i) {
        EXPECT_EQ(out.positions[i], m.positions[i]);
        EXPECT_EQ(out.normals[i], m.normals[i]);
    }
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        const uint32_t* parent = &m.indices[3 * t];
        const uint32_t* child = &out.indices[12 * t];
        // (a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)
        EXPECT_EQ(child[0], parent[0]);
        EXPECT_EQ(child[4], parent[1]);
        EXPECT_EQ(child[8], parent[2]);
        uint32_t edge_vertex[3] = {child[1], child[5], child[2]};  // ab, bc, ca
        for (int k = 0; k < 3; ++k) {
            uint32_t a = parent[k], b = parent[(k + 1) % 3], mid = edge_vertex[k];
            EXPECT_GE(mid, m.vertex_count());
            EXPECT_EQ(out.positions[mid], 0.5f * (m.positions[a] + m.positions[b]));
            expect_vec_near(out.normals[mid], glm::normalize(m.normals[a] + m.normals[b]), 1e-6f);
        }
        // Coplanar children facing as their parent.
        for (int c = 0; c < 4; ++c) {
            expect_vec_near(out.face_normal(4 * t + c), m.face_normal(t), 1e-5f);
        }
    }
}

TEST(Midpoint, RecoversTheHighlightGouraudMissesBetweenVertices) {
    // The octahedron's vertex normals are the axes; a highlight centred on a face (h along
    // (1,1,1)) is missed by Gouraud shading, whose best vertex sees n.h = 1/sqrt(3). Interpolated
    // normals at the midpoints bisect the axes and the vertices near the face centre see more.
    const Vec3 h = glm::normalize(Vec3(1, 1, 1));
    auto best = [&](const Mesh& m) {
        float b = 0.0f;
        for (const Vec3& n : m.normals) b = std::max(b, glm::dot(n, h));
        return b;
    };
    Mesh m = octahedron();
    EXPECT_NEAR(best(m), 1.0f / std::sqrt(3.0f), 1e-6f);
    EXPECT_NEAR(best(subdivide(m, SubdivisionScheme::Midpoint, 1)), 2.0f / std::sqrt(6.0f), 1e-6f);
    float previous = 0.0f;
    for (int levels = 1; levels <= 4; ++levels) {
        float b = best(subdivide(m, SubdivisionScheme::Midpoint, levels));
        EXPECT_GT(b, previous);
        previous = b;
    }
    EXPECT_GT(previous, 0.99f);
    // Positions never move: every vertex stays on the octahedron |x| + |y| + |z| = 1.
    for (const Vec3& p : subdivide(m, SubdivisionScheme::Midpoint, 3).positions) {
        EXPECT_NEAR(std::abs(p.x) + std::abs(p.y) + std::abs(p.z), 1.0f, 1e-6f);
    }
}

TEST(Midpoint, MeshWithoutNormalsGetsSmoothNormalsFirst) {
    Mesh m = octahedron();
    m.normals.clear();
    Mesh out = subdivide(m, SubdivisionScheme::Midpoint, 1);
    ASSERT_EQ(out.normals.size(), out.positions.size());
    // By symmetry the computed normals at the octahedron's vertices are the axes.
    for (size_t i = 0; i < 6; ++i) expect_vec_near(out.normals[i], m.positions[i], 1e-6f);
}

TEST(Loop, OctahedronLevelOneMatchesTheMasks) {
    // Even vertex of valence 4: beta = 3/32, (1 - 4 beta) v + beta (sum of neighbours = 0).
    // Odd vertex on (x, y): 3/8 (x + y) + 1/8 (z - z) = (3/8, 3/8, 0).
    Mesh out = subdivide(octahedron(), SubdivisionScheme::Loop, 1);
    for (size_t i = 0; i < 6; ++i) {
        expect_vec_near(out.positions[i], 0.625f * octahedron().positions[i], 1e-7f);
    }
    for (size_t i = 6; i < out.vertex_count(); ++i) {
        Vec3 a = glm::abs(out.positions[i]);
        float nonzero[2];
        int k = 0;
        for (int c = 0; c < 3; ++c) {
            if (a[c] != 0.0f) {
                ASSERT_LT(k, 2) << to_string(out.positions[i]);
                nonzero[k++] = a[c];
            }
        }
        ASSERT_EQ(k, 2);
        EXPECT_FLOAT_EQ(nonzero[0], 0.375f);
        EXPECT_FLOAT_EQ(nonzero[1], 0.375f);
    }
}

TEST(Loop, TetrahedronValenceThreeUsesBetaThreeSixteenths) {
    // Even: (1 - 3 * 3/16) v + 3/16 (sum of the other three = -v) = v / 4.
    // Odd: 3/8 (a + b) + 1/8 (c + d) with c + d = -(a + b): (a + b) / 4.
    Mesh t = tetrahedron();
    Mesh out = subdivide(t, SubdivisionScheme::Loop, 1);
    for (size_t i = 0; i < 4; ++i) expect_vec_near(out.positions[i], 0.25f * t.positions[i], 1e-7f);
    for (size_t tri = 0; tri < t.triangle_count(); ++tri) {
        for (int k = 0; k < 3; ++k) {
            uint32_t a = t.indices[3 * tri + k], b = t.indices[3 * tri + (k + 1) % 3];
            uint32_t mid = out.indices[12 * tri + (k == 0 ? 1 : k == 1 ? 5 : 2)];
            expect_vec_near(out.positions[mid], 0.25f * (t.positions[a] + t.positions[b]), 1e-7f);
        }
    }
}

TEST(Loop, OctahedronApproachesARoundSurface) {
    // Loop's limit surface of the octahedron is smooth but not a sphere: with these masks the
    // six valence-4 vertices converge to the limit position (1 - n chi) v + chi sum(neighbours),
    // chi = 1 / (n + 3 / (8 beta)) = 1/8, i.e. v / 2, a radius 0.5 against about 0.445 on
    // average (12.7 % out, 5 % RMS). So we check convergence, not exact roundness.
    auto max_over_min_radius = [](const Mesh& m) {
        float lo = std::numeric_limits<float>::infinity(), hi = 0.0f;
        auto add = [&](Vec3 p) {
            lo = std::min(lo, glm::length(p));
            hi = std::max(hi, glm::length(p));
        };
        for (const Vec3& p : m.positions) add(p);
        for (size_t t = 0; t < m.triangle_count(); ++t) {
            add((m.positions[m.indices[3 * t]] + m.positions[m.indices[3 * t + 1]] +
                 m.positions[m.indices[3 * t + 2]]) /
                3.0f);
        }
        return hi / lo;
    };
    // Level 0: vertices at radius 1, face centres at 1 / sqrt(3).
    float previous_ratio = max_over_min_radius(octahedron());
    EXPECT_NEAR(previous_ratio, std::sqrt(3.0f), 1e-5f);
    double previous_deviation = 1.0;
    for (int levels = 1; levels <= 4; ++levels) {
        SCOPED_TRACE("level " + std::to_string(levels));
        Mesh m = subdivide(octahedron(), SubdivisionScheme::Loop, levels);
        float ratio = max_over_min_radius(m);
        EXPECT_LT(ratio, previous_ratio);
        previous_ratio = ratio;
        auto [mean, deviation] = radius_mean_and_relative_deviation(m);
        EXPECT_LT(deviation, previous_deviation);
        previous_deviation = deviation;
        // The old vertices, by symmetry always r v with neighbours summing to 0 and the edge
        // vertices next to them at 3/8 r (v + v') + 1/8 r' (...): r_L = 1/2 + 1/2^(2 L + 1).
        for (size_t v = 0; v < 6; ++v) {
            EXPECT_FLOAT_EQ(glm::length(m.positions[v]),
                            0.5f + std::ldexp(1.0f, -(2 * levels + 1)));
        }
        if (levels == 4) {
            EXPECT_LT(ratio, 1.21f);      // 1.2063 measured; the limit is about 1.203
            EXPECT_LT(deviation, 0.051);  // 0.0504 measured
        }
    }
}

TEST(Subdivision, ClosedMeshesStayWatertightAndKeepTheirWinding) {
    for (SubdivisionScheme s : both_schemes) {
        SCOPED_TRACE(to_string(s));
        for (int levels = 1; levels <= 3; ++levels) {
            for (const Mesh& input :
                 {octahedron(), tetrahedron(), make_cube(), make_sphere(1.0f, 6, 12)}) {
                Mesh m = subdivide(input, s, levels);
                expect_watertight(m);
                // All four are convex around the origin: every face and vertex normal points out.
                for (size_t t = 0; t < m.triangle_count(); ++t) {
                    Vec3 centroid =
                        (m.positions[m.indices[3 * t]] + m.positions[m.indices[3 * t + 1]] +
                         m.positions[m.indices[3 * t + 2]]) /
                        3.0f;
                    EXPECT_GT(glm::dot(m.face_normal(t), centroid), 0.0f) << "triangle " << t;
                }
                ASSERT_EQ(m.normals.size(), m.positions.size());
                for (size_t v = 0; v < m.vertex_count(); ++v) {
                    EXPECT_NEAR(glm::length(m.normals[v]), 1.0f, 1e-5f);
                    EXPECT_GT(glm::dot(m.normals[v], m.positions[v]), 0.0f);
                }
            }
        }
    }
}

TEST(Loop, SeamDuplicatesStayTogether) {
    // make_sphere duplicates its seam and poles (and sin(2 pi) != 0 in float, so the seam copies
    // differ by round-off). Loop works on the welded surface: the copies land on one point.
    const int stacks = 6, slices = 12;
    Mesh m = subdivide(make_sphere(1.0f, stacks, slices), SubdivisionScheme::Loop, 2);
    for (int ring = 0; ring <= stacks; ++ring) {
        size_t a = static_cast<size_t>(ring * (slices + 1));
        EXPECT_EQ(m.positions[a], m.positions[a + slices]) << "ring " << ring;
    }
    auto [mean, deviation] = radius_mean_and_relative_deviation(m);
    EXPECT_LT(deviation, 0.02);
}

TEST(Subdivision, OpenMeshBoundaryEdgesStayBoundary) {
    for (SubdivisionScheme s : both_schemes) {
        SCOPED_TRACE(to_string(s));
        for (int levels = 0; levels <= 3; ++levels) {
            Mesh m = subdivide(grid_plane(), s, levels);
            // 8 boundary edges, each split in two per level.
            EXPECT_EQ(boundary_edge_count(m), size_t{8} << levels);
            for (const Vec3& p : m.positions) EXPECT_EQ(p.y, 0.0f);
            for (const Vec3& n : m.normals) expect_vec_near(n, Vec3(0, 1, 0), 1e-6f);
            for (size_t t = 0; t < m.triangle_count(); ++t) {
                EXPECT_GT(m.face_normal(t).y, 0.0f);
            }
        }
    }
    // Loop level 1 on the grid: boundary edge midpoints exactly halfway; a straight boundary's
    // vertex stays (3/4 v + 1/8 of its two neighbours); a corner is cut to 3/4 c + 1/8 (b0 + b1);
    // the centre (valence 6, neighbours in opposite pairs) stays.
    Mesh g = grid_plane();
    Mesh out = subdivide(g, SubdivisionScheme::Loop, 1);
    EXPECT_EQ(out.positions[1], g.positions[1]);
    EXPECT_EQ(out.positions[3], g.positions[3]);
    EXPECT_EQ(out.positions[4], g.positions[4]);
    EXPECT_EQ(out.positions[0], Vec3(-0.875f, 0.0f, -0.875f));
    EXPECT_EQ(out.positions[8], Vec3(0.875f, 0.0f, 0.875f));
    // The first triangle (0, 3, 4): its edge 0-3 lies on the boundary x = -1.
    uint32_t mid03 = out.indices[1];
    EXPECT_EQ(out.positions[mid03], Vec3(-1.0f, 0.0f, -0.5f));
}

TEST(Loop, NonManifoldEdgeThrowsButMidpointCopes) {
    // Three triangles on the edge 0-1.
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
    m.indices = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    try {
        subdivide(m, SubdivisionScheme::Loop, 1);
        FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(),
                     "Loop subdivision needs a manifold mesh: the edge between vertices 0 and 1 "
                     "is shared by 3 triangles (at most 2 allowed)");
    }
    EXPECT_EQ(subdivide(m, SubdivisionScheme::Midpoint, 1).triangle_count(), 12u);

    Mesh degenerate = tetrahedron();
    degenerate.indices.insert(degenerate.indices.end(), {0, 0, 1});
    EXPECT_THROW(subdivide(degenerate, SubdivisionScheme::Loop, 1), std::invalid_argument);
}

TEST(Subdivision, TextureCoordinatesAreInterpolatedAtEdgeMidpoints) {
    for (auto scheme : {SubdivisionScheme::Midpoint, SubdivisionScheme::Loop}) {
        Mesh m = make_sphere(1.0f, 6, 12);  // closed (Loop needs a manifold), with a uv seam
        Mesh out = subdivide(m, scheme, 1);
        ASSERT_EQ(out.uvs.size(), out.positions.size()) << to_string(scheme);
        for (size_t v = 0; v < m.uvs.size(); ++v) EXPECT_EQ(out.uvs[v], m.uvs[v]);
        // Each child triangle (a, ab, ca) of parent (a, b, c): ab's uv is the mean of a's and b's.
        for (size_t t = 0; t < m.triangle_count(); ++t) {
            uint32_t a = m.indices[3 * t], b = m.indices[3 * t + 1], c = m.indices[3 * t + 2];
            uint32_t ab = out.indices[12 * t + 1], ca = out.indices[12 * t + 2];
            uint32_t bc = out.indices[12 * t + 5];
            EXPECT_EQ(out.uvs[ab], 0.5f * (m.uvs[a] + m.uvs[b]));
            EXPECT_EQ(out.uvs[bc], 0.5f * (m.uvs[b] + m.uvs[c]));
            EXPECT_EQ(out.uvs[ca], 0.5f * (m.uvs[c] + m.uvs[a]));
        }
    }
    Mesh bad = make_plane();
    bad.uvs.pop_back();
    EXPECT_THROW(subdivide(bad, SubdivisionScheme::Midpoint, 1), std::invalid_argument);
}

TEST(Subdivision, NamesRoundTrip) {
    for (SubdivisionScheme s : both_schemes) {
        EXPECT_EQ(parse_enum<SubdivisionScheme>(to_string(s)), s);
    }
    EXPECT_EQ(parse_enum<SubdivisionScheme>("catmull-clark"), std::nullopt);
}
