// End to end with real signals (issue 11, sections 5 and 6): the built `illum` (ILLUM_EXE) is
// forked and exec'd on the Cornell box, stopped by SIGINT or SIGTERM or killed by SIGKILL at
// random moments (checkpointing at every pass), and resumed from whatever render state is on
// disk; the finished image must be bit-identical to an uninterrupted render, and what is on
// disk must never be half-written. Also: a write past `ulimit -f` (SIGXFSZ).
#include "core/error.h"
#include "io/image_io.h"
#include "io/render_state.h"
#include "support/stop_signals.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <random>
#include <regex>
#include <signal.h>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace illum {
namespace {

namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;

std::string read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_file(const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
}

struct Exit {
    int code = -1;    ///< exit status, or -1 when killed
    int signal = 0;   ///< the signal that killed it
    std::string err;  ///< its stderr
};

/// The Cornell box (examples/cornell) copied into a scratch folder per test, at a size that
/// renders in about a second or two.
class Resume : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::path(ILLUM_TEST_OUTPUT_DIR) / "apps-resume" / info->name();
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
        fs::path src = fs::path(ILLUM_SOURCE_DIR) / "examples" / "cornell";
        for (const char* f : {"cornell.toml", "white.obj", "red.obj", "green.obj", "light.obj"})
            fs::copy_file(src / f, m_dir / f);
    }

    fs::path dir() const { return m_dir; }

    /// Starts `illum args...` in the scratch folder, stderr to a file; `fsize`: RLIMIT_FSIZE.
    pid_t spawn(const std::vector<std::string>& args, std::optional<rlim_t> fsize = {}) const {
        std::string err = (m_dir / "stderr.txt").string();
        std::vector<std::string> all = {ILLUM_EXE};
        all.insert(all.end(), args.begin(), args.end());
        std::vector<char*> argv;
        for (std::string& a : all) argv.push_back(a.data());
        argv.push_back(nullptr);
        pid_t pid = ::fork();
        if (pid == 0) {
            if (::chdir(m_dir.c_str()) != 0) ::_exit(126);
            int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            if (fd < 0) ::_exit(126);
            ::dup2(fd, 2);
            int null = ::open("/dev/null", O_WRONLY);
            ::dup2(null, 1);
            if (fsize) {
                struct rlimit limit {
                    *fsize, *fsize
                };
                ::setrlimit(RLIMIT_FSIZE, &limit);
            }
            ::execv(argv[0], argv.data());
            ::_exit(127);
        }
        return pid;
    }

    Exit wait_for(pid_t pid) const {
        int status = 0;
        while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
        Exit e;
        if (WIFEXITED(status)) e.code = WEXITSTATUS(status);
        if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
        e.err = read_file(m_dir / "stderr.txt");
        return e;
    }

    Exit run(const std::vector<std::string>& args, std::optional<rlim_t> fsize = {}) const {
        return wait_for(spawn(args, fsize));
    }

    std::vector<std::string> entries() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(m_dir)) names.push_back(e.path().filename());
        std::sort(names.begin(), names.end());
        return names;
    }

    /// The scene's files, stderr.txt and `extra`: nothing else (no temporary left behind).
    void expect_only(std::vector<std::string> extra) const {
        std::vector<std::string> want = {"cornell.toml", "green.obj",  "light.obj",
                                         "red.obj",      "stderr.txt", "white.obj"};
        want.insert(want.end(), extra.begin(), extra.end());
        std::sort(want.begin(), want.end());
        EXPECT_EQ(entries(), want);
    }

    /// An uninterrupted render: its image bytes, how long the process took, and how long its
    /// render took (its summary line's seconds: without the start and the scene's load, which
    /// come before the handlers that the signal tests wait for).
    struct Reference {
        std::string bytes;
        double process_seconds = 0.0;
        double render_seconds = 0.0;
    };
    Reference reference() const;

private:
    fs::path m_dir;
};

