// `illum --memory-limit` and the limits shared by the flags, the scene file and --vary (issue
// 11, section 4): refusals before the work starts, with their exit codes and messages.
#include "scene/memory.h"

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

struct RunResult {
    int code = -1;
    std::string err;
};

class MemoryLimitCli : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::path(ILLUM_TEST_OUTPUT_DIR) / "apps-memory" / info->name();
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
    }

    fs::path scene(const std::string& name, const std::string& text) const {
        fs::path p = m_dir / name;
        std::ofstream(p, std::ios::binary) << text;
        return p;
    }

    RunResult run(const std::string& args) const {
        fs::path err = m_dir / "stderr.txt";
        std::string cmd = "cd '" + m_dir.string() + "' && '" + std::string(ILLUM_EXE) + "' " +
                          args + " > /dev/null 2> '" + err.string() + "'";
        int status = std::system(cmd.c_str());
        RunResult r;
        r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        std::ifstream in(err);
        std::stringstream s;
        s << in.rdbuf();
        r.err = s.str();
        return r;
    }

    fs::path m_dir;
};

const std::string ball = R"([image]
width = 32
height = 24
[[light]]
position = [0, 0, 5, 1]
[[object]]
name = "ball"
shape = "sphere"
stacks = 256
slices = 256
)";

TEST_F(MemoryLimitCli, RefusesARenderOverTheLimitNamingTheBiggestConsumers) {
    fs::path s = scene("ball.toml", ball);
    RunResult r = run("render ball.toml -o out.png --memory-limit 8M");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("illum: error: rendering " + s.filename().string()), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("over the 8.0 MB memory limit (--memory-limit): "), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("object[0] \"ball\" (sphere, 256 x 256 stacks x slices, 130560 "
                         "triangles)"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(m_dir / "out.png"));
    // The same with room, and with the limit off.
    EXPECT_EQ(run("render ball.toml -o out.png --memory-limit 1G").code, 0);
    EXPECT_EQ(run("render ball.toml -o out.png --memory-limit none").code, 0);
    EXPECT_EQ(run("render ball.toml -o out.png --memory-limit 0").code, 0);
}

TEST_F(MemoryLimitCli, TheTracersNeedMoreThanTheRasterizer) {
    scene("block.toml", R"([image]
width = 32
height = 24
[[light]]
position = [0, 0, 5, 1]
[[object]]
shape = "cube"
subdivide = 7
)");
    // 196608 triangles: the rasterizer's arrays (~10 MB) with the mesh and the process fit 48 MB;
    // the tracers' Embree scene (200 bytes a triangle, 39 MB) with the rest does not.
    EXPECT_EQ(run("render block.toml -o a.png --memory-limit 48M").code, 0);
    RunResult r = run("render block.toml -o b.png --renderer whitted --memory-limit 48M");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("the Whitted tracer's (Embree BVH) structures for 196608 triangles"),
              std::string::npos)
        << r.err;
    r = run("render block.toml -o b.png --renderer path --memory-limit 48M");
    EXPECT_EQ(r.code, 1) << r.err;
    r = run("explain block.toml --pixel 1,1 --renderer whitted --memory-limit 48M");
    EXPECT_EQ(r.code, 1) << r.err;
}

TEST_F(MemoryLimitCli, AFlagsImageSizeCountsToo) {
    scene("ball.toml", ball);
    RunResult r =
        run("render ball.toml -o out.png --renderer path --width 8000 --height 8000 "
            "--memory-limit 2G");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("frame buffers (8000 x 8000): 5.0 GB"), std::string::npos) << r.err;
}

TEST_F(MemoryLimitCli, BadLimitIsAUsageError) {
    scene("ball.toml", ball);
    RunResult r = run("render ball.toml --memory-limit lots");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("\"lots\" is not a memory size such as 4G, 512M, 100k or none"),
              std::string::npos)
        << r.err;
}

