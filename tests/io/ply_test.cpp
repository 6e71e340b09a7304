// io::read_ply: small files written here in every encoding and layout, checked value for
// value; every error with its message; broken files (every truncation, random corruption) give
// IoError and nothing worse; and the PLY files of Debian's assimp-testmodels give the
// triangles that assimp reads from them.
#include "io/ply.h"

#include "core/error.h"
#include "scene/normals.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace illum::io {
namespace {

namespace fs = std::filesystem;

const fs::path out_dir = fs::path(ILLUM_TEST_OUTPUT_DIR) / "ply";

fs::path write_file(const std::string& name, const std::string& bytes) {
    fs::create_directories(out_dir);
    fs::path path = out_dir / name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
}

/// The IoError message of reading `path`, or "" when it reads.
std::string read_error(const fs::path& path) {
    try {
        read_ply(path);
    } catch (const IoError& e) {
        return e.what();
    }
    return "";
}

std::string error_of(const std::string& name, const std::string& bytes) {
    return read_error(write_file(name, bytes));
}

/// `PLY file "path": message` for the file `name`.
std::string ply_message(const std::string& name, const std::string& message) {
    return "PLY file \"" + (out_dir / name).string() + "\": " + message;
}

enum class Order { Little, Big };

/// Binary values in either byte order, by PLY type name.
class Bytes {
public:
    explicit Bytes(Order order) : m_order(order) {}
    template <class T>
    Bytes& put(T value) {
        char b[sizeof(T)];
        std::memcpy(b, &value, sizeof(T));
        bool swap = (m_order == Order::Big) == (std::endian::native == std::endian::little);
        if (swap) std::reverse(b, b + sizeof(T));
        m_bytes.append(b, sizeof(T));
        return *this;
    }
    /// `value` converted to the PLY type `type` (any spelling).
    Bytes& put(const std::string& type, double value) {
        if (type == "char" || type == "int8") return put(static_cast<int8_t>(value));
        if (type == "uchar" || type == "uint8") return put(static_cast<uint8_t>(value));
        if (type == "short" || type == "int16") return put(static_cast<int16_t>(value));
        if (type == "ushort" || type == "uint16") return put(static_cast<uint16_t>(value));
        if (type == "int" || type == "int32") return put(static_cast<int32_t>(value));
        if (type == "uint" || type == "uint32") return put(static_cast<uint32_t>(value));
        if (type == "float" || type == "float32") return put(static_cast<float>(value));
        if (type == "double" || type == "float64") return put(value);
        ADD_FAILURE() << "no type " << type;
        return *this;
    }
    const std::string& str() const { return m_bytes; }

private:
    Order m_order;
    std::string m_bytes;
};

const char* format_line(Order order) {
    return order == Order::Little ? "format binary_little_endian 1.0\n"
                                  : "format binary_big_endian 1.0\n";
}

const std::string tri_header =
    "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

// ---- Reading ------------------------------------------------------------------------------

TEST(Ply, AsciiWithNormalsAndTextureCoordinates) {
    fs::path path = write_file("ascii_full.ply",
                               "ply\n"
                               "format ascii 1.0\n"
                               "comment made by hand\n"
                               "obj_info a square\n"
                               "element vertex 4\n"
                               "property float x\nproperty float y\nproperty float z\n"
                               "property float nx\nproperty float ny\nproperty float nz\n"
                               "property float s\nproperty float t\n"
                               "element face 1\n"
                               "property list uchar int vertex_indices\n"
                               "end_header\n"
                               "0 0 0 0 0 2 0 0\n"
                               "1.5 0 0 0 0.5 1 1 0\n"
                               "1.5 1 -0.25 0 0 1 1 1\n"
                               "0 1 0 0 0 1 0 0.125\n"
                               "4 0 1 2 3\n");
    PlyMesh ply = read_ply(path);
    const scene::Mesh& m = ply.mesh;
    EXPECT_EQ(ply.format, "PLY ascii 1.0");
    EXPECT_TRUE(ply.warnings.empty());
    EXPECT_EQ(ply.degenerate_triangles, 0u);
    EXPECT_EQ(m.positions,
              (std::vector<Vec3>{{0, 0, 0}, {1.5f, 0, 0}, {1.5f, 1, -0.25f}, {0, 1, 0}}));
    // Normals as written, not renormalised.
    EXPECT_EQ(m.normals, (std::vector<Vec3>{{0, 0, 2}, {0, 0.5f, 1}, {0, 0, 1}, {0, 0, 1}}));
    EXPECT_EQ(m.uvs, (std::vector<Vec2>{{0, 0}, {1, 0}, {1, 1}, {0, 0.125f}}));
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));  // the fan of the quad
}