#if defined(__SANITIZE_ADDRESS__)
constexpr int size = 32;
#else
constexpr int size = 80;
#endif
constexpr int spp = 64;

std::vector<std::string> render_args(const std::string& out, int samples) {
    return {"render",  "cornell.toml",          "--renderer", "path",
            "--width", std::to_string(size),    "--height",   std::to_string(size),
            "--spp",   std::to_string(samples), "-o",         out};
}

/// The image as the state's film gives it (sum / spp, as floats): what the tracer writes.
bool image_matches_state(const image::Image& img, const io::RenderState& st) {
    if (img.pixels.size() != st.sum.size()) return false;
    for (size_t i = 0; i < st.sum.size(); ++i) {
        Color c =
            st.info.spp > 0 ? Color(st.sum[i] / static_cast<double>(st.info.spp)) : Color(0.0f);
        if (!(img.pixels[i] == c)) return false;
    }
    return true;
}

Resume::Reference Resume::reference() const {
    auto start = clock_type::now();
    Exit e = run(render_args("reference.pfm", spp));
    double seconds = std::chrono::duration<double>(clock_type::now() - start).count();
    EXPECT_EQ(e.code, 0) << e.err;
    double render_seconds = seconds;
    std::smatch m;  // "illum: path tracer: 64 spp, …, 0.266 s, seed 0, …"
    if (std::regex_search(e.err, m, std::regex(R"(, ([0-9.]+) s, seed )")))
        render_seconds = std::stod(m[1].str());
    std::string bytes = read_file(dir() / "reference.pfm");
    fs::remove(dir() / "reference.pfm");
    return {bytes, seconds, render_seconds};
}

TEST_F(Resume, StoppedBySigintOrSigtermThenResumedIsBitIdentical) {
    auto [ref, process_seconds, seconds] = reference();
    ASSERT_FALSE(ref.empty());
    int stopped_runs = 0;
    for (int sig : {SIGINT, SIGTERM}) {
        for (unsigned seed : {1u, 2u, 3u}) {
            SCOPED_TRACE(std::string(sig == SIGINT ? "SIGINT" : "SIGTERM") + ", seed " +
                         std::to_string(seed));
            fs::remove(dir() / "out.pfm");
            fs::remove(dir() / "out.pfm.illum-state");
            std::mt19937 rng(seed);
            double delay = std::uniform_real_distribution<double>(0.1, 0.8)(rng) * seconds;
            pid_t pid = spawn(render_args("out.pfm", spp));
            test::wait_until_catching_stop_signals(pid);  // else the signal ends it at once
            std::this_thread::sleep_for(std::chrono::duration<double>(delay));
            ::kill(pid, sig);
            Exit e = wait_for(pid);
            // It finished first: nothing to resume. A signal that comes after the render and
            // its handlers are done ends the process by the default action, as for any program;
            // the image was whole by then.
            const bool finished =
                e.err.find("path tracer: " + std::to_string(spp) + " spp,") != std::string::npos;
            if (e.code == 0 || (e.signal == sig && finished)) {
                EXPECT_EQ(read_file(dir() / "out.pfm"), ref);
                expect_only({"out.pfm"});
                continue;
            }
            ++stopped_runs;
            ASSERT_EQ(e.code, 3) << e.err;
            EXPECT_NE(
                e.err.find(sig == SIGINT ? "interrupted by SIGINT" : "interrupted by SIGTERM"),
                std::string::npos)
                << e.err;
            if (e.err.find("nothing written") != std::string::npos) {
                expect_only({});  // stopped before one whole sample per pixel
                continue;
            }
            EXPECT_NE(e.err.find("--resume out.pfm.illum-state"), std::string::npos) << e.err;
            expect_only({"out.pfm", "out.pfm.illum-state"});
            // The image and the state agree: whole samples, the same film.
            io::RenderState st = io::read_render_state(dir() / "out.pfm.illum-state");
            std::printf("%s after %.2f s: stopped at %u of %d spp\n",
                        sig == SIGINT ? "SIGINT" : "SIGTERM", delay, st.info.spp, spp);
            EXPECT_LT(st.info.spp, static_cast<uint32_t>(spp));
            EXPECT_TRUE(image_matches_state(io::read_image(dir() / "out.pfm"), st));
            if (stopped_runs == 1 && st.info.spp > 0) {
                // ... and the image is that of an uninterrupted render of that many samples.
                Exit k = run(render_args("k.pfm", static_cast<int>(st.info.spp)));
                ASSERT_EQ(k.code, 0) << k.err;
                EXPECT_EQ(read_file(dir() / "k.pfm"), read_file(dir() / "out.pfm"));
                fs::remove(dir() / "k.pfm");
            }
            std::vector<std::string> args = render_args("out.pfm", spp);
            args.insert(args.end(), {"--resume", "out.pfm.illum-state"});
            Exit r = run(args);
            ASSERT_EQ(r.code, 0) << r.err;
            EXPECT_NE(r.err.find("resuming out.pfm.illum-state at " + std::to_string(st.info.spp) +
                                 " spp"),
                      std::string::npos)
                << r.err;
            EXPECT_EQ(read_file(dir() / "out.pfm"), ref) << "not bit-identical";
            expect_only({"out.pfm", "out.pfm.illum-state"});
            EXPECT_EQ(io::read_render_state(dir() / "out.pfm.illum-state").info.spp,
                      static_cast<uint32_t>(spp));
        }
    }
    EXPECT_GE(stopped_runs, 3) << "the renders finished before the signals";
}

