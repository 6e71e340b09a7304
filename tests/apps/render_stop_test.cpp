// `illum render --renderer whitted|raster` and `illum compare` under a real SIGINT or SIGTERM:
// the built binary (ILLUM_EXE) runs a long render as a child process; once its handlers are in
// place the test signals it and checks exit code 3, the message, and that nothing was written
// (an existing output file keeps its bytes, no temporary file is left). Also the Whitted
// tracer's bounded worst case through `illum explain --json`.
#include "mini_json.h"
#include "support/stop_signals.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace illum {
namespace {

namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;

const std::string worst_case_scene = ILLUM_SOURCE_DIR "/tests/data/scenes/whitted_worst_case.toml";

std::string read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

void write_file(const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
}

/// A plane under 64 lights, Phong shading: a raster render whose cost is in its pixels (the
/// scene loads at once), so that it is still rendering when the signal comes.
std::string many_lights_scene() {
    std::string s =
        "[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 0]\n[render]\nshading = \"phong\"\n";
    for (int i = 0; i < 64; ++i) {
        s += "[[light]]\nposition = [" + std::to_string(i % 8 - 4) + ", " +
             std::to_string(i / 8 - 4) + ", 2, 1]\ndiffuse = 0.01\nspecular = 0.01\n";
    }
    s += "[material.m]\ndiffuse = 0.5\nshininess = 20\n"
         "[[object]]\nshape = \"plane\"\nrotate = [90, 0, 0]\nscale = [10, 1, 10]\n"
         "material = \"m\"\n";
    return s;
}

struct Outcome {
    bool exited = false;  ///< exited normally (not by a signal, not killed by the time limit)
    int code = -1;
    double seconds_after_signal = 0.0;
    std::string err;
};

class RenderStop : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::path(ILLUM_TEST_OUTPUT_DIR) / "apps" / info->name();
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
    }

    fs::path dir() const { return m_dir; }

    /// Runs `illum args` in the scratch folder, sends `sig` once its handlers are installed
    /// (within 60 s; a render that ends before that fails the test) and waits at most
    /// `limit_s` for it to exit (a guard against hanging, not a timing requirement).
    Outcome run_and_signal(const std::vector<std::string>& args, int sig, double limit_s = 60) {
        std::vector<std::string> all = {ILLUM_EXE};
        all.insert(all.end(), args.begin(), args.end());
        std::vector<char*> argv;
        for (std::string& a : all) argv.push_back(a.data());
        argv.push_back(nullptr);
        const std::string err_path = (m_dir / "stderr.txt").string();
        const std::string out_path = (m_dir / "stdout.txt").string();
        const std::string cwd = m_dir.string();
        pid_t pid = fork();
        if (pid == 0) {
            if (chdir(cwd.c_str()) != 0) _exit(126);
            int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            if (out < 0 || err < 0) _exit(126);
            dup2(out, 1);
            dup2(err, 2);
            execv(argv[0], argv.data());
            _exit(127);
        }
        Outcome o;
        if (pid < 0) return o;
        int status = 0;
        auto start = clock_type::now();
        auto elapsed = [](clock_type::time_point t) {
            return std::chrono::duration<double>(clock_type::now() - t).count();
        };
        bool ready = false;
        while (elapsed(start) < 60) {
            if (waitpid(pid, &status, WNOHANG) == pid) break;  // ended before the signal
            if ((ready = test::catches_stop_signals(pid))) break;
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        if (!ready) {
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            ADD_FAILURE() << "illum ended, or never installed its handlers, before the signal";
            o.err = read_file(err_path);
            return o;
        }
        kill(pid, sig);
        auto signalled = clock_type::now();
        bool done = false;
        while (elapsed(signalled) < limit_s) {
            if (waitpid(pid, &status, WNOHANG) == pid) {
                done = true;
                break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        o.seconds_after_signal = elapsed(signalled);
        if (!done) {
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
        }
        o.exited = done && WIFEXITED(status);
        o.code = o.exited ? WEXITSTATUS(status) : -1;
        o.err = read_file(err_path);
        return o;
    }

    /// Renders `scene_text` (or `scene_path`) into an existing out.png, signals it, and checks
    /// that illum exits 3 with the message and writes nothing.
    void expect_stop_writes_nothing(const std::vector<std::string>& args, int sig,
                                    const std::string& what) {
        const fs::path out = m_dir / "out.png";
        const std::string old_bytes = "not a PNG: the output of an earlier render";
        write_file(out, old_bytes);
        std::vector<std::string> all = args;
        all.insert(all.end(), {"-o", "out.png"});
        Outcome o = run_and_signal(all, sig);
        ASSERT_TRUE(o.exited) << "killed or hung; stderr: " << o.err;
        EXPECT_EQ(o.code, 3) << o.err;
        const std::string name = sig == SIGINT ? "SIGINT" : "SIGTERM";
        EXPECT_NE(o.err.find("illum: interrupted by " + name + " before the " + what +
                             " was complete; nothing written"),
                  std::string::npos)
            << o.err;
        EXPECT_EQ(read_file(out), old_bytes);
        for (const auto& entry : fs::directory_iterator(m_dir)) {
            std::string f = entry.path().filename().string();
            EXPECT_TRUE(f == "out.png" || f == "stderr.txt" || f == "stdout.txt" ||
                        f == "lights.toml")
                << "left behind: " << f;
        }
        std::printf("  %s stopped %.3f s after the signal\n", name.c_str(), o.seconds_after_signal);
    }

    void write_many_lights() const { write_file(m_dir / "lights.toml", many_lights_scene()); }

private:
    fs::path m_dir;
};

// The worst-case scene traces 1024 rays per camera sample: 320 x 240 at aa 2 is some 3e8 rays,
// far longer than the moment the test waits for the handlers.
const std::vector<std::string> long_whitted = {
    "render", worst_case_scene, "--renderer", "whitted", "--width",
    "320",    "--height",       "240",        "--aa",    "2"};
const std::vector<std::string> long_raster = {"render",   "lights.toml", "--width", "1200",
                                              "--height", "1200",        "--aa",    "2"};

TEST_F(RenderStop, SigintStopsAWhittedRenderAndWritesNothing) {
    expect_stop_writes_nothing(long_whitted, SIGINT, "image");
}

TEST_F(RenderStop, SigtermStopsAWhittedRenderAndWritesNothing) {
    expect_stop_writes_nothing(long_whitted, SIGTERM, "image");
}

TEST_F(RenderStop, SigintStopsARasterRenderAndWritesNothing) {
    write_many_lights();
    expect_stop_writes_nothing(long_raster, SIGINT, "image");
}

TEST_F(RenderStop, SigtermStopsARasterRenderAndWritesNothing) {
    write_many_lights();
    expect_stop_writes_nothing(long_raster, SIGTERM, "image");
}

TEST_F(RenderStop, SigtermStopsACompareAndWritesNothing) {
    write_many_lights();
    expect_stop_writes_nothing({"compare", "lights.toml", "--vary", "shininess=1,2,4,8,16,32",
                                "--width", "1000", "--height", "1000", "--aa", "2"},
                               SIGTERM, "sheet");
}

TEST_F(RenderStop, WhittedWorstCaseFinishesAndExplainStatesThePruning) {
    // The render a user would type finishes (at max_depth 64, before pruning it did not).
    std::string cmd = "cd '" + dir().string() + "' && '" + std::string(ILLUM_EXE) + "' render '" +
                      worst_case_scene + "' --renderer whitted -o worst.png " +
                      "2> render.txt && '" + std::string(ILLUM_EXE) + "' explain '" +
                      worst_case_scene +
                      "' --renderer whitted --pixel 4,3 --json > explain.json 2> explain.txt";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(dir() / "explain.txt");
    EXPECT_TRUE(fs::exists(dir() / "worst.png"));
    EXPECT_NE(read_file(dir() / "render.txt")
                  .find("branches pruned by the ray budget (1024 reflected and refracted rays "
                        "per camera sample)"),
              std::string::npos)
        << read_file(dir() / "render.txt");
    test::Json j = test::JsonParser::parse(read_file(dir() / "explain.json"));
    EXPECT_EQ(j["max_depth"].number(), 64);
    EXPECT_EQ(j["ray_budget"].number(), 1024);
    // A float, written as the shortest text that reads back as the same float.
    EXPECT_EQ(static_cast<float>(j["min_weight"].number()), 1.0f / 8192.0f);
    EXPECT_EQ(j["rays"].number(), 1024);
    EXPECT_GT(j["pruned_by_budget"].number(), 0);
    int listed = 0;
    const test::Json& nodes = j["nodes"];
    for (size_t i = 0; i < nodes.size(); ++i) {
        const test::Json& p = nodes[i]["pruned"];
        if (std::holds_alternative<std::string>(p.value) && p.string() == "ray_budget") ++listed;
    }
    EXPECT_GT(listed, 0);
}

}  // namespace
}  // namespace illum