TEST(Ply, BinaryLittleEndianWithoutNormalsFansAPentagon) {
    Bytes b(Order::Little);
    const Vec3 v[] = {{0, 0, 0}, {2, 0, 0}, {3, 1, 0}, {1, 2, 0}, {-1, 1, 0}};
    const Vec2 uv[] = {{0, 0}, {0.5f, 0}, {1, 0.5f}, {0.5f, 1}, {0, 0.5f}};
    for (int i = 0; i < 5; ++i) b.put(v[i].x).put(v[i].y).put(v[i].z).put(uv[i].x).put(uv[i].y);
    b.put(uint8_t{5});
    for (int32_t i : {0, 1, 2, 3, 4}) b.put(i);
    fs::path path =
        write_file("binary_le.ply", std::string("ply\n") + format_line(Order::Little) +
                                        "element vertex 5\nproperty float x\nproperty float y\n"
                                        "property float z\nproperty float u\nproperty float v\n"
                                        "element face 1\nproperty list uchar int vertex_indices\n"
                                        "end_header\n" +
                                        b.str());
    PlyMesh ply = read_ply(path);
    EXPECT_EQ(ply.format, "PLY binary_little_endian 1.0");
    EXPECT_TRUE(ply.mesh.normals.empty());
    EXPECT_EQ(ply.mesh.positions, std::vector<Vec3>(v, v + 5));
    EXPECT_EQ(ply.mesh.uvs, std::vector<Vec2>(uv, uv + 5));
    EXPECT_EQ(ply.mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
    EXPECT_TRUE(ply.warnings.empty());
}

TEST(Ply, BinaryBigEndianWithNormalsAndSeveralListTypes) {
    Bytes b(Order::Big);
    const Vec3 v[] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const Vec3 n[] = {{0, 0, 1}, {0, 0.25f, 1}, {0.5f, 0, 1}, {0, 0, -1}};
    for (int i = 0; i < 4; ++i) {
        b.put(v[i].x).put(v[i].y).put(v[i].z).put(n[i].x).put(n[i].y).put(n[i].z);
        b.put(static_cast<float>(i) / 4).put(1.0f - static_cast<float>(i) / 4);
    }
    // Face 0: a triangle with ushort count and uint indices; face 1: a quad.
    b.put(uint16_t{3}).put(uint32_t{0}).put(uint32_t{1}).put(uint32_t{2});
    b.put(uint16_t{4}).put(uint32_t{3}).put(uint32_t{2}).put(uint32_t{1}).put(uint32_t{0});
    fs::path path =
        write_file("binary_be.ply",
                   std::string("ply\n") + format_line(Order::Big) +
                       "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                       "property float nx\nproperty float ny\nproperty float nz\n"
                       "property float texture_u\nproperty float texture_v\n"
                       "element face 2\nproperty list ushort uint vertex_index\nend_header\n" +
                       b.str());
    PlyMesh ply = read_ply(path);
    EXPECT_EQ(ply.format, "PLY binary_big_endian 1.0");
    EXPECT_EQ(ply.mesh.positions, std::vector<Vec3>(v, v + 4));
    EXPECT_EQ(ply.mesh.normals, std::vector<Vec3>(n, n + 4));
    EXPECT_EQ(ply.mesh.uvs,
              (std::vector<Vec2>{{0, 1}, {0.25f, 0.75f}, {0.5f, 0.5f}, {0.75f, 0.25f}}));
    EXPECT_EQ(ply.mesh.indices, (std::vector<uint32_t>{0, 1, 2, 3, 2, 1, 3, 1, 0}));
}

const std::vector<std::string> integer_types = {"char",  "int8",  "uchar",  "uint8",
                                                "short", "int16", "ushort", "uint16",
                                                "int",   "int32", "uint",   "uint32"};
const std::vector<std::string> all_types = {
    "char", "int8",  "uchar", "uint8",  "short", "int16",   "ushort", "uint16",
    "int",  "int32", "uint",  "uint32", "float", "float32", "double", "float64"};

/// A unit square in the xy plane as one quad, with positions of type `position_type` and the
/// face list of `count_type` / `index_type`, in `encoding` ("ascii" or a binary order).
std::string square_file(const std::string& encoding, const std::string& position_type,
                        const std::string& count_type, const std::string& index_type) {
    std::string header = "ply\nformat " + encoding + " 1.0\nelement vertex 4\n";
    for (const char* c : {"x", "y", "z"}) header += "property " + position_type + " " + c + "\n";
    header += "element face 1\nproperty list " + count_type + " " + index_type +
              " vertex_indices\nend_header\n";
    const int v[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    if (encoding == "ascii") {
        for (const auto& p : v) header += fmt::format("{} {} {}\n", p[0], p[1], p[2]);
        return header + "4 0 1 2 3\n";
    }
    Bytes b(encoding == "binary_big_endian" ? Order::Big : Order::Little);
    for (const auto& p : v) {
        for (int c : p) b.put(position_type, c);
    }
    b.put(count_type, 4);
    for (int i : {0, 1, 2, 3}) b.put(index_type, i);
    return header + b.str();
}

TEST(Ply, EveryListCountAndIndexTypeInEveryEncoding) {
    for (std::string encoding : {"ascii", "binary_little_endian", "binary_big_endian"}) {
        for (const std::string& count : integer_types) {
            for (const std::string& index : integer_types) {
                SCOPED_TRACE(encoding + " list " + count + " " + index);
                PlyMesh ply = read_ply(
                    write_file("list_types.ply", square_file(encoding, "float", count, index)));
                EXPECT_EQ(ply.mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
                EXPECT_EQ(ply.mesh.positions[2], Vec3(1, 1, 0));
            }
        }
    }
}

TEST(Ply, EveryScalarTypeUnderBothSpellingsForPositions) {
    for (std::string encoding : {"ascii", "binary_little_endian", "binary_big_endian"}) {
        for (const std::string& type : all_types) {
            SCOPED_TRACE(encoding + " " + type);
            PlyMesh ply = read_ply(
                write_file("scalar_types.ply", square_file(encoding, type, "uchar", "int")));
            EXPECT_EQ(ply.mesh.positions,
                      (std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}));
            EXPECT_EQ(ply.mesh.triangle_count(), 2u);
        }
    }
}

TEST(Ply, ValuesOfEachTypeConvertExactly) {
    // One vertex property of each type (as x), beside float y and z.
    const std::pair<std::string, double> values[] = {
        {"char", -128},    {"uchar", 255},         {"short", -32768}, {"ushort", 65535},
        {"int", -2000000}, {"uint", 4000000000.0}, {"float", 0.1f},   {"double", 0.1},
    };
    for (Order order : {Order::Little, Order::Big}) {
        for (const auto& [type, value] : values) {
            SCOPED_TRACE(type);
            Bytes b(order);
            for (int i = 0; i < 3; ++i) {
                b.put(type, i == 1 ? value : 0.0).put(i == 2 ? 1.0f : 0.0f).put(0.0f);
            }
            b.put(uint8_t{3}).put(int32_t{0}).put(int32_t{1}).put(int32_t{2});
            PlyMesh ply = read_ply(write_file(
                "values.ply", std::string("ply\n") + format_line(order) + "element vertex 3\n" +
                                  "property " + type + " x\nproperty float y\nproperty float z\n" +
                                  "element face 1\nproperty list uchar int vertex_indices\n"
                                  "end_header\n" +
                                  b.str()));
            EXPECT_EQ(ply.mesh.positions[1].x, static_cast<float>(value));
        }
    }
}

/// A file with an element before the vertices, colour, confidence and a list among the vertex
/// properties, per-face values and a list beside the indices, and an element after the faces.
std::string file_with_extras(const std::string& encoding) {
    std::string header = "ply\nformat " + encoding +
                         " 1.0\n"
                         "element material 2\n"
                         "property uchar red\nproperty list uchar float weights\n"
                         "property double shininess\n"
                         "element vertex 4\n"
                         "property uchar red\nproperty float x\nproperty uchar green\n"
                         "property float y\nproperty list ushort int neighbours\n"
                         "property float z\nproperty float confidence\nproperty uchar blue\n"
                         "element face 2\n"
                         "property int flags\nproperty list uchar uint vertex_indices\n"
                         "property list uchar float texcoord\nproperty uchar material_index\n"
                         "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
                         "end_header\n";
    const float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.5f}};
    if (encoding == "ascii") {
        header += "255 3 0.5 0.25 1 10\n0 0 7.5\n";
        for (int i = 0; i < 4; ++i) {
            header += fmt::format("12 {} 34 {} 2 1 3 {} 0.5 56\n", v[i][0], v[i][1], v[i][2]);
        }
        header += "7 3 0 1 2 6 0 0 1 0 1 1 1\n";
        header += "-1 3 0 2 3 0 0\n";
        return header + "0 1\n";
    }
    Bytes b(encoding == "binary_big_endian" ? Order::Big : Order::Little);
    b.put(uint8_t{255}).put(uint8_t{3}).put(0.5f).put(0.25f).put(1.0f).put(10.0);
    b.put(uint8_t{0}).put(uint8_t{0}).put(7.5);
    for (int i = 0; i < 4; ++i) {
        b.put(uint8_t{12}).put(v[i][0]).put(uint8_t{34}).put(v[i][1]);
        b.put(uint16_t{2}).put(int32_t{1}).put(int32_t{3});
        b.put(v[i][2]).put(0.5f).put(uint8_t{56});
    }
    b.put(int32_t{7}).put(uint8_t{3}).put(uint32_t{0}).put(uint32_t{1}).put(uint32_t{2});
    b.put(uint8_t{6});
    for (int k = 0; k < 6; ++k) b.put(static_cast<float>(k % 2));
    b.put(uint8_t{1});
    b.put(int32_t{-1}).put(uint8_t{3}).put(uint32_t{0}).put(uint32_t{2}).put(uint32_t{3});
    b.put(uint8_t{0}).put(uint8_t{0});
    b.put(int32_t{0}).put(int32_t{1});
    return header + b.str();
}

