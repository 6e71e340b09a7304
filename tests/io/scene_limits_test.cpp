// The loader's bounds (issue 11, section 4): the memory estimate checked before any mesh is built
// or texture decoded, the caps on the scene file itself and on the counts of its entries.
#include "core/error.h"
#include "io/scene_toml.h"
#include "scene/limits.h"
#include "scene/memory.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/resource.h>
#include <sys/stat.h>

namespace illum::io {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
    fs::path dir = fs::path(ILLUM_TEST_OUTPUT_DIR) / "io_limits";
    fs::create_directories(dir);
    fs::path p = dir / name;
    fs::remove(p);
    return p;
}

SceneLoadOptions limited(uint64_t bytes) {
    SceneLoadOptions o;
    o.memory = scene::MemoryBudget{bytes, "--memory-limit"};
    return o;
}

std::string spheres(int count, int divisions) {
    std::string text;
    for (int i = 0; i < count; ++i) {
        text += "[[object]]\nname = \"s" + std::to_string(i) +
                "\"\nshape = \"sphere\"\nstacks = " + std::to_string(divisions) +
                "\nslices = " + std::to_string(divisions) + "\n";
    }
    return text;
}

std::string refusal(const std::string& text, const SceneLoadOptions& options) {
    try {
        parse_scene(text, "test.toml", ".", nullptr, options);
    } catch (const scene::MemoryLimitError& e) {
        return e.what();
    }
    return "(not refused)";
}

TEST(SceneLimits, RefusesSpheresOverTheBudgetNamingTheLargest) {
    std::string m = refusal(spheres(3, 1024) + "[[object]]\nname = \"tiny\"\nshape = \"cube\"\n",
                            limited(uint64_t{64} << 20));
    EXPECT_EQ(m.find("loading test.toml needs ~"), 0u) << m;
    EXPECT_NE(m.find("over the 64.0 MB memory limit (--memory-limit)"), std::string::npos) << m;
    EXPECT_NE(m.find("object[0] \"s0\" (sphere, 1024 x 1024 stacks x slices, 2095104 triangles): "),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("building the largest mesh (temporaries): "), std::string::npos) << m;
    EXPECT_NE(m.find("; and 2 more"), std::string::npos) << m;  // the cube, the records
    // Within the budget: loads.
    EXPECT_EQ(parse_scene(spheres(3, 64), "test.toml", ".", nullptr, limited(uint64_t{1} << 30))
                  .objects.size(),
              3u);
}

TEST(SceneLimits, TheParsedTextCountsBeforeParsing) {
    std::string text(1 << 20, '#');  // a comment of 1 MiB: ~24 MB as toml++'s tree
    std::string m = refusal(text, limited(uint64_t{8} << 20));
    EXPECT_EQ(m.find("parsing test.toml needs ~24.0 MB, over the 8.0 MB memory limit"), 0u) << m;
}

TEST(SceneLimits, SubdivisionCountsFourfoldPerLevel) {
    std::string text = "[[object]]\nshape = \"cube\"\nsubdivide = 8\n";
    std::string m = refusal(text, limited(uint64_t{32} << 20));
    EXPECT_NE(m.find("(cube, 8 subdivision levels, 786432 triangles)"), std::string::npos) << m;
}

TEST(SceneLimits, RenderBuffersCountWhenTheRendererIsKnown) {
    SceneLoadOptions o = limited(uint64_t{256} << 20);
    EXPECT_NO_THROW(
        parse_scene("[image]\nwidth = 4000\nheight = 4000\n", "t.toml", ".", nullptr, o));
    o.render = scene::RenderKind::Path;  // 16 M pixels x 84 bytes = 1.3 GB of film
    std::string m = refusal("[image]\nwidth = 4000\nheight = 4000\n", o);
    EXPECT_EQ(m.find("rendering test.toml needs ~"), 0u) << m;
    EXPECT_NE(m.find("frame buffers (4000 x 4000): 1.3 GB"), std::string::npos) << m;
    // A flag's size replaces the file's before the estimate: it is a key override.
    const std::vector<KeyOverride> flags = {{"image.width", "100", "--width"},
                                            {"image.height", "100", "--height"}};
    EXPECT_NO_THROW(parse_scene_with("[image]\nwidth = 4000\nheight = 4000\n", "t.toml", ".", flags,
                                     nullptr, o));
}

