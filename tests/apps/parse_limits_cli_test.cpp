// End to end through the `illum` binary (issue 11, sections 3, 7 and 8): files nested too
// deeply end in exit 1 with a message (before the nesting guard they ended in SIGSEGV, which
// run() reports as code -1), messages about huge or many mistakes stay short, and --confine
// refuses references outside its folder.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace illum {
namespace {

namespace fs = std::filesystem;

struct CliRun {
    int code = -1;  ///< -1: killed by a signal
    std::string err;
};

class ParseLimitsCli : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::path(ILLUM_TEST_OUTPUT_DIR) / "apps_parse_limits" / info->name();
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
    }
    fs::path write(const std::string& name, const std::string& bytes) const {
        fs::path p = m_dir / name;
        fs::create_directories(p.parent_path());
        std::ofstream(p, std::ios::binary) << bytes;
        return p;
    }
    /// `illum args` in the scratch folder; stderr kept.
    CliRun run(const std::string& args) const {
        fs::path err = m_dir / "stderr.txt";
        std::string cmd = "cd '" + m_dir.string() + "' && '" + std::string(ILLUM_EXE) + "' " +
                          args + " > /dev/null 2> '" + err.string() + "'";
        int status = std::system(cmd.c_str());
        CliRun r;
        r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        std::ifstream in(err, std::ios::binary);
        std::stringstream s;
        s << in.rdbuf();
        r.err = s.str();
        return r;
    }
    fs::path m_dir;
};

std::string repeat(const std::string& s, int n) {
    std::string out;
    out.reserve(s.size() * static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) out += s;
    return out;
}

size_t lines(const std::string& s) {
    size_t n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

TEST_F(ParseLimitsCli, DeepFilesEndInExitOneWithAMessage) {
    write("d.toml", "[a" + repeat(".a", 49999) + "]\n");
    write("k.toml", "a" + repeat(".a", 49999) + " = 1\n");
    write("at.toml", "[[a" + repeat(".a", 49999) + "]]\n");
    write("d.gltf", repeat("[", 200000) + repeat("]", 200000) + "\n");
    write("d.dae",
          "<COLLADA>" + repeat("<node>", 100000) + repeat("</node>", 100000) + "</COLLADA>\n");
    for (const char* file : {"d.toml", "k.toml", "at.toml", "d.gltf", "d.dae"}) {
        CliRun r = run(std::string("render ") + file + " -o out.png");
        EXPECT_EQ(r.code, 1) << file << ": " << r.err;
        EXPECT_NE(r.err.find("nested deeper than 256 levels"), std::string::npos) << r.err;
        EXPECT_LT(r.err.size(), 1000u) << file;
        EXPECT_FALSE(fs::exists(m_dir / "out.png"));
    }
    // explain reads the scene the same way.
    CliRun r = run("explain d.toml --pixel 0,0");
    EXPECT_EQ(r.code, 1) << r.err;
}

TEST_F(ParseLimitsCli, TwoHundredThousandUnknownKeysPrintAScreenful) {
    std::string text = "[camera]\n";
    for (int i = 0; i < 200000; ++i) text += "k" + std::to_string(i) + " = 1\n";
    write("many.toml", text);
    CliRun r = run("render many.toml -o out.png");
    EXPECT_EQ(r.code, 1);
    // 20 errors of three lines (message, excerpt, caret) and the count.
    EXPECT_LE(lines(r.err), 3u * 20u + 2u) << r.err.substr(0, 2000);
    EXPECT_NE(r.err.find("\u2026 and 199,980 more errors"), std::string::npos)
        << r.err.substr(r.err.size() - std::min<size_t>(r.err.size(), 300));
}

TEST_F(ParseLimitsCli, TenMegabyteKeyIsQuotedCut) {
    std::string key(10'000'000, 'k');
    write("key.toml", "[camera]\n" + key + " = 1\n");
    CliRun r = run("render key.toml -o out.png");
    EXPECT_EQ(r.code, 1);
    EXPECT_LT(r.err.size(), 2000u);
    EXPECT_NE(r.err.find("unknown key \"" + std::string(80, 'k') + "\u2026\" in camera"),
              std::string::npos)
        << r.err.substr(0, 600);
}

TEST_F(ParseLimitsCli, TenMegabyteObjTokenIsQuotedCut) {
    std::string token(10'000'000, 'x');
    write("kw.obj", token + " 1\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    CliRun r = run("render kw.obj --width 8 --height 8 -o out.png");
    EXPECT_EQ(r.code, 0) << r.err.substr(0, 600);
    EXPECT_LT(r.err.size(), 2000u);
    EXPECT_NE(r.err.find(std::string(80, 'x') + "\u2026"), std::string::npos);
    write("num.obj", "v 0 0 " + token + "\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    r = run("render num.obj --width 8 --height 8 -o out2.png");
    EXPECT_EQ(r.code, 1);
    EXPECT_LT(r.err.size(), 2000u);
    EXPECT_NE(r.err.find("is not a number"), std::string::npos) << r.err.substr(0, 600);
}

TEST_F(ParseLimitsCli, ConfineRefusesAGltfBufferOutsideTheFolder) {
    std::string bin;
    float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    bin.assign(reinterpret_cast<const char*>(xyz), sizeof xyz);
    write("outside/tri.bin", bin);
    write("job/model.gltf", R"({"asset": {"version": "2.0"}, "scene": 0,
"scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
"meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
"accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
               "min": [0, 0, 0], "max": [1, 1, 0]}],
"bufferViews": [{"buffer": 0, "byteLength": 36}],
"buffers": [{"uri": "../outside/tri.bin", "byteLength": 36}]})");
    write("job/scene.toml", "[[object]]\nshape = \"mesh\"\nfile = \"model.gltf\"\n");
    // Without --confine, sibling folders work.
    CliRun r = run("render job/model.gltf --width 8 --height 8 -o a.png");
    EXPECT_EQ(r.code, 0) << r.err;
    r = run("render job/model.gltf --width 8 --height 8 -o b.png --confine job");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("outside the folder that references are confined to"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("tri.bin"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(m_dir / "b.png"));
    r = run("render job/scene.toml --width 8 --height 8 -o c.png --confine job");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("scene.toml:3:8: error: object[0].file:"), std::string::npos) << r.err;
    r = run("explain job/scene.toml --pixel 0,0 --confine job");
    EXPECT_EQ(r.code, 1) << r.err;
    r = run("render job/scene.toml --width 8 --height 8 -o d.png --confine .");
    EXPECT_EQ(r.code, 0) << r.err;
    // A folder that does not exist is bad usage.
    r = run("render job/scene.toml -o e.png --confine no-such-folder");
    EXPECT_EQ(r.code, 2) << r.err;
}

}  // namespace
}  // namespace illum