TEST(Ply, SkipsOtherElementsAndProperties) {
    for (std::string encoding : {"ascii", "binary_little_endian", "binary_big_endian"}) {
        SCOPED_TRACE(encoding);
        PlyMesh ply = read_ply(write_file("extras.ply", file_with_extras(encoding)));
        EXPECT_EQ(ply.mesh.positions,
                  (std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.5f}}));
        EXPECT_TRUE(ply.mesh.normals.empty());
        EXPECT_TRUE(ply.mesh.uvs.empty());
        EXPECT_EQ(ply.mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
        EXPECT_TRUE(ply.warnings.empty()) << ply.warnings.front();
    }
}

TEST(Ply, FacesBeforeVerticesAreCheckedForDegeneracyAfterwards) {
    PlyMesh ply = read_ply(write_file("faces_first.ply",
                                      "ply\nformat ascii 1.0\n"
                                      "element face 3\nproperty list uchar int vertex_indices\n"
                                      "element vertex 4\n"
                                      "property float x\nproperty float y\nproperty float z\n"
                                      "end_header\n"
                                      "3 0 1 1\n3 0 1 2\n3 2 1 3\n"
                                      "0 0 0\n1 0 0\n0 1 0\n2 -1 0\n"));
    EXPECT_EQ(ply.degenerate_triangles, 2u);  // a repeated index; three collinear corners
    EXPECT_EQ(ply.mesh.indices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(Ply, TextureCoordinatesUnderEachName) {
    for (auto [u, v] : {std::pair{"s", "t"},
                        {"u", "v"},
                        {"texture_u", "texture_v"},
                        {"texture_s", "texture_t"}}) {
        SCOPED_TRACE(u);
        PlyMesh ply = read_ply(write_file(
            "uv_names.ply", fmt::format("ply\nformat ascii 1.0\nelement vertex 3\n"
                                        "property float {}\nproperty float x\nproperty float y\n"
                                        "property float z\nproperty float {}\n"
                                        "element face 1\nproperty list uchar int vertex_indices\n"
                                        "end_header\n"
                                        "0.25 0 0 0 0.75\n0.5 1 0 0 1\n1 0 1 0 0\n3 0 1 2\n",
                                        u, v)));
        EXPECT_EQ(ply.mesh.uvs, (std::vector<Vec2>{{0.25f, 0.75f}, {0.5f, 1}, {1, 0}}));
    }
}

TEST(Ply, NormalsNeedAllThreeComponents) {
    PlyMesh ply = read_ply(write_file("partial_normals.ply",
                                      "ply\nformat ascii 1.0\nelement vertex 3\n"
                                      "property float x\nproperty float y\nproperty float z\n"
                                      "property float nx\nproperty float ny\n"
                                      "element face 1\nproperty list uchar int vertex_indices\n"
                                      "end_header\n"
                                      "0 0 0 0 1\n1 0 0 0 1\n0 1 0 0 1\n3 0 1 2\n"));
    EXPECT_TRUE(ply.mesh.normals.empty());
    ASSERT_EQ(ply.warnings.size(), 1u);
    EXPECT_EQ(ply.warnings[0],
              "the vertex element has only some of nx, ny, nz: its normals are not read");
}

TEST(Ply, FacesWithFewerThanThreeVerticesAreDroppedWithAWarning) {
    for (Order order : {Order::Little, Order::Big}) {
        Bytes b(order);
        for (float c : {0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f}) b.put(c);
        b.put(uint8_t{0});
        b.put(uint8_t{1}).put(int32_t{0});
        b.put(uint8_t{3}).put(int32_t{0}).put(int32_t{1}).put(int32_t{2});
        b.put(uint8_t{2}).put(int32_t{0}).put(int32_t{1});
        PlyMesh ply = read_ply(write_file(
            "short_faces.ply", std::string("ply\n") + format_line(order) +
                                   "element vertex 3\nproperty float x\nproperty float y\n"
                                   "property float z\nelement face 4\n"
                                   "property list uchar int vertex_indices\nend_header\n" +
                                   b.str()));
        EXPECT_EQ(ply.mesh.indices, (std::vector<uint32_t>{0, 1, 2}));
        EXPECT_EQ(ply.warnings,
                  (std::vector<std::string>{"3 faces with fewer than 3 vertices were dropped"}));
    }
}

TEST(Ply, DegenerateTrianglesAreDroppedAndCountedAsImportMeshDoes) {
    PlyMesh ply = read_ply(write_file("degenerate.ply",
                                      "ply\nformat ascii 1.0\nelement vertex 5\n"
                                      "property float x\nproperty float y\nproperty float z\n"
                                      "element face 4\nproperty list uchar int vertex_indices\n"
                                      "end_header\n"
                                      "0 0 0\n1 0 0\n0 1 0\n2 0 0\n1 0 0\n"
                                      "3 0 1 1\n"  // a repeated index
                                      "3 0 1 3\n"  // collinear
                                      "3 0 1 4\n"  // two vertices at one position
                                      "3 1 2 0\n"));
    EXPECT_EQ(ply.degenerate_triangles, 3u);
    EXPECT_EQ(ply.mesh.indices, (std::vector<uint32_t>{1, 2, 0}));
}

TEST(Ply, DataAcrossManyBlocksAndCrLfHeaders) {
    // 300 x 300 vertices: several of the reader's 1 MiB blocks, in every encoding; the ascii
    // one with Windows line ends.
    const int n = 300;
    auto position = [&](int i, int j) {
        return Vec3(static_cast<float>(i) / 7.0f, static_cast<float>(j) / 3.0f,
                    static_cast<float>((i * 31 + j * 17) % 101) / 13.0f);
    };
    for (std::string encoding : {"ascii", "binary_little_endian", "binary_big_endian"}) {
        SCOPED_TRACE(encoding);
        bool ascii = encoding == "ascii";
        const char* eol = ascii ? "\r\n" : "\n";
        std::string file = fmt::format(
            "ply{0}format {1} 1.0{0}element vertex {2}{0}property float x{0}property float y{0}"
            "property float z{0}element face {3}{0}property list uchar uint vertex_indices{0}"
            "end_header{0}",
            eol, encoding, n * n, (n - 1) * (n - 1));
        Bytes b(encoding == "binary_big_endian" ? Order::Big : Order::Little);
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                Vec3 p = position(i, j);
                if (ascii) {
                    file += fmt::format("{} {} {}\r\n", p.x, p.y, p.z);
                } else {
                    b.put(p.x).put(p.y).put(p.z);
                }
            }
        }
        std::vector<uint32_t> expected;
        for (int j = 0; j + 1 < n; ++j) {
            for (int i = 0; i + 1 < n; ++i) {
                uint32_t a = static_cast<uint32_t>(j * n + i), c = a + static_cast<uint32_t>(n);
                if (ascii) {
                    file += fmt::format("4 {} {} {} {}\r\n", a, a + 1, c + 1, c);
                } else {
                    b.put(uint8_t{4}).put(a).put(a + 1).put(c + 1).put(c);
                }
                expected.insert(expected.end(), {a, a + 1, c + 1, a, c + 1, c});
            }
        }
        PlyMesh ply = read_ply(write_file("many_blocks.ply", file + b.str()));
        ASSERT_EQ(ply.mesh.positions.size(), static_cast<size_t>(n * n));
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                ASSERT_EQ(ply.mesh.positions[static_cast<size_t>(j * n + i)], position(i, j))
                    << i << " " << j;
            }
        }
        EXPECT_EQ(ply.mesh.indices, expected);
        EXPECT_TRUE(ply.warnings.empty());
    }
}