TEST_F(Resume, KilledWhileCheckpointingLeavesWholeFilesThatResume) {
    auto [ref, seconds, render_seconds] = reference();
    for (unsigned seed : {11u, 12u, 13u, 14u, 15u}) {
        SCOPED_TRACE("seed " + std::to_string(seed));
        for (const char* f : {"out.pfm", "out.pfm.illum-state"}) fs::remove(dir() / f);
        std::mt19937 rng(seed);
        double delay = std::uniform_real_distribution<double>(0.1, 0.9)(rng) * seconds;
        // Checkpoints after every pass: the kill often lands in a write.
        std::vector<std::string> args = render_args("out.pfm", spp);
        args.insert(args.end(), {"--checkpoint", "0.001"});
        pid_t pid = spawn(args);
        std::this_thread::sleep_for(std::chrono::duration<double>(delay));
        ::kill(pid, SIGKILL);
        Exit e = wait_for(pid);
        // Whatever is on disk is whole: a state that reads back (checksum) and an image of
        // the full size.
        std::vector<std::string> resume = render_args("out.pfm", spp);
        if (fs::exists(dir() / "out.pfm.illum-state")) {
            io::RenderState st = io::read_render_state(dir() / "out.pfm.illum-state");
            std::printf("SIGKILL after %.2f s: the state on disk has %u spp\n", delay, st.info.spp);
            EXPECT_LE(st.info.spp, static_cast<uint32_t>(spp));
            resume.insert(resume.end(), {"--resume", "out.pfm.illum-state"});
        }
        if (fs::exists(dir() / "out.pfm")) {
            image::Image img = io::read_image(dir() / "out.pfm");
            EXPECT_EQ(img.width, size);
            EXPECT_EQ(img.height, size);
        }
        if (e.code == 0) continue;  // finished before the kill
        EXPECT_EQ(e.signal, SIGKILL);
        Exit r = run(resume);
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_EQ(read_file(dir() / "out.pfm"), ref) << "not bit-identical";
    }
}