// The 2.3 KB file of issue 11: 40 spheres of 4096 x 4096 want ~70 GB. The default budget (75 %
// of this machine's memory) refuses it before a single sphere is built: the process's peak RSS
// stays far below even one sphere (33 M triangles, ~1.5 GB).
TEST(SceneLimits, SeventyGigabyteFileIsRefusedWithoutAllocating) {
    if (scene::default_memory_limit() > (uint64_t{60} << 30)) {
        GTEST_SKIP() << "this machine's default budget would accept 70 GB";
    }
    std::string text = spheres(40, 4096);
    std::string m = refusal(text, SceneLoadOptions{});
    EXPECT_NE(m.find("needs ~"), std::string::npos) << m;
    EXPECT_NE(m.find("(the default, 75 % of physical memory; --memory-limit)"), std::string::npos)
        << m;
    EXPECT_NE(m.find("and 38 more"), std::string::npos) << m;
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    EXPECT_LT(usage.ru_maxrss, 512 * 1024) << "peak RSS " << usage.ru_maxrss << " KB";
}

// A PNG whose header says 16000 x 16000 (a 730 KB file can decode to 3 GB of float texels): the
// header alone decides, so the body need not even be there.
TEST(SceneLimits, TextureSizeFromTheHeaderBeforeDecoding) {
    fs::path png = scratch("big.png");
    {
        std::ofstream out(png, std::ios::binary);
        const unsigned char header[] = {0x89, 'P',  'N', 'G', '\r', '\n', 0x1a, '\n', 0,
                                        0,    0,    13,  'I', 'H',  'D',  'R',  0,    0,
                                        0x3e, 0x80, 0,   0,   0x3e, 0x80,  // 16000 x 16000
                                        8,    2,    0,   0,   0,    0,    0,    0,    0};
        out.write(reinterpret_cast<const char*>(header), sizeof header);
    }
    std::string text = "[material.m]\ntexture = \"" + png.string() +
                       "\"\n[[object]]\nshape = \"plane\"\nmaterial = \"m\"\n";
    std::string m = refusal(text, limited(uint64_t{1} << 30));
    EXPECT_NE(m.find("texture \"big.png\" (16000 x 16000): 5.2 GB"), std::string::npos) << m;
}

TEST(SceneLimits, CountsAreBounded) {
    std::string text;
    for (int i = 0; i <= scene::max_lights; ++i) text += "[[light]]\n";
    try {
        parse_scene(text, "test.toml", ".");
        FAIL() << "not refused";
    } catch (const InputError& e) {
        std::string m = e.what();
        EXPECT_NE(m.find("test.toml:1:1: error: light: 4097 entries; at most 4096 are allowed"),
                  std::string::npos)
            << m;
    }
}

std::string io_error(const fs::path& p) {
    try {
        load_scene(p);
    } catch (const IoError& e) {
        return e.what();
    }
    return "(no IoError)";
}

TEST(SceneLimits, SceneFileMustBeARegularFileOfBoundedSize) {
    EXPECT_EQ(
        io_error("/dev/zero"),
        "cannot open scene file \"/dev/zero\": not a regular file (a FIFO, socket or device)");
    fs::path fifo = scratch("fifo.toml");
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    // Opening a FIFO for reading would block until a writer comes: refused before opening.
    EXPECT_NE(io_error(fifo).find("not a regular file"), std::string::npos);
    fs::path dir = scratch("folder.toml");
    fs::create_directories(dir);
    EXPECT_NE(io_error(dir).find("is a directory"), std::string::npos);
    fs::path big = scratch("big.toml");
    { std::ofstream(big) << "# big\n"; }
    fs::resize_file(big, static_cast<uintmax_t>(scene::max_scene_file_bytes) + 1);  // sparse
    EXPECT_EQ(io_error(big), "scene file \"" + big.string() +
                                 "\" is 64.0 MB; at most 64.0 MB are allowed (meshes belong in "
                                 "mesh files)");
    fs::remove(big);
}

}  // namespace
}  // namespace illum::io
