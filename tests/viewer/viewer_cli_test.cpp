// The illum-view binary, headless: `illum-view SCENE --screenshot out.png` against
// `illum render SCENE -o ref.png` on the example scene files, once with no display at all (EGL
// surfaceless) and once under `xvfb-run -a` (a hidden GLFW window on Xvfb), where xvfb-run is
// installed. Same criterion as viewer_gl_test: every channel within 1/255 on 99.9 % of pixels.
#include "conformance/compare.h"
#include "io/image_io.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace illum::test {
namespace {

namespace fs = std::filesystem;

struct RunResult {
    int code = -1;
    std::string output;  ///< stdout and stderr
};

RunResult run(const std::string& command) {
    RunResult r;
    // One log per process and call: ctest runs the tests of this file in parallel processes.
    static int calls = 0;
    fs::path log = fs::path(ILLUM_TEST_OUTPUT_DIR) / ("viewer_cli_" + std::to_string(::getpid()) +
                                                      "_" + std::to_string(++calls) + ".log");
    int status = std::system((command + " > '" + log.string() + "' 2>&1").c_str());
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream in(log);
    std::ostringstream s;
    s << in.rdbuf();
    r.output = s.str();
    in.close();
    fs::remove(log);
    return r;
}

bool have_xvfb_run() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

std::string no_display() { return "env -u DISPLAY -u WAYLAND_DISPLAY "; }

fs::path out_dir(const std::string& name) {
    fs::path dir = fs::path(ILLUM_TEST_OUTPUT_DIR) / "viewer_cli" / name;
    fs::create_directories(dir);
    return dir;
}

std::string example(const std::string& name) {
    return std::string(ILLUM_SOURCE_DIR) + "/examples/lecture/" + name + ".toml";
}

void expect_matches_illum_render(const std::string& prefix, const std::string& scene,
                                 const std::string& name, const std::string& size_flags = "") {
    fs::path dir = out_dir(name);
    fs::path ref = dir / "illum.png", shot = dir / "view.png";
    RunResult r = run(std::string(ILLUM_EXE) + " render '" + scene + "' -o '" + ref.string() +
                      "' " + size_flags);
    ASSERT_EQ(r.code, 0) << r.output;
    r = run(prefix + ILLUM_VIEW_EXE + " '" + scene + "' --screenshot '" + shot.string() + "' " +
            size_flags);
    ASSERT_EQ(r.code, 0) << r.output;
    image::Image a = io::read_image(shot), b = io::read_image(ref);
    ASSERT_EQ(a.width, b.width);
    ASSERT_EQ(a.height, b.height);
    Comparison cmp = compare_unorm8(a, b);
    std::printf("%-28s %s\n", name.c_str(), cmp.to_string().c_str());
    EXPECT_GE(cmp.fraction_within, 0.999) << name << ": " << cmp.to_string() << "; in " << dir;
}

TEST(ViewerCli, ScreenshotWithoutDisplayMatchesIllumRender) {
    for (const char* name : {"all-three", "flat", "gouraud", "spot-light", "textured",
                             "emission-ambient", "blinn-phong-lobe"}) {
        expect_matches_illum_render(no_display(), example(name), std::string("egl_") + name);
    }
}

TEST(ViewerCli, ScreenshotSizeFlags) {
    expect_matches_illum_render(no_display(), example("phong"), "egl_phong_size",
                                "--width 200 --height 120");
    image::Image a = io::read_image(out_dir("egl_phong_size") / "view.png");
    EXPECT_EQ(a.width, 200);
    EXPECT_EQ(a.height, 120);
}

TEST(ViewerCli, ScreenshotUnderXvfbMatchesIllumRender) {
    if (!have_xvfb_run()) GTEST_SKIP() << "xvfb-run is not installed (Debian package xvfb)";
    for (const char* name : {"all-three", "gouraud", "textured"}) {
        expect_matches_illum_render("xvfb-run -a ", example(name), std::string("xvfb_") + name);
    }
}

TEST(ViewerCli, BadSceneIsReportedWithItsPosition) {
    fs::path dir = out_dir("bad_scene");
    fs::path scene = dir / "bad.toml";
    std::ofstream(scene) << "[render]\nshading = \"flaat\"\n";
    RunResult r = run(no_display() + ILLUM_VIEW_EXE + " '" + scene.string() + "' --screenshot '" +
                      (dir / "x.png").string() + "'");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("bad.toml:2:"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST(ViewerCli, BrokenShaderIsReported) {
    fs::path dir = out_dir("bad_shader");
    for (const auto& e :
         fs::directory_iterator(fs::path(ILLUM_SOURCE_DIR) / "apps/illum-view/shaders")) {
        fs::copy_file(e.path(), dir / e.path().filename(), fs::copy_options::overwrite_existing);
    }
    std::ofstream(dir / "scene.frag", std::ios::app) << "\nnot glsl\n";
    RunResult r = run(no_display() + ILLUM_VIEW_EXE + " '" + example("phong") + "' --shaders '" +
                      dir.string() + "' --screenshot '" + (dir / "x.png").string() + "'");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("cannot compile"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("scene.frag"), std::string::npos) << r.output;
}

TEST(ViewerCli, UsageErrors) {
    RunResult r = run(std::string(ILLUM_VIEW_EXE) + " --screenshot x.png");
    EXPECT_EQ(r.code, 2) << r.output;
    r = run(std::string(ILLUM_VIEW_EXE) + " --no-such-flag");
    EXPECT_EQ(r.code, 2) << r.output;
}

// The viewer applies the limits of `illum render` (issue 11, section 4): the same image-size
// rule and memory budget, checked before anything is drawn.
TEST(ViewerCli, SameLimitsAsIllumRender) {
    fs::path dir = out_dir("limits");
    std::string shot = " --screenshot '" + (dir / "x.png").string() + "'";
    RunResult r = run(no_display() + ILLUM_VIEW_EXE + " '" + example("phong") + "'" + shot +
                      " --width 32768 --height 32768");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("at most 268435456 (2^28) pixels are allowed"), std::string::npos)
        << r.output;
    r = run(no_display() + ILLUM_VIEW_EXE + " '" + example("phong") + "'" + shot +
            " --memory-limit 1M");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("over the 1.0 MB memory limit (--memory-limit)"), std::string::npos)
        << r.output;
    // A size flag that makes the frame too large for the budget: refused before drawing.
    r = run(no_display() + ILLUM_VIEW_EXE + " '" + example("phong") + "'" + shot +
            " --width 16384 --height 16384 --memory-limit 1G");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("frame buffers (16384 x 16384)"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "x.png"));
    r = run(no_display() + ILLUM_VIEW_EXE + " '" + example("phong") + "'" + shot +
            " --memory-limit lots");
    EXPECT_EQ(r.code, 2) << r.output;
}

}  // namespace
}  // namespace illum::test