// The 2.3 KB file of issue 11 with the real default: refused at once, not after building 70 GB
// of spheres (which on this machine would end in the OOM killer).
TEST_F(MemoryLimitCli, SeventyGigabytesOfSpheresAreRefusedByDefault) {
    if (scene::default_memory_limit() > (uint64_t{60} << 30)) {
        GTEST_SKIP() << "this machine's default budget would accept it";
    }
    std::string text;
    for (int i = 0; i < 40; ++i) {
        text += "[[object]]\nname = \"sphere" + std::to_string(i) +
                "\"\nshape = \"sphere\"\nstacks = 4096\nslices = 4096\n";
    }
    scene("spheres.toml", text);
    RunResult r = run("render spheres.toml -o out.png");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("memory limit (the default, 75 % of physical memory; --memory-limit): "),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("object[0] \"sphere0\" (sphere, 4096 x 4096 stacks x slices, 33546240 "
                         "triangles): 896.2 MB"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("; and "), std::string::npos) << r.err;
}

TEST_F(MemoryLimitCli, ImageSizeLimitIsTheSameForFlagsAndFile) {
    scene("ball.toml", ball);
    // The flags are key overrides through the scene reader: its message, named after the flag,
    // and exit code 2 (bad usage, found before the file is read).
    RunResult r = run("render ball.toml --width 32768 --height 32768");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("--height: image: 32768 x 32768 = 1073741824 pixels is too large; at "
                         "most 268435456 (2^28) pixels are allowed"),
              std::string::npos)
        << r.err;
    r = run("render ball.toml --width 32769");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("--width: image.width: 32769 is out of range; allowed [1, 32768]"),
              std::string::npos)
        << r.err;
    scene("wide.toml", "[image]\nwidth = 32769\nheight = 1\n");
    r = run("render wide.toml");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("image.width: 32769 is out of range; allowed [1, 32768]"),
              std::string::npos)
        << r.err;
    scene("big.toml", "[image]\nwidth = 32768\nheight = 32768\n");
    r = run("render big.toml");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("at most 268435456 (2^28) pixels are allowed"), std::string::npos)
        << r.err;
    // --vary goes through the scene file's checks.
    r = run("compare ball.toml --vary width=32,40000 -o s.png");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("image.width: 40000 is out of range; allowed [1, 32768]"),
              std::string::npos)
        << r.err;
}

TEST_F(MemoryLimitCli, SceneFileThatIsNotARegularFile) {
    RunResult r = run("render /dev/zero -o out.png");
    EXPECT_EQ(r.code, 1) << r.err;
    r = run("render /dev/zero.toml -o out.png");
    EXPECT_EQ(r.code, 1) << r.err;
    fs::create_directories(m_dir / "dir.toml");
    r = run("render dir.toml -o out.png");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
    ASSERT_EQ(std::system(("mkfifo '" + (m_dir / "fifo.toml").string() + "'").c_str()), 0);
    r = run("render fifo.toml -o out.png");  // would block forever if opened
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("not a regular file (a FIFO, socket or device)"), std::string::npos)
        << r.err;
    r = run("compare fifo.toml --vary shading=flat,phong -o s.png");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
}

TEST_F(MemoryLimitCli, CompareIsBounded) {
    scene("ball.toml", ball);
    std::string values;
    for (int i = 0; i < 10000; ++i) values += std::string(i ? "," : "") + std::to_string(i);
    RunResult r = run("compare ball.toml --vary shininess=" + values + " -o s.png");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("--vary: 1 x 10000 = 10000 renders; a sheet holds at most 1024"),
              std::string::npos)
        << r.err;
    std::string two;
    for (int i = 0; i < 200; ++i) two += std::string(i ? "," : "") + std::to_string(i);
    r = run("compare ball.toml --vary shininess=" + two + " --vary specular=" + two + " -o s.png");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("200 x 200 = 40000 renders"), std::string::npos) << r.err;
    // Within the count, but the sheet itself over the image limit: 32 columns of 2048 px.
    std::string cols;
    for (int i = 0; i < 32; ++i) cols += std::string(i ? "," : "") + std::to_string(i);
    r = run("compare ball.toml --vary shininess=" + cols + " --width 2048 --height 8 -o s.png");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("--vary: the sheet of 32 renders would be width "), std::string::npos)
        << r.err;
    // Under the memory limit as a whole: every render kept until the sheet is written.
    r = run("compare ball.toml --vary shininess=1,2,3,4,5,6,7,8 --memory-limit 36M -o s.png");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("the comparison sheet needs ~"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(m_dir / "s.png"));
    EXPECT_EQ(run("compare ball.toml --vary shininess=1,2 -o s.png").code, 0);
}

}  // namespace
}  // namespace illum
