// io/nesting_guard.h: nesting refused before toml++ and assimp see it. Without the guard each
// "TooDeep" file below crashed illum with SIGSEGV (stack overflow inside toml++, rapidjson,
// assimp's Collada, FBX, DirectX and glTF node readers); the CLI tests run them end to end.
#include "io/nesting_guard.h"

#include "core/error.h"
#include "io/mesh_import.h"
#include "io/scene_toml.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace illum::io {
namespace {

namespace fs = std::filesystem;

std::string repeat(const std::string& s, int n) {
    std::string out;
    for (int i = 0; i < n; ++i) out += s;
    return out;
}

/// "a.a.a" with n parts.
std::string dotted(int n) {
    std::string out = "a";
    for (int i = 1; i < n; ++i) out += ".a";
    return out;
}

/// The one diagnostic of check_toml_nesting(text), or an empty one when it passes.
Diagnostic toml_error(const std::string& text) {
    try {
        check_toml_nesting(text, "d.toml");
    } catch (const InputError& e) {
        EXPECT_EQ(e.diagnostics().size(), 1u);
        return e.diagnostics().at(0);
    }
    return {};
}

const int limit = max_nesting_depth;

TEST(TomlNesting, TableHeaderAtTheLimitPassesOneMoreIsRefused) {
    EXPECT_TRUE(toml_error("[" + dotted(limit) + "]\n").message.empty());
    // A key under a 256-part header is level 257.
    EXPECT_FALSE(toml_error("[" + dotted(limit) + "]\nx = 1\n").message.empty());
    Diagnostic d = toml_error("[" + dotted(limit + 1) + "]\n");
    EXPECT_NE(d.message.find("table header nested deeper than 256 levels"), std::string::npos)
        << d.message;
    EXPECT_EQ(d.loc.file, "d.toml");
    EXPECT_EQ(d.loc.line, 1);
    EXPECT_EQ(d.loc.column, 2 + 2 * limit);  // the 257th part
}

TEST(TomlNesting, TheIssuesFiftyThousandDeepHeaderIsRefused) {
    Diagnostic d = toml_error("[" + dotted(50000) + "]\n");
    EXPECT_NE(d.message.find("table header"), std::string::npos);
    // The excerpt is a window of the 100 KB line, not all of it.
    EXPECT_LT(d.to_string().size(), 600u);
}

TEST(TomlNesting, DottedKeysArraysOfTablesArraysAndInlineTables) {
    EXPECT_NE(toml_error(dotted(limit + 1) + " = 1\n").message.find("dotted key"),
              std::string::npos);
    EXPECT_TRUE(toml_error(dotted(limit) + " = 1\n").message.empty());
    // [[a]] is an array and its element table: one level more than [a].
    EXPECT_NE(toml_error("[[" + dotted(limit) + "]]\n").message.find("array-of-tables header"),
              std::string::npos);
    EXPECT_TRUE(toml_error("[[" + dotted(limit - 1) + "]]\n").message.empty());
    // a = [[...]]: a and its array are level 1, the k-th nested array level k.
    EXPECT_NE(toml_error("a = " + repeat("[", limit + 1) + repeat("]", limit + 1) + "\n")
                  .message.find("array nested"),
              std::string::npos);
    EXPECT_TRUE(
        toml_error("a = " + repeat("[", limit) + repeat("]", limit) + "\n").message.empty());
    EXPECT_NE(toml_error("a = " + repeat("{b = ", limit) + "1" + repeat("}", limit) + "\n")
                  .message.find("nested deeper"),
              std::string::npos);
    // Dotted keys inside an inline table count too.
    EXPECT_NE(toml_error("a = {" + dotted(limit) + " = 1}\n").message.find("dotted key"),
              std::string::npos);
    // Levels add up across a header and the keys under it.
    EXPECT_NE(
        toml_error("[" + dotted(200) + "]\n" + dotted(57) + " = 1\n").message.find("dotted key"),
        std::string::npos);
    EXPECT_EQ(toml_error("[" + dotted(200) + "]\n" + dotted(57) + " = 1\n").loc.line, 2);
    EXPECT_TRUE(toml_error("[" + dotted(200) + "]\n" + dotted(56) + " = 1\n").message.empty());
}

TEST(TomlNesting, StringsAndCommentsAreSkipped) {
    std::string deep = repeat("[", 5000);
    std::string curly = repeat("{", 5000);
    EXPECT_TRUE(toml_error("a = \"" + deep + "\"\n").message.empty());
    EXPECT_TRUE(toml_error("a = '" + deep + "'\n").message.empty());
    EXPECT_TRUE(toml_error("a = \"\"\"\n" + deep + "\n\"\"\"\nb = 1\n").message.empty());
    EXPECT_TRUE(toml_error("a = '''\n" + curly + "\n'''\n").message.empty());
    EXPECT_TRUE(toml_error("# " + deep + "\na = 1 # " + curly + "\n").message.empty());
    // Escaped quotes do not end a string; up to two quotes may end a multi-line one.
    EXPECT_TRUE(toml_error("a = \"\\\"" + deep + "\"\n").message.empty());
    EXPECT_TRUE(toml_error("a = \"\"\"x\"\"\"\"\"\nb = '" + deep + "'\n").message.empty());
    // Quoted key parts with dots in them are one part each.
    EXPECT_TRUE(toml_error("[\"" + dotted(5000) + "\"]\n").message.empty());
    // ... but the nesting after a string is still seen.
    EXPECT_FALSE(toml_error("s = \"[[[\"\nt = " + repeat("[", limit + 1) + "\n").message.empty());
}

TEST(TomlNesting, SceneParserRefusesBeforeTomlPlusPlusReadsIt) {
    for (const std::string& text :
         {"[" + dotted(50000) + "]\n", dotted(50000) + " = 1\n", "[[" + dotted(50000) + "]]\n",
          "a = {" + dotted(50000) + " = 1}\n"}) {
        try {
            parse_scene(text, "d.toml", ".");
            ADD_FAILURE() << "accepted";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("nested deeper than 256 levels"),
                      std::string::npos);
        }
    }
}

