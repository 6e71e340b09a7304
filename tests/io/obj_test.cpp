// io::read_obj, illum's own OBJ/MTL reader (through io::import_mesh, which dispatches .obj to
// it): small files written here, checked value for value; smoothing groups; the MTL keys and
// the illum table; every error with its path and line; and the OBJ files of Debian's
// assimp-testmodels against assimp's reading of them.
#include "io/obj.h"

#include "core/error.h"
#include "io/mesh_import.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace illum::io {
namespace {

namespace fs = std::filesystem;

const fs::path out_dir = fs::path(ILLUM_TEST_OUTPUT_DIR) / "obj";

fs::path write_file(const std::string& name, const std::string& text) {
    fs::path path = out_dir / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

ImportedMesh load(const std::string& name, const std::string& text,
                  const MeshImportOptions& options = {}) {
    return import_mesh(write_file(name, text), options);
}

/// The IoError message of importing the file, or "" when it imports.
std::string error_of(const std::string& name, const std::string& text) {
    try {
        load(name, text);
    } catch (const IoError& e) {
        return e.what();
    }
    return "";
}

/// `OBJ file "path": line N: message` for the file `name`.
std::string obj_message(const std::string& name, int line, const std::string& message) {
    return fmt::format("OBJ file \"{}\": line {}: {}", (out_dir / name).string(), line, message);
}

bool near(Vec3 a, Vec3 b, float eps = 1e-6f) { return glm::length(a - b) <= eps; }

/// The positions of the mesh's triangles, corner by corner.
std::vector<Vec3> corners(const scene::Mesh& m) {
    std::vector<Vec3> out;
    for (uint32_t i : m.indices) out.push_back(m.positions[i]);
    return out;
}

const scene::Material& material_named(const ImportedMesh& m, const std::string& name) {
    for (const scene::Material& mat : m.materials) {
        if (mat.name == name) return mat;
    }
    ADD_FAILURE() << "no material " << name;
    static const scene::Material none;
    return none;
}

bool has_warning(const ImportedMesh& m, const std::string& part) {
    for (const std::string& w : m.warnings) {
        if (w.find(part) != std::string::npos) return true;
    }
    return false;
}

std::string all_warnings(const ImportedMesh& m) {
    std::string out;
    for (const std::string& w : m.warnings) out += w + "\n";
    return out;
}

// ---- Geometry -----------------------------------------------------------------------------

TEST(Obj, EveryIndexFormAndNegativeIndices) {
    ImportedMesh m = load("forms.obj",
                          "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                          "vt 0.25 0.5\nvt 0.75 0.5\nvt 0.25 1\n"
                          "vn 0 0 1\nvn 0 0.5 2\n"
                          "f 1 2 3\n"
                          "f 1/1 2/2 3/3\n"
                          "f 1//2 2//2 3//2\n"
                          "f 1/1/1 2/2/1 3/3/2\n"
                          "f -3/-3/-2 -2/-2/-2 -1/-1/-1\n");
    EXPECT_EQ(m.format, "Wavefront Object (illum)");
    ASSERT_EQ(m.mesh.triangle_count(), 5u);
    ASSERT_EQ(m.mesh.uvs.size(), m.mesh.positions.size());
    const Vec3 p[] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const Vec2 uv[] = {{0.25f, 0.5f}, {0.75f, 0.5f}, {0.25f, 1}};
    for (size_t c = 0; c < 15; ++c) {
        uint32_t i = m.mesh.indices[c];
        EXPECT_EQ(m.mesh.positions[i], p[c % 3]) << c;
        // Faces without vt get (0, 0) where other faces have them.
        bool with_uv = c / 3 == 1 || c / 3 >= 3;
        EXPECT_EQ(m.mesh.uvs[i], with_uv ? uv[c % 3] : Vec2(0.0f)) << c;
    }
    auto normal = [&](size_t c) { return m.mesh.normals[m.mesh.indices[c]]; };
    for (size_t c : {0, 1, 2, 3, 4, 5}) EXPECT_TRUE(near(normal(c), {0, 0, 1})) << c;  // computed
    for (size_t c : {6, 7, 8}) EXPECT_EQ(normal(c), Vec3(0, 0.5f, 2)) << c;  // kept as written
    EXPECT_EQ(normal(9), Vec3(0, 0, 1));
    EXPECT_EQ(normal(11), Vec3(0, 0.5f, 2));
    // -3/-3/-2 is 1/1/1, ... -1/-1/-1 is 3/3/2: the same triples as the face before.
    for (size_t k = 0; k < 3; ++k) EXPECT_EQ(m.mesh.indices[12 + k], m.mesh.indices[9 + k]);
    EXPECT_EQ(m.mesh.vertex_count(), 12u);  // distinct (v, vt, vn) triples
    EXPECT_FALSE(m.material.has_value());
    EXPECT_TRUE(m.triangle_material.empty());  // no materials in the file
    EXPECT_EQ(m.materials.size(), 1u);
    EXPECT_TRUE(m.warnings.empty()) << all_warnings(m);
}

TEST(Obj, PolygonsAreFansKeepingTheirOrientation) {
    ImportedMesh m =
        load("pentagon.obj", "v 0 0 0\nv 2 0 0\nv 3 2 0\nv 1 3 0\nv -1 2 0\nf 1 2 3 4 5\n");
    ASSERT_EQ(m.mesh.triangle_count(), 3u);
    const Vec3 v[] = {{0, 0, 0}, {2, 0, 0}, {3, 2, 0}, {1, 3, 0}, {-1, 2, 0}};
    EXPECT_EQ(corners(m.mesh),
              (std::vector<Vec3>{v[0], v[1], v[2], v[0], v[2], v[3], v[0], v[3], v[4]}));
    for (size_t t = 0; t < 3; ++t) EXPECT_EQ(m.mesh.face_normal(t), Vec3(0, 0, 1));
    EXPECT_EQ(m.mesh.vertex_count(), 5u);
    EXPECT_FALSE(m.mesh.has_uvs());
}

TEST(Obj, VerticesAreJoinedByIndexTriple) {
    // Two faces on a seam: position 2 and 3 with different texture coordinates on each side.
    ImportedMesh m = load("seam.obj",
                          "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
                          "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0 0\nvt 0 1\n"
                          "s 1\n"
                          "f 1/1 2/2 3/3 4/4\n"
                          "f 2/5 5/2 6/3 3/6\n");
    ASSERT_EQ(m.mesh.triangle_count(), 4u);
    // 4 + 4 triples; positions 2 and 3 appear with two coordinates each.
    EXPECT_EQ(m.mesh.vertex_count(), 8u);
    EXPECT_NE(m.mesh.indices[1], m.mesh.indices[6]);  // 2/2 vs 2/5: kept apart
    EXPECT_EQ(m.mesh.indices[0], m.mesh.indices[3]);  // 1/1 used twice: one vertex
    // The split corners still share the smooth normal (positions are welded for normals).
    EXPECT_EQ(m.mesh.normals[m.mesh.indices[1]], m.mesh.normals[m.mesh.indices[6]]);
    EXPECT_EQ(m.mesh.uvs[m.mesh.indices[6]], Vec2(0, 0));
    EXPECT_EQ(m.mesh.uvs[m.mesh.indices[1]], Vec2(1, 0));
    // Equal values under different indices are different vertices (joined by index only).
    ImportedMesh twice =
        load("twice.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 0\ns 1\nf 1 2 3\nf 4 2 3\n");
    EXPECT_EQ(twice.mesh.vertex_count(), 4u);
    EXPECT_EQ(twice.degenerate_triangles, 0u);
}

TEST(Obj, ForwardReferencesAndTheWCoordinate) {
    // Faces may come before the values they use; w divides x y z.
    ImportedMesh m = load("forward.obj", "f 1 2 3\nv 0 0 0 2\nv 4 0 0 2\nv 0 2 0 0.5\n");
    ASSERT_EQ(m.mesh.triangle_count(), 1u);
    EXPECT_EQ(corners(m.mesh), (std::vector<Vec3>{{0, 0, 0}, {2, 0, 0}, {0, 4, 0}}));
    // w = 0 is not divided by (a warning); vertex colours are read past.
    ImportedMesh zero =
        load("w0.obj", "v 0 0 0 0\nv 1 0 0 1 0.5 0.5\nv 0 1 0 0.5 0.5 0.5\nf 1 2 3\n");
    EXPECT_TRUE(has_warning(zero, "1 vertex with w = 0 read as x y z, the first at line 1"))
        << all_warnings(zero);
    EXPECT_EQ(corners(zero.mesh), (std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
}

TEST(Obj, DegenerateTrianglesAreDroppedAndCounted) {
    ImportedMesh m = load("degenerate.obj",
                          "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\n"
                          "f 1 2 2\nf 1 2 4\nf 2 1 3\nf 1 2 3 4\n");
    // f 1 2 3 4 -> (1 2 3) kept, (1 3 4) kept: 4 is not on line 1-3.
    EXPECT_EQ(m.degenerate_triangles, 2u);
    ASSERT_EQ(m.mesh.triangle_count(), 3u);
    EXPECT_EQ(m.mesh.positions[m.mesh.indices[0]], Vec3(1, 0, 0));
    EXPECT_EQ(error_of("all_degenerate.obj", "v 0 0 0\nv 1 0 0\nf 1 2 2\n"),
              "mesh file \"" + (out_dir / "all_degenerate.obj").string() +
                  "\" has no triangles (1 degenerate triangle dropped)");
}

TEST(Obj, LineContinuationCrlfTabsAndComments) {
    std::string text =
        "# a comment\r\n"
        "v 0 0 0\r\n"
        "v\t1 \\\r\n"
        "  0 0   # trailing comment\r\n"
        "\tv 0 1 0\r\n"
        "\r\n"
        "mtllib crlf.mtl\r\n"
        "usemtl red\r\n"
        "f 1 \\\r\n"
        "2 \\  \r\n"
        "3\r\n"
        "f 1 2 x\r\n";
    write_file("crlf.mtl", "newmtl red\r\nKd 1 0 0\r\n");
    // The error names the line where the statement starts, counting continued lines.
    EXPECT_EQ(error_of("crlf.obj", text), obj_message("crlf.obj", 12,
                                                      "f: \"x\" is not a valid corner (v, v/vt, "
                                                      "v//vn or v/vt/vn, whole numbers)"));
    text.resize(text.size() - std::string("f 1 2 x\r\n").size());
    ImportedMesh m = load("crlf.obj", text);
    ASSERT_EQ(m.mesh.triangle_count(), 1u);
    EXPECT_EQ(corners(m.mesh), (std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
    ASSERT_TRUE(m.material.has_value());
    EXPECT_EQ(m.material->name, "red");  // no "\r" in the names
    EXPECT_EQ(m.material->diffuse, Color(1, 0, 0));
    EXPECT_TRUE(m.warnings.empty()) << all_warnings(m);
}

TEST(Obj, UppercaseExtensionUsesIllumsReader) {
    ImportedMesh m = load("UPPER.OBJ", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_EQ(m.format, "Wavefront Object (illum)");
}

TEST(Obj, UnknownStatementsAndShortFacesAreOneWarningEach) {
    ImportedMesh m = load("unknown.obj",
                          "v 0 0 0\nv 1 0 0\nv 0 1 0\nvp 0.5\ncstype bezier\nvp 0.25\n"
                          "l 1 2\np 1\nf 1 2\nf\nf 1 2 3\n");
    ASSERT_EQ(m.warnings.size(), 2u) << all_warnings(m);
    EXPECT_EQ(m.warnings[0],
              "3 lines with statements illum does not read (vp, cstype) ignored, the first at "
              "line 4");
    EXPECT_EQ(m.warnings[1], "2 faces with fewer than 3 vertices skipped, the first at line 9");
    EXPECT_EQ(m.mesh.triangle_count(), 1u);
}

// ---- Normals and smoothing groups ---------------------------------------------------------

/// A unit cube as 8 positions and 6 quads, counter-clockwise from outside, each quad written
/// from a corner with x + y + z even: then both triangles of every quad meet at the even
/// corners and one at the odd ones, so the average of the triangles' normals at each corner
/// weighs the three faces equally (along the diagonal). `before_face(i)` is written before
/// face i.
template <class BeforeFace>
std::string cube(BeforeFace&& before_face) {
    std::string text;
    for (int i = 0; i < 8; ++i)
        text += fmt::format("v {} {} {}\n", i & 1, (i >> 1) & 1, (i >> 2) & 1);
    int face = 0;
    for (int axis = 0; axis < 3; ++axis) {
        for (int side = 0; side < 2; ++side) {
            int b = (axis + 1) % 3, c = (axis + 2) % 3;
            std::vector<int> quad;
            for (auto [u, w] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
                quad.push_back(side << axis | u << b | w << c);
            }
            if (side == 0) std::reverse(quad.begin(), quad.end());  // facing -axis
            auto parity = [](int i) { return ((i & 1) + ((i >> 1) & 1) + ((i >> 2) & 1)) % 2; };
            if (parity(quad[0]) != 0) std::rotate(quad.begin(), quad.begin() + 1, quad.end());
            text += before_face(face++);
            text +=
                fmt::format("f {} {} {} {}\n", quad[0] + 1, quad[1] + 1, quad[2] + 1, quad[3] + 1);
        }
    }
    return text;
}

TEST(ObjSmoothing, OneGroupSmoothsTheCube) {
    for (const char* s : {"s 1\n", "s 7\n"}) {
        SCOPED_TRACE(s);
        ImportedMesh m = load("cube_s1.obj", s + cube([](int) { return ""; }));
        ASSERT_EQ(m.mesh.triangle_count(), 12u);
        ASSERT_EQ(m.mesh.vertex_count(), 8u);
        for (size_t v = 0; v < 8; ++v) {
            Vec3 diagonal = glm::normalize(2.0f * m.mesh.positions[v] - Vec3(1.0f));
            EXPECT_TRUE(near(m.mesh.normals[v], diagonal)) << to_string(m.mesh.normals[v]);
        }
    }
}

TEST(ObjSmoothing, OffGivesFaceNormals) {
    // Without any s line the faces are flat too, as Blender's importer and tinyobjloader read
    // them (a box written as one object keeps its edges).
    for (const char* s : {"s off\n", "s 0\n", ""}) {
        SCOPED_TRACE(s);
        ImportedMesh m = load("cube_off.obj", s + cube([](int) { return ""; }));
        ASSERT_EQ(m.mesh.triangle_count(), 12u);
        EXPECT_EQ(m.mesh.vertex_count(), 24u);  // a face's two triangles share its corners
        for (size_t t = 0; t < 12; ++t) {
            for (size_t k = 0; k < 3; ++k) {
                EXPECT_TRUE(near(m.mesh.normals[m.mesh.indices[3 * t + k]], m.mesh.face_normal(t)))
                    << t;
            }
        }
    }
}

TEST(ObjSmoothing, ACornellBoxInOneObjectKeepsItsEdges) {
    // examples/cornell/white.obj names each wall and box face with `o`; the same faces in one
    // object, as a user's export often has them (no `s` lines, no `vn`), must shade the same:
    // each face flat, as Blender (whose Cycles render is tests/data/cornell's reference) reads
    // it. Smoothing the whole object had tilted the floor's normals by up to 18 degrees.
    std::ifstream in(fs::path(ILLUM_SOURCE_DIR) / "examples/cornell/white.obj");
    std::string line, one_object;
    while (std::getline(in, line))
        if (line.rfind("o ", 0) != 0) one_object += line + "\n";
    const ImportedMesh per_object =
        import_mesh(fs::path(ILLUM_SOURCE_DIR) / "examples/cornell/white.obj");
    const ImportedMesh merged = load("white_one_object.obj", one_object);
    ASSERT_EQ(merged.mesh.triangle_count(), per_object.mesh.triangle_count());
    for (size_t t = 0; t < merged.mesh.triangle_count(); ++t) {
        const Vec3 face = merged.mesh.face_normal(t);
        for (size_t k = 0; k < 3; ++k) {
            const Vec3 n = merged.mesh.normals[merged.mesh.indices[3 * t + k]];
            EXPECT_TRUE(near(n, face, 1e-5f)) << "triangle " << t;
            EXPECT_TRUE(near(n, per_object.mesh.normals[per_object.mesh.indices[3 * t + k]], 1e-5f))
                << "triangle " << t;
        }
    }
}

TEST(ObjSmoothing, GroupsSplitNormalsAtTheirBorder) {
    // Two quads folded along the edge x = 1 (vertices 2 and 3): a floor and a wall.
    const std::string values = "v 0 0 0\nv 1 0 0\nv 1 0 -1\nv 0 0 -1\nv 1 1 0\nv 1 1 -1\n";
    const std::string floor = "f 1 2 3 4\n", wall = "f 2 5 6 3\n";
    ImportedMesh split = load("fold2.obj", values + "s 1\n" + floor + "s 2\n" + wall);
    EXPECT_EQ(split.mesh.vertex_count(), 8u);  // the edge's two vertices, once per group
    for (size_t c = 0; c < 6; ++c) {
        EXPECT_TRUE(near(split.mesh.normals[split.mesh.indices[c]], {0, 1, 0}));
        EXPECT_TRUE(near(split.mesh.normals[split.mesh.indices[6 + c]], {-1, 0, 0}));
    }
    ImportedMesh joined = load("fold1.obj", values + "s 1\n" + floor + wall);
    EXPECT_EQ(joined.mesh.vertex_count(), 6u);
    // On the edge the average of the unit normals of the triangles there: at (1, 0, 0) one
    // of the floor's and both of the wall's, at (1, 0, -1) both of the floor's and one.
    for (size_t c = 0; c < 12; ++c) {
        Vec3 p = joined.mesh.positions[joined.mesh.indices[c]];
        Vec3 n = joined.mesh.normals[joined.mesh.indices[c]];
        if (p == Vec3(1, 0, 0)) {
            EXPECT_TRUE(near(n, glm::normalize(Vec3(-2, 1, 0))));
        } else if (p == Vec3(1, 0, -1)) {
            EXPECT_TRUE(near(n, glm::normalize(Vec3(-1, 2, 0))));
        }
    }
}

TEST(ObjSmoothing, AlternatingGroups) {
    // Faces of the cube alternately in groups 1 and 2: -x, -y, -z in one, +x, +y, +z in the
    // other. Six corners meet faces of both groups and split in two; (0, 0, 0) and (1, 1, 1)
    // meet one group's faces only.
    ImportedMesh m = load("cube_alternating.obj",
                          cube([](int face) { return face % 2 == 0 ? "s 1\n" : "s 2\n"; }));
    ASSERT_EQ(m.mesh.triangle_count(), 12u);
    EXPECT_EQ(m.mesh.vertex_count(), 14u);
    // Faces 0 2 4 are -x -y -z; a vertex's normal is the average of its group's faces there.
    for (size_t t = 0; t < 12; ++t) {
        bool negative = (t / 2) % 2 == 0;
        for (size_t k = 0; k < 3; ++k) {
            uint32_t v = m.mesh.indices[3 * t + k];
            Vec3 p = m.mesh.positions[v];
            Vec3 expected(0.0f);
            for (int axis = 0; axis < 3; ++axis) {
                if (negative && p[axis] == 0) expected[axis] = -1;
                if (!negative && p[axis] == 1) expected[axis] = 1;
            }
            EXPECT_TRUE(near(m.mesh.normals[v], glm::normalize(expected)))
                << t << " " << to_string(m.mesh.normals[v]);
        }
    }
    // The same numbers in another object are another group: objects never share.
    ImportedMesh objects = load("objects.obj",
                                "v 0 0 0\nv 1 0 0\nv 1 0 -1\nv 0 0 -1\nv 1 1 0\nv 1 1 -1\n"
                                "o floor\ns 1\nf 1 2 3 4\no wall\ns 1\nf 2 5 6 3\n");
    EXPECT_EQ(objects.mesh.vertex_count(), 8u);
    for (size_t c = 0; c < 6; ++c) {
        EXPECT_TRUE(near(objects.mesh.normals[objects.mesh.indices[c]], {0, 1, 0}));
    }
}

TEST(ObjSmoothing, FileNormalsAreKeptBesideComputedOnes) {
    // The floor has vn (not unit length: kept as written); the wall has none and gets its own
    // face normal, the floor's faces not counted (they need nothing computed).
    ImportedMesh m = load("mixed.obj",
                          "v 0 0 0\nv 1 0 0\nv 1 0 -1\nv 0 0 -1\nv 1 1 0\nv 1 1 -1\nvn 0 2 0\n"
                          "s 1\nf 1//1 2//1 3//1 4//1\nf 2 5 6 3\n");
    EXPECT_EQ(m.mesh.vertex_count(), 8u);
    for (size_t c = 0; c < 6; ++c) {
        EXPECT_EQ(m.mesh.normals[m.mesh.indices[c]], Vec3(0, 2, 0));
        EXPECT_TRUE(near(m.mesh.normals[m.mesh.indices[6 + c]], {-1, 0, 0}));
    }
    // Smoothing groups split the computed ones also when some faces have vn.
    ImportedMesh split = load("mixed_split.obj",
                              "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 1 1 1\n"
                              "f 1//1 2//1 3//1\ns 1\nf 1 2 4\ns 2\nf 1 4 3\n");
    // 3 with vn; 1, 2, 4, 3 without, and 1 and 4 once more for group 2.
    EXPECT_EQ(split.mesh.vertex_count(), 9u);
    EXPECT_TRUE(near(split.mesh.normals[split.mesh.indices[3]], {0, -1, 0}));
    EXPECT_TRUE(near(split.mesh.normals[split.mesh.indices[6]], {-1, 0, 0}));
}

// ---- Parts --------------------------------------------------------------------------------

TEST(ObjParts, OnePartPerNameAndMaterialInOrder) {
    write_file("parts.mtl", "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n");
    const std::string text =
        "mtllib parts.mtl\n"
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
        "f 1 2 3\n"  // no name, no material yet
        "g left\nusemtl red\nf 1 2 3\nusemtl blue\nf 2 4 3\n"
        "g right\nf 2 4 3\n"              // blue carries over
        "g left\nusemtl red\nf 1 2 4\n";  // back to (left, red)
    MeshImportOptions both;
    both.parts = true;
    ImportedMesh m = load("parts.obj", text, both);
    ASSERT_EQ(m.parts.size(), 4u);
    const char* names[] = {"parts", "left/left", "left/blue", "right"};
    const char* materials[] = {"default", "red", "blue", "blue"};
    size_t triangles[] = {1, 2, 1, 1};
    for (size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(m.parts[i].name, names[i]);
        EXPECT_EQ(m.materials[m.parts[i].material].name, materials[i]);
        EXPECT_EQ(m.parts[i].mesh.triangle_count(), triangles[i]);
    }
    EXPECT_FALSE(m.is_file_material[m.parts[0].material]);
    // The merged mesh keeps the file's order, with a material per triangle.
    ASSERT_EQ(m.triangle_material.size(), 5u);
    std::vector<std::string> per_triangle;
    for (uint32_t i : m.triangle_material) per_triangle.push_back(m.materials[i].name);
    EXPECT_EQ(per_triangle, (std::vector<std::string>{"default", "red", "blue", "blue", "red"}));
    ASSERT_TRUE(m.material.has_value());
    EXPECT_EQ(m.material->name, "red");  // the first file material a triangle uses
    // Each part's triangles are the file's: corners in range (parts share vertices of the
    // merged mesh, and each copies its own), the same corner positions as the merged mesh.
    std::vector<std::vector<Vec3>> part_corners, merged_corners;
    for (const MeshPart& p : m.parts) {
        for (size_t t = 0; t < p.mesh.triangle_count(); ++t) {
            std::vector<Vec3> c;
            for (int k = 0; k < 3; ++k) {
                uint32_t i = p.mesh.indices[3 * t + static_cast<size_t>(k)];
                ASSERT_LT(i, p.mesh.vertex_count()) << p.name;
                c.push_back(p.mesh.positions[i]);
            }
            part_corners.push_back(c);
        }
    }
    for (size_t t = 0; t < m.mesh.triangle_count(); ++t) {
        merged_corners.push_back({m.mesh.positions[m.mesh.indices[3 * t]],
                                  m.mesh.positions[m.mesh.indices[3 * t + 1]],
                                  m.mesh.positions[m.mesh.indices[3 * t + 2]]});
    }
    // Parts in the order of their first face: triangles 0, 1 and 4 (left, red), 2, 3.
    std::vector<std::vector<Vec3>> expected = {merged_corners[0], merged_corners[1],
                                               merged_corners[4], merged_corners[2],
                                               merged_corners[3]};
    EXPECT_EQ(part_corners, expected);
    // Parts have the merged mesh's normals (computed once, over the whole object).
    for (const MeshPart& p : m.parts) {
        for (size_t v = 0; v < p.mesh.vertex_count(); ++v)
            EXPECT_TRUE(near(p.mesh.normals[v], {0, 0, 1}));
        EXPECT_FALSE(p.mesh.has_uvs());
    }
}

// ---- Materials ----------------------------------------------------------------------------

TEST(ObjMaterials, EveryKey) {
    write_file("keys/keys.mtl",
               "# every key illum reads\n"
               "newmtl all\n"
               "Ka 0.25 0.125 0.5\n"
               "Kd 0.5\n"  // one value: r = g = b
               "Ks 0.75 0.5 0.25\n"
               "Ke 0.125 0 0\n"
               "Ns 500\n"
               "Ni 1.5\n"
               "d -halo 0.75\n"
               "Tf 0.5 0.25 1\n"
               "illum 2\n"
               "map_Kd -s 2 2 1 -o 0.5 0 0 -clamp on tex\\wood.png\n"
               "map_Ks ignored.png\n"
               "Pr 0.5\n"
               "newmtl bare\n");
    ImportedMesh m = load("keys/keys.obj",
                          "mtllib keys.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl all\nf 1 2 3\n"
                          "usemtl bare\nf 1 3 2\n");
    EXPECT_TRUE(m.warnings.empty()) << all_warnings(m);
    const scene::Material& all = material_named(m, "all");
    EXPECT_EQ(all.ambient, Color(0.25f, 0.125f, 0.5f));
    EXPECT_EQ(all.diffuse, Color(0.5f));
    EXPECT_EQ(all.specular, Color(0.75f, 0.5f, 0.25f));
    EXPECT_EQ(all.emission, Color(0.125f, 0, 0));
    EXPECT_EQ(all.shininess, 500.0f);
    EXPECT_EQ(all.ior, 1.5f);
    EXPECT_EQ(all.opacity, 0.75f);
    EXPECT_EQ(all.illum_model, 2);
    EXPECT_EQ(all.transmission, Color(0.0f));  // Tf counts for illum 6 and 7 only
    // The last word, backslashes read as folder separators (no such file as written).
    EXPECT_EQ(all.texture.file, (out_dir / "keys/tex/wood.png").string());
    // MTL's PBR extension: Pr alone makes a dielectric of base Kd.
    ASSERT_TRUE(all.pbr.has_value());
    EXPECT_EQ(*all.pbr, (scene::PbrMaterial{Color(0.5f), 0.0f, 0.5f}));
    // What the file leaves out keeps OpenGL's defaults.
    const scene::Material& bare = material_named(m, "bare");
    scene::Material defaults;
    defaults.name = "bare";
    EXPECT_EQ(bare.to_string(), defaults.to_string());
    EXPECT_EQ(m.materials.size(), 3u);  // [0] illum's default, then the library's in order
    EXPECT_EQ(m.materials[1].name, "all");
    EXPECT_TRUE(m.is_file_material[1]);
    ASSERT_EQ(m.triangle_material.size(), 2u);
    EXPECT_EQ(m.triangle_material[0], 1u);
    EXPECT_EQ(m.triangle_material[1], 2u);
}

TEST(ObjMaterials, PbrExtensionKeys) {
    // Exocortex's PBR extension as Blender writes it: Pr roughness, Pm metallic.
    write_file("pbr.mtl",
               "newmtl metal\nKd 0.9 0.6 0.2\nPr 0.25\nPm 1\n"
               "newmtl from_ns\nKd 0.5\nKa 0.1\nNs 250\nPm 0.5\n"  // Blender: 1 - sqrt(Ns/1000)
               "newmtl clamped\nKd 0.5\nPr 2\nPm -1\n"
               "newmtl unlit\nKd 0.5\nPr 0.5\nillum 0\n"
               "newmtl phong\nKd 0.5\nNs 250\n");
    ImportedMesh m = load("pbr.obj",
                          "mtllib pbr.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                          "usemtl metal\nf 1 2 3\nusemtl from_ns\nf 1 3 2\n"
                          "usemtl clamped\nf 1 2 3\nusemtl unlit\nf 1 3 2\n"
                          "usemtl phong\nf 1 2 3\n");
    EXPECT_TRUE(m.warnings.empty()) << all_warnings(m);
    const scene::Material& metal = material_named(m, "metal");
    ASSERT_TRUE(metal.pbr.has_value());
    EXPECT_EQ(*metal.pbr, (scene::PbrMaterial{Color(0.9f, 0.6f, 0.2f), 1.0f, 0.25f}));
    EXPECT_EQ(metal.ambient, Color(0.9f, 0.6f, 0.2f));  // no Ka: the base colour, as glTF's
    const scene::Material& from_ns = material_named(m, "from_ns");
    ASSERT_TRUE(from_ns.pbr.has_value());
    EXPECT_FLOAT_EQ(from_ns.pbr->roughness, 0.5f);  // 1 - sqrt(250 / 1000)
    EXPECT_EQ(from_ns.pbr->metallic, 0.5f);
    EXPECT_EQ(from_ns.ambient, Color(0.1f));  // Ka given: kept
    const scene::Material& clamped = material_named(m, "clamped");
    ASSERT_TRUE(clamped.pbr.has_value());
    EXPECT_EQ(clamped.pbr->roughness, 1.0f);
    EXPECT_EQ(clamped.pbr->metallic, 0.0f);
    // illum 0 is MTL's constant colour: it stays unlit.
    EXPECT_FALSE(material_named(m, "unlit").pbr.has_value());
    EXPECT_EQ(material_named(m, "unlit").emission, Color(0.5f));
    // Without Pr and Pm a material keeps the Phong model.
    EXPECT_FALSE(material_named(m, "phong").pbr.has_value());
}

TEST(ObjMaterials, IllumModels) {
    std::string mtl;
    for (int i = 0; i <= 10; ++i) {
        mtl += fmt::format(
            "newmtl m{}\nKa 0.125 0.125 0.125\nKd 0.5 0.25 0.75\nKs 0.25 0.5 0.75\n"
            "d 0.75\nTf 0.5 0.25 0.125\nillum {}\n",
            i, i);
    }
    write_file("illum.mtl", mtl);
    ImportedMesh m = load("illum.obj", "mtllib illum.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    ASSERT_EQ(m.materials.size(), 12u);
    const Color ka(0.125f), kd(0.5f, 0.25f, 0.75f), ks(0.25f, 0.5f, 0.75f), tf(0.5f, 0.25f, 0.125f);
    for (int i = 0; i <= 10; ++i) {
        SCOPED_TRACE(i);
        const scene::Material& mat = material_named(m, fmt::format("m{}", i));
        EXPECT_EQ(mat.illum_model, i);
        EXPECT_EQ(mat.opacity, 0.75f);
        Color reflectivity(0.0f), transmission(0.0f);
        if (i >= 3 && i <= 9) reflectivity = ks;
        if (i == 4 || i == 9) transmission = Color(0.25f);  // 1 - d
        if (i == 6 || i == 7) transmission = tf;
        if (i == 0) {  // Kd as an unlit colour
            EXPECT_EQ(mat.emission, kd);
            EXPECT_EQ(mat.ambient, Color(0.0f));
            EXPECT_EQ(mat.diffuse, Color(0.0f));
            EXPECT_EQ(mat.specular, Color(0.0f));
            continue;
        }
        EXPECT_EQ(mat.ambient, ka);
        EXPECT_EQ(mat.diffuse, kd);
        EXPECT_EQ(mat.specular, i == 1 ? Color(0.0f) : ks);
        EXPECT_EQ(mat.reflectivity, reflectivity);
        EXPECT_EQ(mat.transmission, transmission);
    }
    // No usemtl: the faces have the default material, though the file has materials.
    EXPECT_FALSE(m.material.has_value());
    EXPECT_EQ(m.triangle_material, std::vector<uint32_t>{0});
}

TEST(ObjMaterials, DissolveWinsOverTr) {
    write_file("opacity.mtl",
               "newmtl tr_then_d\nTr 0.5\nd 0.25\n"
               "newmtl d_then_tr\nd 0.25\nTr 0.5\n"
               "newmtl tr_only\nTr 0.125\n"
               "newmtl clamped\nd 1.5\n"
               "newmtl glass\nTf 1 0.5 0.25\nTr 0.5\nillum 6\n"
               "newmtl glass_no_tf\nillum 7\n");
    ImportedMesh m =
        load("opacity.obj", "mtllib opacity.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_EQ(material_named(m, "tr_then_d").opacity, 0.25f);
    EXPECT_EQ(material_named(m, "d_then_tr").opacity, 0.25f);
    EXPECT_EQ(material_named(m, "tr_only").opacity, 0.875f);
    EXPECT_EQ(material_named(m, "clamped").opacity, 1.0f);
    EXPECT_EQ(material_named(m, "glass").opacity, 0.5f);
    EXPECT_EQ(material_named(m, "glass").transmission, Color(1, 0.5f, 0.25f));
    EXPECT_EQ(material_named(m, "glass_no_tf").transmission, Color(1.0f));  // Tf's default
}

TEST(ObjMaterials, SeveralLibrariesAndNames) {
    write_file("libs/a.mtl", "newmtl a1\nKd 1 0 0\nnewmtl shared\nKd 0.5 0.5 0.5\n");
    write_file("libs/sub/b.mtl", "newmtl b1\nKd 0 1 0\nmap_Kd b.png\n");
    write_file("libs/c d.mtl", "newmtl c1\nKd 0 0 1\n");
    // A name defined again continues the first definition (as assimp reads it).
    write_file("libs/e.mtl", "newmtl shared\nKs 0.25 0.25 0.25\n");
    ImportedMesh m = load("libs/libs.obj",
                          "mtllib a.mtl sub/b.mtl\nmtllib c d.mtl\nmtllib e.mtl\n"
                          "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                          "usemtl b1\nf 1 2 3\nusemtl c1\nf 1 2 3\nusemtl shared\nf 1 2 3\n");
    EXPECT_TRUE(m.warnings.empty()) << all_warnings(m);
    std::vector<std::string> names;
    for (const scene::Material& mat : m.materials) names.push_back(mat.name);
    EXPECT_EQ(names, (std::vector<std::string>{"default", "a1", "shared", "b1", "c1"}));
    ASSERT_TRUE(m.material.has_value());
    EXPECT_EQ(m.material->name, "b1");
    // A library's textures are named relative to the library's folder.
    EXPECT_EQ(material_named(m, "b1").texture.file, (out_dir / "libs/sub/b.png").string());
    EXPECT_EQ(material_named(m, "shared").diffuse, Color(0.5f));
    EXPECT_EQ(material_named(m, "shared").specular, Color(0.25f));
}

TEST(ObjMaterials, MissingLibraryAndUnknownMaterialAreWarnings) {
    ImportedMesh m = load("missing_lib.obj",
                          "mtllib nowhere.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
    ASSERT_EQ(m.warnings.size(), 2u) << all_warnings(m);
    EXPECT_EQ(m.warnings[0], "material library \"" + (out_dir / "nowhere.mtl").string() +
                                 "\" (mtllib, line 1) cannot be read: no such file; faces that "
                                 "use its materials get the default material");
    EXPECT_EQ(m.warnings[1],
              "material \"red\" (usemtl, line 5) is in none of the file's material libraries; "
              "its faces get the default material");
    EXPECT_FALSE(m.material.has_value());
    EXPECT_EQ(m.materials.size(), 1u);
    EXPECT_EQ(m.mesh.triangle_count(), 1u);

    write_file("known.mtl", "newmtl blue\nKd 0 0 1\n");
    ImportedMesh unknown = load("unknown_mtl.obj",
                                "mtllib known.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\n"
                                "f 1 2 3\nusemtl blue\nf 1 3 2\nusemtl red\nf 1 2 3\n");
    ASSERT_EQ(unknown.warnings.size(), 1u) << all_warnings(unknown);  // once per name
    EXPECT_NE(unknown.warnings[0].find("material \"red\" (usemtl, line 5)"), std::string::npos);
    EXPECT_EQ(unknown.triangle_material, (std::vector<uint32_t>{0, 1, 0}));
    EXPECT_EQ(unknown.material->name, "blue");
}

TEST(ObjMaterials, UnnamedMaterial) {
    // Blender writes "newmtl " for a slot without a material, and "usemtl " for its faces.
    write_file("unnamed.mtl", "newmtl \nKd 0.25 0.5 0.75\n");
    ImportedMesh m =
        load("unnamed.obj", "mtllib unnamed.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl \nf 1 2 3\n");
    ASSERT_TRUE(m.material.has_value());
    EXPECT_EQ(m.material->name, "material1");
    EXPECT_EQ(m.material->diffuse, Color(0.25f, 0.5f, 0.75f));
}

// ---- Errors -------------------------------------------------------------------------------

TEST(ObjErrors, NameThePathAndTheLine) {
    const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    EXPECT_EQ(
        error_of("range.obj", tri + "f 1 2 9\n"),
        obj_message("range.obj", 4, "vertex index 9 is out of range: the file has 3 vertices"));
    EXPECT_EQ(error_of("range_vt.obj", tri + "vt 0 0\nf 1/1 2/2 3/1\n"),
              obj_message("range_vt.obj", 5,
                          "texture coordinate index 2 is out of range: the file has 1 texture "
                          "coordinate"));
    EXPECT_EQ(
        error_of("range_vn.obj", tri + "f 1//1 2//1 3//1\n"),
        obj_message("range_vn.obj", 4, "normal index 1 is out of range: the file has 0 normals"));
    EXPECT_EQ(error_of("negative.obj", tri + "f -1 -2 -4\n"),
              obj_message("negative.obj", 4, "vertex index -4 is out of range: 3 vertices so far"));
    EXPECT_EQ(error_of("zero.obj", tri + "f 0 1 2\n"),
              obj_message("zero.obj", 4, "vertex index 0 is invalid: OBJ indices start at 1"));
    EXPECT_EQ(error_of("word.obj", tri + "f 1 2 3/x\n"),
              obj_message("word.obj", 4,
                          "f: \"3/x\" is not a valid corner (v, v/vt, v//vn or v/vt/vn, whole "
                          "numbers)"));
    EXPECT_EQ(error_of("number.obj", "v 0 0 0\nv 1 0,5 0\n"),
              obj_message("number.obj", 2, "v: \"0,5\" is not a number"));
    EXPECT_EQ(error_of("count.obj", "v 0 0\n"),
              obj_message("count.obj", 1, "v: expected x y z [w] (or x y z r g b), got 2 numbers"));
    EXPECT_EQ(error_of("vn.obj", "vn 0 1\n"), obj_message("vn.obj", 1, "vn: expected x y z"));
    EXPECT_EQ(error_of("vt.obj", "vt 0 1 0 1\n"),
              obj_message("vt.obj", 1, "vt: more than 3 numbers"));
    EXPECT_EQ(
        error_of("s.obj", "s smooth\n"),
        obj_message("s.obj", 1, "s: expected a smoothing group number or off, got \"smooth\""));
    // The first line that the file's final counts do not reach, after earlier forward ones.
    EXPECT_EQ(error_of("forward_bad.obj", "f 1 2 3\nf 1 2 5\nf 1 2 4\n" + tri),
              obj_message("forward_bad.obj", 2,
                          "vertex index 5 is out of range: the file has 3 vertices"));
}

TEST(ObjErrors, NonFiniteValuesThatTrianglesUse) {
    auto path = [](const char* name) { return (out_dir / name).string(); };
    EXPECT_EQ(
        error_of("inf.obj", "v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n"),
        "mesh file \"" + path("inf.obj") + "\": a vertex position is not finite: (inf, 0, 0)");
    EXPECT_EQ(
        error_of("nan_n.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn nan 0 1\nf 1//1 2//1 3//1\n"),
        "mesh file \"" + path("nan_n.obj") + "\": a vertex normal is not finite: (nan, 0, 1)");
    EXPECT_EQ(
        error_of("nan_t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 inf\nf 1/1 2/1 3/1\n"),
        "mesh file \"" + path("nan_t.obj") + "\": a texture coordinate is not finite: (0, inf)");
    // An unused one is no error (as assimp's path, which never sees it).
    EXPECT_EQ(error_of("unused_nan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv nan 0 0\nf 1 2 3\n"), "");
}

TEST(ObjErrors, MalformedMtlNamesItsPathAndLine) {
    write_file("bad.mtl", "newmtl a\nKd 1 x 0\n");
    EXPECT_EQ(
        error_of("bad_mtl.obj", "mtllib bad.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
        "MTL file \"" + (out_dir / "bad.mtl").string() + "\": line 2: Kd: \"x\" is not a number");
    write_file("bad_illum.mtl", "newmtl a\nillum two\n");
    EXPECT_EQ(
        error_of("bad_illum.obj", "mtllib bad_illum.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
        "MTL file \"" + (out_dir / "bad_illum.mtl").string() +
            "\": line 2: illum: expected a whole number 0..10, got \"two\"");
}

TEST(ObjErrors, MissingFileAndNoTriangles) {
    fs::path missing = out_dir / "no_such.obj";
    try {
        read_obj(missing);
        FAIL() << "no error";
    } catch (const IoError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "cannot open mesh file \"" + missing.string() + "\": no such file");
    }
    EXPECT_EQ(error_of("lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n"),
              "mesh file \"" + (out_dir / "lines.obj").string() + "\" has no triangles");
    EXPECT_EQ(error_of("empty.obj", ""),
              "mesh file \"" + (out_dir / "empty.obj").string() + "\" has no triangles");
}

TEST(ObjErrors, CorruptFilesLoadOrGiveAnIoError) {
    write_file("fuzz.mtl",
               "newmtl a\nKa 0.1 0.2 0.3\nKd 0.5\nd -halo 0.5\nillum 4\nmap_Kd -clamp on t.png\n");
    const std::string good =
        "mtllib fuzz.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 1 1 0 1\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\n"
        "vn 0 0 1\ng side\nusemtl a\ns 1\nf 1/1/1 2/2/1 3/3/1 4/1/1\ns off\nf -4//1 -2//1 -1//1\n"
        "s 2\nf 1 2 \\\n 4\nl 1 2\nvp 1\n";
    ASSERT_EQ(error_of("fuzz.obj", good), "");
    std::mt19937 random(12345);
    const std::string alphabet = "0123456789 -+./\\#\n\r\tvfsoglnptue";
    for (int i = 0; i < 500; ++i) {
        std::string text = good;
        int edits = 1 + static_cast<int>(random() % 4);
        for (int e = 0; e < edits; ++e) {
            size_t at = random() % text.size();
            switch (random() % 3) {
                case 0: text[at] = alphabet[random() % alphabet.size()]; break;
                case 1: text.erase(at, 1 + random() % 8); break;
                default:
                    text.insert(text.begin() + static_cast<ptrdiff_t>(at),
                                alphabet[random() % alphabet.size()]);
                    break;
            }
            if (text.empty()) text.push_back('v');
        }
        try {
            MeshImportOptions both;
            both.parts = true;
            load("fuzz.obj", text, both);
        } catch (const IoError&) {
        } catch (const std::exception& e) {
            ADD_FAILURE() << "not an IoError: " << e.what() << "\n" << text;
        }
    }
}

// ---- assimp-testmodels --------------------------------------------------------------------

/// Triangles assimp reads (aiProcess_Triangulate; 3-index faces), or -1 when it fails.
long assimp_triangles(const fs::path& path) {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(path.string(), aiProcess_Triangulate);
    if (!scene) return -1;
    long count = 0;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        for (unsigned f = 0; f < scene->mMeshes[m]->mNumFaces; ++f) {
            count += scene->mMeshes[m]->mFaces[f].mNumIndices == 3;
        }
    }
    return count;
}

TEST(ObjTestModels, LoadOrFailAsAssimpDoesWithTheSameTriangles) {
    std::vector<fs::path> files;
    for (const char* dir : {"/usr/share/assimp/models/OBJ", "/usr/share/assimp/models-nonbsd/OBJ",
                            "/usr/share/assimp/models/invalid"}) {
        if (!fs::is_directory(dir)) continue;
        for (const auto& e : fs::directory_iterator(dir)) {
            if (e.path().extension() == ".obj") files.push_back(e.path());
        }
    }
    if (files.empty()) GTEST_SKIP() << "assimp-testmodels is not installed";
    std::sort(files.begin(), files.end());
    // Where illum and assimp differ, and why (the test fails if the list goes stale).
    const std::map<std::string, std::string> differ = {
        // "3.1+e2" is no number; assimp's fast_atof reads "3.1" and drops the rest.
        {"number_formats.obj", "illum: error"},
        // UTF-16 big-endian: assimp 5.2 converts it, then reads no faces from it.
        {"box_UTF16BE.obj", "assimp: 0 triangles"},
    };
    std::set<std::string> seen_differ;
    for (const fs::path& file : files) {
        SCOPED_TRACE(file.string());
        long theirs = assimp_triangles(file);
        long ours = -1;
        std::string error;
        try {
            ImportedMesh m = read_obj(file);
            ours = static_cast<long>(m.mesh.triangle_count() + m.degenerate_triangles);
        } catch (const IoError& e) {
            error = e.what();
            EXPECT_NE(error.find(file.string()), std::string::npos) << error;
        }
        std::printf("  %-32s assimp %5ld  illum %5ld %s\n", file.filename().c_str(), theirs, ours,
                    error.c_str());
        std::string name = file.filename().string();
        if (differ.count(name)) {
            seen_differ.insert(name);
            EXPECT_TRUE(ours != theirs && !(ours <= 0 && theirs <= 0)) << "no longer differs";
            continue;
        }
        // Without triangles (points, lines, an empty file) assimp loads and illum says so.
        if (ours < 0 && theirs <= 0) continue;
        EXPECT_EQ(ours, theirs) << error;
    }
    EXPECT_EQ(seen_differ.size(), differ.size());
}

}  // namespace
}  // namespace illum::io