TEST(Ply, IgnoresHeaderLinesThatAreNotKeywordsWithAWarning) {
    PlyMesh ply = read_ply(
        write_file("bare_text.ply", "ply\nformat ascii 1.0\nCreated by hand, no comment\n" +
                                        tri_header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
    EXPECT_EQ(ply.mesh.triangle_count(), 1u);
    EXPECT_EQ(ply.warnings,
              (std::vector<std::string>{"header line 3 (\"Created by hand, no comment\") is not "
                                        "a PLY keyword; it is ignored"}));
}

TEST(Ply, WarnsAboutDataAfterTheLastElement) {
    std::string file = square_file("binary_little_endian", "float", "uchar", "int");
    PlyMesh ply = read_ply(write_file("trailing.ply", file + "xyz"));
    EXPECT_EQ(ply.warnings,
              (std::vector<std::string>{"3 bytes after the last element are ignored"}));
    ply = read_ply(write_file("trailing_ascii.ply",
                              square_file("ascii", "float", "uchar", "int") + "\n\n3 0 1 2\n"));
    EXPECT_EQ(ply.warnings,
              (std::vector<std::string>{
                  "the data goes on after the last element (line 17 and on); it is ignored"}));
    ply = read_ply(write_file("extra_values.ply",
                              "ply\nformat ascii 1.0\nelement vertex 3\n"
                              "property float x\nproperty float y\nproperty float z\n"
                              "element face 1\nproperty list uchar int vertex_indices\n"
                              "end_header\n0 0 0 9\n1 0 0\n0 1 0 9 9\n3 0 1 2 7\n"));
    EXPECT_EQ(ply.warnings, (std::vector<std::string>{
                                "3 lines (the first: line 10) have more values than the header "
                                "declares; the extra values are ignored"}));
}

// ---- Errors -------------------------------------------------------------------------------

TEST(PlyErrors, MissingFileAndDirectory) {
    fs::path path = out_dir / "no_such.ply";
    EXPECT_EQ(read_error(path), "cannot open mesh file \"" + path.string() + "\": no such file");
    fs::create_directories(out_dir / "dir.ply");
    EXPECT_EQ(read_error(out_dir / "dir.ply"),
              "cannot open mesh file \"" + (out_dir / "dir.ply").string() + "\": is a directory");
}

TEST(PlyErrors, NotAPlyFile) {
    EXPECT_EQ(error_of("empty.ply", ""), ply_message("empty.ply", "not a PLY file (it is empty)"));
    EXPECT_EQ(error_of("hello.ply", "hello\nworld\n"),
              ply_message("hello.ply", "not a PLY file (it does not begin with a line \"ply\")"));
    EXPECT_EQ(error_of("no_end.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"),
              ply_message("no_end.ply", "the header has no end_header line"));
    EXPECT_EQ(error_of("no_format.ply", "ply\n" + tri_header),
              ply_message("no_format.ply", "the header has no format line"));
}

TEST(PlyErrors, UnknownFormatTypeOrVersion) {
    EXPECT_EQ(error_of("format.ply", "ply\nformat binary_middle_endian 1.0\n" + tri_header),
              ply_message("format.ply",
                          "line 2: unknown format \"binary_middle_endian\"; expected ascii, "
                          "binary_little_endian or binary_big_endian"));
    EXPECT_EQ(error_of("version.ply", "ply\nformat ascii 2.0\n" + tri_header),
              ply_message("version.ply",
                          "line 2: unsupported PLY version \"2.0\"; this reader knows 1.0"));
    EXPECT_EQ(error_of("type.ply",
                       "ply\nformat ascii 1.0\nelement vertex 1\n"
                       "comment a\nproperty float16 x\nend_header\n"),
              ply_message("type.ply",
                          "line 5: unknown property type \"float16\"; expected one of char uchar "
                          "short ushort int uint float double int8 uint8 int16 uint16 int32 "
                          "uint32 float32 float64"));
    EXPECT_EQ(error_of("count_type.ply",
                       "ply\nformat ascii 1.0\nelement face 1\n"
                       "property list float int vertex_indices\nend_header\n"),
              ply_message("count_type.ply",
                          "line 4: list \"vertex_indices\" has count type float; a count must be "
                          "an integer type"));
    EXPECT_EQ(
        error_of("index_type.ply",
                 "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 1\nproperty list uchar float vertex_indices\n"
                 "end_header\n"),
        ply_message("index_type.ply",
                    "face property \"vertex_indices\" holds float values; "
                    "vertex indices must be integers"));
}

TEST(PlyErrors, BinaryDataAfterAMissingEndHeader) {
    std::string lines =
        "ply\nformat binary_little_endian 1.0\n" + tri_header.substr(0, tri_header.size() - 11);
    for (int i = 0; i < 20; ++i) lines += "\x01\x02\xff\n";
    EXPECT_EQ(error_of("no_end_binary.ply", lines),
              ply_message("no_end_binary.ply",
                          "line 25: more than 16 header lines are not PLY keywords: the header has "
                          "no end_header line, or this is not a PLY file"));
}

TEST(PlyErrors, MissingVerticesOrPositions) {
    EXPECT_EQ(error_of("no_vertex.ply",
                       "ply\nformat ascii 1.0\nelement face 1\n"
                       "property list uchar int vertex_indices\nend_header\n"
                       "3 0 1 2\n"),
              ply_message("no_vertex.ply", "the header declares no \"vertex\" element"));
    EXPECT_EQ(error_of("no_y.ply",
                       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                       "property float z\nend_header\n"),
              ply_message("no_y.ply", "the vertex element (line 3) has no property \"y\""));
    EXPECT_EQ(error_of("no_indices.ply",
                       "ply\nformat ascii 1.0\n"
                       "element vertex 3\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 1\n"
                       "property list uchar int corners\nend_header\n"),
              ply_message("no_indices.ply",
                          "the face element (line 7) has no list "
                          "\"vertex_indices\" (or \"vertex_index\")"));
}

TEST(PlyErrors, CountsTheFileCannotHoldAreRejectedBeforeAllocating) {
    // A trillion vertices would be 12 TB of positions: the size check comes first.
    EXPECT_EQ(error_of("huge_vertices.ply",
                       "ply\nformat binary_little_endian 1.0\n"
                       "element vertex 1000000000\n"
                       "property float x\nproperty float y\n"
                       "property float z\nend_header\n"),
              ply_message("huge_vertices.ply",
                          "the header declares 1000000000 vertices (line 3) of at least 12 bytes "
                          "each, but only 0 bytes of data follow the header"));
    Bytes b(Order::Little);
    for (int i = 0; i < 9; ++i) b.put(0.0f);
    EXPECT_EQ(error_of("huge_faces.ply",
                       "ply\nformat binary_little_endian 1.0\n"
                       "element vertex 3\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 4000000000\n"
                       "property list uint int vertex_indices\nend_header\n" +
                           b.str()),
              ply_message("huge_faces.ply",
                          "the header declares 4000000000 faces (line 7) of at least 4 bytes "
                          "each, but only 36 bytes of data follow the header, 36 of them for "
                          "the elements before"));
    EXPECT_EQ(error_of("huge_ascii.ply",
                       "ply\nformat ascii 1.0\n"
                       "element vertex 18446744073709551615\n"
                       "property float x\nproperty float y\n"
                       "property float z\nend_header\n0 0 0\n"),
              ply_message("huge_ascii.ply",
                          "18446744073709551615 vertices: more than 2^32 - 1, the most that "
                          "32-bit indices can address"));
    EXPECT_EQ(error_of("huge_other.ply",
                       "ply\nformat ascii 1.0\nelement vertex 3\n"
                       "property float x\nproperty float y\nproperty float z\n"
                       "element dots 99999999999999\nproperty uchar a\n"
                       "end_header\n0 0 0\n0 0 0\n0 0 0\n"),
              ply_message("huge_other.ply",
                          "the header declares 99999999999999 \"dots\" elements (line 7) of at "
                          "least 2 bytes each, but only 18 bytes of data follow the header, 18 of "
                          "them for the elements before"));
}

TEST(PlyErrors, TruncatedData) {
    std::string binary = square_file("binary_little_endian", "float", "uchar", "int");
    EXPECT_EQ(error_of("cut_faces.ply", binary.substr(0, binary.size() - 2)),
              ply_message("cut_faces.ply", "the file ends in face 0 of 1 (truncated?)"));
    // Vertices with lists take more than the size check's minimum: cut inside them.
    std::string big = file_with_extras("binary_big_endian");
    size_t header = big.find("end_header\n") + 11;
    EXPECT_EQ(error_of("cut_vertices.ply", big.substr(0, header + 28 + 116 - 10)),
              ply_message("cut_vertices.ply", "the file ends in vertex 3 of 4 (truncated?)"));
    EXPECT_EQ(
        error_of("cut_ascii.ply",
                 "ply\nformat ascii 1.0\nelement vertex 4\n"
                 "property float x\nproperty float y\nproperty float z\n"
                 "element face 1\nproperty list uchar int vertex_indices\n"
                 "end_header\n0 0 0\n1 0 0\n1 1 0\n4 0 1 2 3\n"),
        ply_message("cut_ascii.ply", "the file ends after line 13, in face 0 of 1 (truncated?)"));
    EXPECT_EQ(error_of("short_line.ply",
                       "ply\nformat ascii 1.0\n" + tri_header + "0 0 0\n1 0\n0 1 0\n3 0 1 2\n"),
              ply_message("short_line.ply", "line 11: vertex 1 ends before its property \"z\""));
    EXPECT_EQ(error_of("short_face.ply",
                       "ply\nformat ascii 1.0\n" + tri_header + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n"),
              ply_message("short_face.ply",
                          "line 13: face 0 ends before its property \"vertex_indices\""));
}

TEST(PlyErrors, BadNumbersInAscii) {
    EXPECT_EQ(
        error_of("word.ply",
                 "ply\nformat ascii 1.0\n" + tri_header + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n"),
        ply_message("word.ply", "line 11: vertex 1: \"zero\" is not a number (property \"y\")"));
    EXPECT_EQ(error_of("fraction.ply",
                       "ply\nformat ascii 1.0\n" + tri_header + "0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n"),
              ply_message("fraction.ply", "line 13: face 0: \"1.5\" is not a vertex index"));
    EXPECT_EQ(error_of("count.ply",
                       "ply\nformat ascii 1.0\n" + tri_header + "0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n"),
              ply_message("count.ply", "line 13: face 0: list \"vertex_indices\" has -3 items"));
}

TEST(PlyErrors, NonFinitePositionsNormalsAndTextureCoordinates) {
    std::string ascii = "ply\nformat ascii 1.0\n" + tri_header;
    EXPECT_EQ(error_of("nan.ply", ascii + "0 0 0\n1 0 0\nnan 1 0\n3 0 1 2\n"),
              ply_message("nan.ply", "line 12: vertex 2 has a non-finite position (nan, 1, 0)"));
    Bytes b(Order::Big);
    for (int v = 0; v < 13; ++v) {
        b.put(v == 12 ? std::numeric_limits<float>::infinity() : static_cast<float>(v));
        b.put(0.0f).put(0.0f);
    }
    b.put(uint8_t{3}).put(int32_t{0}).put(int32_t{1}).put(int32_t{12});
    EXPECT_EQ(error_of("inf.ply", std::string("ply\n") + format_line(Order::Big) +
                                      "element vertex 13\nproperty float x\nproperty float y\n"
                                      "property float z\nelement face 1\n"
                                      "property list uchar int vertex_indices\nend_header\n" +
                                      b.str()),
              ply_message("inf.ply", "vertex 12 has a non-finite position (inf, 0, 0)"));
    std::string with_normals =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
        "property float u\nproperty float v\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    EXPECT_EQ(
        error_of("nan_normal.ply",
                 with_normals + "0 0 0 0 0 1 0 0\n1 0 0 0 -inf 1 0 0\n0 1 0 0 0 1 0 0\n"),
        ply_message("nan_normal.ply", "line 16: vertex 1 has a non-finite normal (0, -inf, 1)"));
    EXPECT_EQ(error_of("nan_uv.ply",
                       with_normals + "0 0 0 0 0 1 0 nan\n1 0 0 0 0 1 0 0\n0 1 0 0 0 1 0 0\n"),
              ply_message("nan_uv.ply",
                          "line 15: vertex 0 has a non-finite texture coordinate (0, nan)"));
}

TEST(PlyErrors, IndicesOutOfRange) {
    EXPECT_EQ(
        error_of("index.ply",
                 "ply\nformat ascii 1.0\n" + tri_header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
        ply_message("index.ply", "line 13: face 0 uses vertex 3, but the file has 3 vertices"));
    Bytes b(Order::Little);
    for (int i = 0; i < 9; ++i) b.put(static_cast<float>(i % 4));
    b.put(uint8_t{3}).put(int32_t{0}).put(int32_t{-1}).put(int32_t{2});
    EXPECT_EQ(error_of("negative.ply",
                       std::string("ply\n") + format_line(Order::Little) + tri_header + b.str()),
              ply_message("negative.ply", "face 0 uses vertex -1, but the file has 3 vertices"));
}

TEST(PlyErrors, NoTriangles) {
    auto no_triangles = [](const std::string& name, const std::string& why) {
        return "mesh file \"" + (out_dir / name).string() + "\" has no triangles" + why;
    };
    EXPECT_EQ(error_of("points.ply",
                       "ply\nformat ascii 1.0\nelement vertex 2\n"
                       "property float x\nproperty float y\nproperty float z\n"
                       "end_header\n0 0 0\n1 1 1\n"),
              no_triangles("points.ply", " (it has no face element: a point cloud?)"));
    EXPECT_EQ(error_of("all_degenerate.ply",
                       "ply\nformat ascii 1.0\n" + tri_header + "0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n"),
              no_triangles("all_degenerate.ply", " (1 degenerate triangle dropped)"));
    EXPECT_EQ(error_of("zero_faces.ply",
                       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                       "property float y\nproperty float z\nelement face 0\n"
                       "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"),
              no_triangles("zero_faces.ply", ""));
}

// ---- Normals for files without them -------------------------------------------------------

TEST(PlyNormals, TheSmoothFastPathGivesTheGeneralPathsNormalsBitForBit) {
    // What io::import_mesh does for a PLY file without normals: compute_normals at 180 degrees
    // without smoothing groups, which takes a lean path of its own. With every face in smoothing
    // group 1 the general path computes the same thing: the results must be identical. A grid
    // of quads whose middle column is duplicated (a seam the weld joins), with a fold, a
    // degenerate sliver and an unused vertex.
    std::string file =
        "ply\nformat ascii 1.0\nelement vertex 17\nproperty float x\n"
        "property float y\nproperty float z\nelement face 10\n"
        "property list uchar int vertex_indices\nend_header\n";
    const float v[17][3] = {{0, 0, 0},     {1, 0, 0.5f}, {1, 0, 0.5f},  {2, 0, 0},  {0, 1, 0.25f},
                            {1, 1, 1},     {1, 1, 1},    {2, 1, -0.5f}, {0, 2, 0},  {1, 2, 0.75f},
                            {1, 2, 0.75f}, {2, 2, 0},    {3, 0, 1},     {3, 1, -2}, {3, 2, 0.5f},
                            {1.5f, 0, 0},  {9, 9, 9}};
    for (const auto& p : v) file += fmt::format("{} {} {}\n", p[0], p[1], p[2]);
    file +=
        "4 0 1 5 4\n4 2 3 7 6\n4 4 5 9 8\n4 6 7 11 10\n4 3 12 13 7\n4 7 13 14 11\n"
        "3 0 15 1\n3 1 2 5\n3 15 3 2\n3 5 6 10\n";
    for (auto weighting : {scene::NormalWeighting::Average, scene::NormalWeighting::Area,
                           scene::NormalWeighting::Angle}) {
        SCOPED_TRACE(scene::to_string(weighting));
        PlyMesh a = read_ply(write_file("seams.ply", file));
        scene::Mesh b = a.mesh;
        EXPECT_TRUE(scene::compute_normals(a.mesh, weighting, 180.0f).empty());
        std::vector<uint32_t> groups(b.triangle_count(), 1);
        scene::compute_normals(b, weighting, 180.0f, groups);
        EXPECT_EQ(a.mesh.indices, b.indices);
        ASSERT_EQ(a.mesh.normals.size(), b.normals.size());
        for (size_t i = 0; i < b.normals.size(); ++i) {
            EXPECT_EQ(std::memcmp(&a.mesh.normals[i], &b.normals[i], sizeof(Vec3)), 0)
                << "vertex " << i << ": " << to_string(a.mesh.normals[i]) << " vs "
                << to_string(b.normals[i]);
        }
    }
}

// ---- Broken files never do worse than throw -----------------------------------------------

/// Reads `bytes` as a PLY file: it must load or throw IoError naming the path.
void expect_loads_or_io_error(const std::string& bytes, const std::string& what) {
    fs::path path = write_file("broken.ply", bytes);
    try {
        read_ply(path);
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos)
            << what << ": " << e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << what << ": an exception other than IoError: " << e.what();
    }
}

TEST(PlyBroken, EveryTruncationLoadsOrGivesAnError) {
    for (std::string encoding : {"ascii", "binary_little_endian", "binary_big_endian"}) {
        std::string file = file_with_extras(encoding);
        for (size_t n = 0; n < file.size(); ++n) {
            expect_loads_or_io_error(file.substr(0, n), encoding + " cut at " + std::to_string(n));
        }
    }
}

TEST(PlyBroken, RandomCorruptionLoadsOrGivesAnError) {
    std::mt19937 rng(7);
    for (std::string encoding : {"ascii", "binary_little_endian", "binary_big_endian"}) {
        const std::string file = file_with_extras(encoding);
        for (int trial = 0; trial < 800; ++trial) {
            std::string broken = file;
            int changes = 1 + static_cast<int>(rng() % 4);
            for (int c = 0; c < changes; ++c) {
                size_t at = rng() % broken.size();
                // Mostly bytes of the data; also digits, spaces and newlines of the header.
                const char pool[] = "0123456789 \n\xff\x80\x01-.e";
                broken[at] = rng() % 2 ? static_cast<char>(rng()) : pool[rng() % (sizeof pool - 1)];
            }
            expect_loads_or_io_error(broken, encoding + " trial " + std::to_string(trial));
        }
    }
}

// ---- Debian's assimp-testmodels ----------------------------------------------------------

fs::path models_dir() {
    if (const char* env = std::getenv("ILLUM_ASSIMP_TESTMODELS")) return env;
    for (const char* dir : {"/usr/share/assimp/models", "/usr/share/assimp-testmodels"}) {
        if (fs::is_directory(dir)) return dir;
    }
    return {};
}

struct AssimpReading {
    long triangles = -1;  ///< -1: assimp cannot read the file
    /// The corners of the triangles, in order, when the file's faces are all triangles (then
    /// aiProcess_Triangulate has nothing to choose).
    std::vector<Vec3> corners;
};

/// Assimp's import of `path` with aiProcess_Triangulate, as io::import_mesh asks.
AssimpReading assimp_reading(const fs::path& path) {
    AssimpReading out;
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(path.string(), aiProcess_Triangulate);
    if (!scene) return out;
    out.triangles = 0;
    bool all_triangles = true;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh& mesh = *scene->mMeshes[m];
        all_triangles &= mesh.mPrimitiveTypes == aiPrimitiveType_TRIANGLE &&
                         !(mesh.mPrimitiveTypes & aiPrimitiveType_NGONEncodingFlag);
        for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
            if (mesh.mFaces[f].mNumIndices != 3) continue;
            ++out.triangles;
            for (unsigned k = 0; k < 3; ++k) {
                const aiVector3D& p = mesh.mVertices[mesh.mFaces[f].mIndices[k]];
                out.corners.emplace_back(p.x, p.y, p.z);
            }
        }
    }
    if (!all_triangles) out.corners.clear();
    return out;
}

TEST(PlyTestModels, EachLoadsWithAssimpsTrianglesOrGivesAnError) {
    fs::path dir = models_dir();
    if (dir.empty()) GTEST_SKIP() << "assimp-testmodels is not installed";
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        std::string ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](char c) { return std::tolower(c); });
        if (e.is_regular_file() && ext == ".ply") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    ASSERT_GE(files.size(), 8u);
    size_t loaded = 0;
    for (const fs::path& file : files) {
        SCOPED_TRACE(file.string());
        AssimpReading assimp = assimp_reading(file);
        long theirs = assimp.triangles;
        try {
            PlyMesh ply = read_ply(file);
            ++loaded;
            EXPECT_GT(ply.mesh.triangle_count(), 0u);
            // assimp keeps degenerate triangles; the reader drops and counts them.
            EXPECT_EQ(static_cast<long>(ply.mesh.triangle_count() + ply.degenerate_triangles),
                      theirs);
            if (!assimp.corners.empty() && ply.degenerate_triangles == 0) {
                // The same corners in the same order. assimp's ascii number parser (fast_atof)
                // can be an ulp off the correctly rounded float that std::from_chars gives.
                ASSERT_EQ(ply.mesh.indices.size(), assimp.corners.size());
                for (size_t c = 0; c < assimp.corners.size(); ++c) {
                    Vec3 ours = ply.mesh.positions[ply.mesh.indices[c]];
                    Vec3 d = glm::abs(ours - assimp.corners[c]);
                    float tolerance = 2e-7f * std::max(1.0f, glm::length(ours));
                    ASSERT_TRUE(d.x <= tolerance && d.y <= tolerance && d.z <= tolerance)
                        << "corner " << c << ": " << to_string(ours) << " vs assimp's "
                        << to_string(assimp.corners[c]);
                }
            }
            std::printf("  %-50s %zu triangles (assimp %ld)\n", fs::relative(file, dir).c_str(),
                        ply.mesh.triangle_count(), theirs);
        } catch (const IoError& e) {
            EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
            // What assimp reads triangles from, so must this reader.
            EXPECT_LE(theirs, 0) << e.what();
            std::printf("  %-50s IoError: %s (assimp: %ld triangles)\n",
                        fs::relative(file, dir).c_str(), e.what(), theirs);
        }
    }
    EXPECT_GE(loaded, 5u);
}

}  // namespace
}  // namespace illum::io