// ---- model files ----------------------------------------------------------------------------

class ModelNesting : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::path(ILLUM_TEST_OUTPUT_DIR) / "nesting_guard_test" / info->name();
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
    }
    fs::path write(const std::string& name, const std::string& bytes) const {
        fs::path p = m_dir / name;
        std::ofstream(p, std::ios::binary) << bytes;
        return p;
    }
    /// The message of check_model_nesting's InputError for the file, or "" when it passes.
    static std::string error_of(const fs::path& p) {
        try {
            check_model_nesting(p);
        } catch (const InputError& e) {
            return e.what();
        }
        return {};
    }
    fs::path m_dir;
};

/// A glTF 2.0 file whose nodes are `nodes` (a JSON array).
std::string gltf_with_nodes(const std::string& nodes) {
    return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": )" +
           nodes + "}";
}

/// A chain of n nodes, each the only child of the one before.
std::string chain(int n) {
    std::string nodes = "[";
    for (int i = 0; i + 1 < n; ++i) nodes += "{\"children\": [" + std::to_string(i + 1) + "]}, ";
    return nodes + "{}]";
}

TEST_F(ModelNesting, DeepJsonIsRefusedWithItsPlace) {
    std::string e = error_of(write("d.gltf", repeat("[", 200000) + repeat("]", 200000)));
    EXPECT_NE(e.find("d.gltf:1:257: error: JSON array nested deeper than 256 levels"),
              std::string::npos)
        << e;
    EXPECT_LT(e.size(), 600u);
    EXPECT_EQ(error_of(write("ok.gltf", repeat("[", limit) + repeat("]", limit))), "");
    // Brackets inside strings (with escaped quotes) are text.
    EXPECT_EQ(error_of(write("s.gltf", "{\"a\": \"\\\"" + repeat("[", 5000) + "\"}")), "");
}

TEST_F(ModelNesting, GlbJsonChunkIsChecked) {
    std::string json = repeat("[", 1000) + repeat("]", 1000);
    auto u32 = [](uint32_t v) {
        return std::string{static_cast<char>(v), static_cast<char>(v >> 8),
                           static_cast<char>(v >> 16), static_cast<char>(v >> 24)};
    };
    std::string glb = "glTF" + u32(2) + u32(static_cast<uint32_t>(20 + json.size())) +
                      u32(static_cast<uint32_t>(json.size())) + "JSON" + json;
    std::string e = error_of(write("d.glb", glb));
    EXPECT_NE(e.find("d.glb (JSON chunk):1:257: error: JSON array nested deeper"),
              std::string::npos)
        << e;
    // Through import_mesh: an InputError, before assimp reads a byte.
    EXPECT_THROW(import_mesh(m_dir / "d.glb"), InputError);
}