TEST_F(Resume, StopsSoonAtALargeResolution) {
    // 1024 x 1024: a pass of one sample per pixel takes seconds here; the stop must not wait
    // for it. SIGINT once the first pass is checkpointed, i.e. during the second. A generous
    // guard only (no timing assertion): the latency is printed.
    std::vector<std::string> args = {
        "render", "cornell.toml", "--renderer", "path",         "--width", "1024", "--height",
        "1024",   "--spp",        "1000",       "--checkpoint", "0.001",   "-o",   "big.exr"};
    pid_t pid = spawn(args);
    test::wait_until_catching_stop_signals(pid);
    for (int i = 0; i < 1200 && !fs::exists(dir() / "big.exr.illum-state"); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    auto start = clock_type::now();
    ::kill(pid, SIGINT);
    Exit e = wait_for(pid);
    double latency = std::chrono::duration<double>(clock_type::now() - start).count();
    std::printf("stop latency at 1024x1024 during the second pass: %.2f s\n", latency);
    EXPECT_EQ(e.code, 3) << e.err;
    EXPECT_LT(latency, 60.0);
    EXPECT_NE(e.err.find("with the 1 whole samples per pixel done"), std::string::npos) << e.err;
    expect_only({"big.exr", "big.exr.illum-state"});
}

// Stopped before one whole sample per pixel (4 M paths on one thread take seconds): nothing is
// written, an older image stays.
TEST_F(Resume, StoppedBeforeTheFirstPassWritesNothing) {
    write_file(dir() / "big.pfm", "an earlier render");
    pid_t pid = spawn({"render", "cornell.toml", "--renderer", "path", "--width", "2048",
                       "--height", "2048", "--spp", "8", "--threads", "1", "-o", "big.pfm"});
    test::wait_until_catching_stop_signals(pid);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ::kill(pid, SIGTERM);
    Exit e = wait_for(pid);
    EXPECT_EQ(e.code, 3) << e.err;
    EXPECT_NE(e.err.find("interrupted by SIGTERM before the first samples were whole: nothing "
                         "written"),
              std::string::npos)
        << e.err;
    EXPECT_EQ(read_file(dir() / "big.pfm"), "an earlier render");
    expect_only({"big.pfm"});
}

TEST_F(Resume, RefusesAnotherRendersStateOrABrokenOne) {
    std::vector<std::string> base = render_args("a.pfm", 2);
    base.insert(base.end(), {"--checkpoint", "1000"});  // the state is kept at the end
    Exit e = run(base);
    ASSERT_EQ(e.code, 0) << e.err;
    ASSERT_TRUE(fs::exists(dir() / "a.pfm.illum-state"));
    const std::string good = read_file(dir() / "a.pfm.illum-state");
    const std::string image = read_file(dir() / "a.pfm");

    auto resume = [&](std::vector<std::string> extra, int samples = 4) {
        std::vector<std::string> args = render_args("b.pfm", samples);
        args.insert(args.end(), {"--resume", "a.pfm.illum-state"});
        args.insert(args.end(), extra.begin(), extra.end());
        return run(args);
    };
    auto expect_refused = [&](const Exit& r, int code, const std::string& words) {
        EXPECT_EQ(r.code, code) << words << "\n" << r.err;
        EXPECT_NE(r.err.find(words), std::string::npos) << words << "\n" << r.err;
        EXPECT_FALSE(fs::exists(dir() / "b.pfm")) << words;
        fs::remove(dir() / "b.pfm");
    };
    expect_refused(resume({"--seed", "3"}), 1, "seed: 0 in the state, 3 now");
    expect_refused(resume({"--filter", "tent"}), 1, "filter: box in the state, tent now");
    expect_refused(resume({"--sampler", "independent"}), 1, "sampler: sobol in the state");
    {
        std::vector<std::string> args = render_args("b.pfm", 4);
        args[5] = "40";  // --width
        args.insert(args.end(), {"--resume", "a.pfm.illum-state"});
        expect_refused(run(args), 1,
                       "image size: " + std::to_string(size) + "x" + std::to_string(size) +
                           " in the state, 40x");
    }
    expect_refused(resume({}, 1), 2, "the state has 2 spp, more than --spp 1");
    expect_refused(run({"render", "cornell.toml", "-o", "b.pfm", "--resume", "a.pfm.illum-state"}),
                   2, "--resume continues a path tracer's render state: add --renderer path");
    // Another scene: a material, the geometry, max_depth.
    const std::string toml = read_file(dir() / "cornell.toml");
    write_file(dir() / "cornell.toml", std::string(toml).replace(toml.find("0.725"), 5, "0.726"));
    expect_refused(resume({}), 1, "the scene's materials changed");
    write_file(dir() / "cornell.toml",
               std::string(toml).replace(toml.rfind("max_depth = 64"), 14, "max_depth = 63"));
    expect_refused(resume({}), 1, "max_depth: 64 in the state, 63 now");
    write_file(dir() / "cornell.toml", toml);
    const std::string obj = read_file(dir() / "white.obj");
    write_file(dir() / "white.obj", obj + "\nv 9 9 9\nv 9 9 8\nv 9 8 9\nf -1 -2 -3\n");
    expect_refused(resume({}), 1, "the scene's objects changed");
    write_file(dir() / "white.obj", obj);
    // Broken files.
    write_file(dir() / "a.pfm.illum-state", good.substr(0, good.size() / 2));
    expect_refused(resume({}), 1, "truncated");
    std::string flipped = good;
    flipped[flipped.size() / 2] ^= 0x10;
    write_file(dir() / "a.pfm.illum-state", flipped);
    expect_refused(resume({}), 1, "checksum mismatch");
    write_file(dir() / "a.pfm.illum-state", "P6\n2 2\n255\n0123456789ab");
    expect_refused(resume({}), 1, "not an illum render state");
    write_file(dir() / "a.pfm.illum-state", "");
    expect_refused(resume({}), 1, "truncated");
    fs::remove(dir() / "a.pfm.illum-state");
    expect_refused(resume({}), 1, "No such file or directory");
    // The state itself continues, also to the same count (nothing to render).
    write_file(dir() / "a.pfm.illum-state", good);
    Exit same = resume({}, 2);
    EXPECT_EQ(same.code, 0) << same.err;
    EXPECT_EQ(read_file(dir() / "b.pfm"), image);
}

// A write past `ulimit -f`: illum ignores SIGXFSZ, so the write fails with EFBIG, the message
// says so, the temporary is removed and the old file is untouched.
TEST_F(Resume, FileSizeLimitFailsCleanly) {
    write_file(dir() / "big.pfm", "old contents");
    Exit e = run({"render", "cornell.toml", "--width", "256", "--height", "256", "-o", "big.pfm"},
                 100000);
    EXPECT_EQ(e.signal, 0) << "killed by signal " << e.signal;
    EXPECT_EQ(e.code, 1) << e.err;
    EXPECT_NE(e.err.find("cannot write 'big.pfm': File too large"), std::string::npos) << e.err;
    EXPECT_EQ(read_file(dir() / "big.pfm"), "old contents");
    expect_only({"big.pfm"});
    // The path tracer's image and state alike.
    fs::remove(dir() / "big.pfm");
    std::vector<std::string> args = render_args("p.pfm", 1);
    args.insert(args.end(), {"--checkpoint", "1000"});
    e = run(args, static_cast<rlim_t>(size * size * 24));  // between the image and its state
    EXPECT_EQ(e.code, 1) << e.err;
    EXPECT_NE(e.err.find("File too large"), std::string::npos) << e.err;
    expect_only({"p.pfm"});  // the image (12 bytes a pixel) fits, its state (48) did not
}

// /dev/null and /dev/stdout are written into, not replaced (the path tracer keeps no state
// beside them).
TEST_F(Resume, WritesToDevices) {
    Exit e = run({"render", "cornell.toml", "--width", "16", "--height", "16", "-o", "/dev/null"});
    EXPECT_EQ(e.code, 0) << e.err;
    std::vector<std::string> args = render_args("/dev/null", 1);
    args.insert(args.end(), {"--checkpoint", "1000"});
    e = run(args);
    EXPECT_EQ(e.code, 0) << e.err;
    struct stat st {};
    ASSERT_EQ(::lstat("/dev/null", &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode));
    expect_only({});
}

}  // namespace
}  // namespace illum