TEST_F(ModelNesting, GltfNodeHierarchyDepthCyclesAndSharedChildren) {
    std::string e = error_of(write("chain.gltf", gltf_with_nodes(chain(100000))));
    EXPECT_NE(e.find("the glTF node hierarchy is deeper than 1024 levels"), std::string::npos) << e;
    EXPECT_EQ(error_of(write("ok.gltf", gltf_with_nodes(chain(max_node_depth + 1)))), "");
    // Leaf first (node k's child is k - 1): each walk up from a node is cut at the limit; walked
    // to the root from every node, this file took 82 s.
    std::string reversed = "[{}";
    for (int i = 1; i < 100000; ++i)
        reversed += ", {\"children\": [" + std::to_string(i - 1) + "]}";
    e = error_of(write("reversed.gltf", gltf_with_nodes(reversed + "]")));
    EXPECT_NE(e.find("the glTF node hierarchy is deeper than 1024 levels"), std::string::npos) << e;
    EXPECT_NE(error_of(write("chain2.gltf", gltf_with_nodes(chain(max_node_depth + 2))))
                  .find("deeper than 1024"),
              std::string::npos);
    e = error_of(write("cycle.gltf", gltf_with_nodes(R"([{"children": [1]}, {"children": [0]}])")));
    EXPECT_NE(e.find("has a cycle through node"), std::string::npos) << e;
    e = error_of(write("self.gltf", gltf_with_nodes(R"([{"children": [0]}])")));
    EXPECT_NE(e.find("has a cycle through node 0"), std::string::npos) << e;
    // 40 levels of a node listed twice as a child: 2^40 copies in assimp (it hung before).
    std::string nodes = "[";
    for (int i = 0; i < 40; ++i) {
        nodes += "{\"children\": [" + std::to_string(i + 1) + ", " + std::to_string(i + 1) + "]}, ";
    }
    e = error_of(write("dag.gltf", gltf_with_nodes(nodes + "{}]")));
    EXPECT_NE(e.find("glTF node 1 is listed twice among node 0's children"), std::string::npos)
        << e;
    // Escaped keys and indices written as floats are what a JSON reader makes of them.
    e = error_of(
        write("esc.gltf", R"({"node\u0073": [{"children": [1.0]}, {"children": [0e0]}]})"));
    EXPECT_NE(e.find("has a cycle"), std::string::npos) << e;
    // glTF 1.0: nodes by id, children as ids.
    e = error_of(
        write("v1.gltf", R"({"nodes": {"a": {"children": ["b"]}, "b": {"children": ["a"]}}})"));
    EXPECT_NE(e.find("has a cycle"), std::string::npos) << e;
}

/// A glTF 2.0 triangle: positions (36 bytes) in buffer view 0, indices (6 bytes) in view 1,
/// with `accessor0`, `view0` and `buffer` replacing their JSON objects when given.
std::string gltf_triangle(const std::string& accessor0 = "", const std::string& view0 = "",
                          const std::string& buffer = "") {
    // 3 vertices (0,0,0) (1,0,0) (0,1,0), then indices 0 1 2 (uint16), padded to 44 bytes.
    const std::string data = "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAA=";
    return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
 "nodes": [{"mesh": 0}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
 "accessors": [)" +
           (accessor0.empty()
                ? R"({"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
   "min": [0, 0, 0], "max": [1, 1, 0]})"
                : accessor0) +
           R"(, {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
 "bufferViews": [)" +
           (view0.empty() ? R"({"buffer": 0, "byteLength": 36})" : view0) +
           R"(, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
 "buffers": [)" +
           (buffer.empty() ? R"({"byteLength": 44, "uri": "data:application/octet-stream;base64,)" +
                                 data + "\"}"
                           : buffer) +
           "]}";
}

// assimp 5.2 trusts these ranges: past them it aborts, dereferences NULL or copies past its
// buffer (tests/data/fuzz-regressions/assimp-open/).
TEST_F(ModelNesting, GltfAccessorsAndBufferViewsMustFitWhatTheyRead) {
    EXPECT_EQ(error_of(write("ok.gltf", gltf_triangle())), "");
    EXPECT_NO_THROW(import_mesh(m_dir / "ok.gltf"));
    std::string e = error_of(write(
        "count.gltf",
        gltf_triangle(R"({"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"})")));
    EXPECT_NE(e.find("count.gltf:3:16: error: glTF accessor 0: 4 elements of 12 bytes from byte "
                     "0 need 48 bytes, more than buffer view 0 holds (36)"),
              std::string::npos)
        << e;
    e = error_of(write(
        "offset.gltf",
        gltf_triangle(
            R"({"bufferView": 0, "byteOffset": 4, "componentType": 5126, "count": 3, "type": "VEC3"})")));
    EXPECT_NE(e.find("need 40 bytes"), std::string::npos) << e;
    e = error_of(write("stride.gltf",
                       gltf_triangle("", R"({"buffer": 0, "byteLength": 36, "byteStride": 16})")));
    EXPECT_NE(e.find("need 44 bytes"), std::string::npos) << e;
    e = error_of(write("view.gltf",
                       gltf_triangle("", R"({"buffer": 0, "byteOffset": 10, "byteLength": 36})")));
    EXPECT_NE(e.find("glTF buffer view 0: bytes 10 to 46 are past the end of buffer 0 (44 bytes)"),
              std::string::npos)
        << e;
    e = error_of(write("nobuffer.gltf", gltf_triangle("", R"({"buffr": 0, "byteLength": 36})")));
    EXPECT_NE(e.find("glTF buffer view 0 names no buffer of the file"), std::string::npos) << e;
    e = error_of(write(
        "noview.gltf",
        gltf_triangle(R"({"bufferView": 7, "componentType": 5126, "count": 3, "type": "VEC3"})")));
    EXPECT_NE(e.find("names buffer view 7, which the file does not have"), std::string::npos) << e;
    e = error_of(write(
        "type.gltf",
        gltf_triangle(R"({"bufferView": 0, "componentType": 5127, "count": 3, "type": "VEC3"})")));
    EXPECT_NE(e.find("componentType 5127 is not one of"), std::string::npos) << e;
    e = error_of(write(
        "vec.gltf",
        gltf_triangle(R"({"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC5"})")));
    EXPECT_NE(e.find("\"type\" must be one of SCALAR"), std::string::npos) << e;
    e = error_of(write(
        "neg.gltf",
        gltf_triangle(R"({"bufferView": 0, "componentType": 5126, "count": -3, "type": "VEC3"})")));
    EXPECT_NE(e.find("glTF accessor 0: \"count\" must be a non-negative integer"),
              std::string::npos)
        << e;
    e = error_of(write("short.gltf",
                       gltf_triangle("", "", R"({"byteLength": 44, "uri": "data:;base64,AAAA"})")));
    EXPECT_NE(e.find("glTF buffer 0: its data URI holds 3 bytes, less than its byteLength 44"),
              std::string::npos)
        << e;
    // Accessors without a buffer view (zeros, or sparse or compressed data) are assimp's.
    EXPECT_EQ(
        error_of(write("noview-ok.gltf",
                       gltf_triangle(R"({"componentType": 5126, "count": 3, "type": "VEC3"})"))),
        "");
    // glTF 1.0: ids, and the stride on the accessor.
    e = error_of(write("v1.gltf", R"({"accessors": {"a": {"bufferView": "v", "byteStride": 16,
 "componentType": 5126, "count": 3, "type": "VEC3"}}, "bufferViews": {"v": {"buffer": "b",
 "byteLength": 36}}, "buffers": {"b": {"byteLength": 36, "uri": "b.bin"}}})"));
    EXPECT_NE(e.find("glTF accessor a: 3 elements of 12 bytes from byte 0 need 44 bytes, more "
                     "than buffer view v holds (36)"),
              std::string::npos)
        << e;
}

TEST_F(ModelNesting, XmlFbxAndDirectXBlocks) {
    std::string dae = "<?xml version=\"1.0\"?>\n<!-- <a><a><a> -->\n<COLLADA>" +
                      repeat("<node a=\"<>\">", 100000) + repeat("</node>", 100000) +
                      "</COLLADA>\n";
    std::string e = error_of(write("d.dae", dae));
    EXPECT_NE(e.find("d.dae:3:"), std::string::npos) << e;
    EXPECT_NE(e.find("XML element nested deeper than 256 levels"), std::string::npos) << e;
    EXPECT_EQ(error_of(write("ok.dae", "<a>" + repeat("<b/>", 100000) + "<![CDATA[" +
                                           repeat("<c>", 1000) + "]]></a>")),
              "");
    e = error_of(write("d.fbx", "; FBX 7.4.0 project file\n; {{{{{{\nA: {" +
                                    repeat("B: {", 100000) + repeat("}", 100001) + "\n"));
    EXPECT_NE(e.find("d.fbx:3:"), std::string::npos) << e;
    EXPECT_NE(e.find("FBX block nested deeper"), std::string::npos) << e;
    e = error_of(write("d.x", "xof 0303txt 0032\n// {{{{\n" + repeat("Frame a {", 100000) +
                                  repeat("}", 100000) + "\n"));
    EXPECT_NE(e.find("DirectX block nested deeper"), std::string::npos) << e;
}

TEST_F(ModelNesting, SceneFileNamingADeepModelReportsItAtTheObject) {
    write("d.gltf", repeat("[", 200000) + repeat("]", 200000));
    fs::path scene = write("s.toml", "[[object]]\nshape = \"mesh\"\nfile = \"d.gltf\"\n");
    try {
        load_scene(scene);
        ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
        std::string what = e.what();
        EXPECT_NE(what.find("s.toml:3:8: error: object[0].file: "), std::string::npos) << what;
        EXPECT_NE(what.find("d.gltf:1:257: JSON array nested deeper"), std::string::npos) << what;
    }
}

}  // namespace
}  // namespace illum::io
