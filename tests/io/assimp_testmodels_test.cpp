// Debian's assimp-testmodels (scripts/install-deps.sh installs it): every file of its
// invalid/ folder, deliberately broken, and a sample of valid OBJ, PLY, STL, OFF and glTF 2.0
// files. Each must load or throw IoError naming its path; none may crash or hang.
//
// assimp has no timeout, and a crash inside it would take the test runner down, so each file
// is loaded in a forked child with alarm() as a time budget and an address-space limit (so an
// allocation bomb ends in bad_alloc, which assimp turns into an error, instead of swapping);
// the parent reads the outcome from a pipe and names the file whatever happened.
//
// No file needs skipping. invalid/OutOfMemory.off, which claims 3.5e12 vertices and made
// assimp 5.2 allocate without bound (several GB within seconds), is rejected by the importer's
// own OFF header check before assimp sees it.
#include "core/error.h"
#include "core/sanitizers.h"
#include "io/scene_import.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace illum::io {
namespace {

namespace fs = std::filesystem;

/// Generous: the largest sample file loads in well under a second.
constexpr unsigned budget_seconds = 60;
constexpr rlim_t address_space_limit = rlim_t{8} << 30;

/// Where Debian installs the package (ILLUM_ASSIMP_TESTMODELS overrides it).
fs::path models_dir() {
    if (const char* env = std::getenv("ILLUM_ASSIMP_TESTMODELS")) return env;
    for (const char* dir : {"/usr/share/assimp/models", "/usr/share/assimp-testmodels"}) {
        if (fs::is_directory(fs::path(dir) / "invalid")) return dir;
    }
    return {};
}

struct Outcome {
    enum Kind { Loaded, IoErrorThrown, OtherException, Crashed, TimedOut } kind;
    std::string message;
};

std::string describe(const Outcome& o) {
    switch (o.kind) {
        case Outcome::Loaded: return "loaded";
        case Outcome::IoErrorThrown: return "IoError or InputError: " + o.message;
        case Outcome::OtherException: return "an exception other than IoError: " + o.message;
        case Outcome::Crashed: return "crashed: " + o.message;
        case Outcome::TimedOut: return "still running after the time budget (a hang?)";
    }
    return "?";
}

Outcome load_in_child(const fs::path& path) {
    int fds[2];
    if (pipe(fds) != 0) return {Outcome::Crashed, "pipe() failed"};
    pid_t pid = fork();
    if (pid < 0) return {Outcome::Crashed, "fork() failed"};
    if (pid == 0) {
        close(fds[0]);
        if (!under_address_sanitizer) {
            rlimit limit{address_space_limit, address_space_limit};
            setrlimit(RLIMIT_AS, &limit);
        }
        alarm(budget_seconds);  // SIGALRM's default action ends the child
        std::string result;
        try {
            import_scene(path);
            result = "L";
        } catch (const IoError& e) {
            result = std::string("E") + e.what();
        } catch (const InputError& e) {
            // The nesting guard's file:line:column errors (a glTF node cycle) count as clear.
            result = std::string("E") + e.what();
        } catch (const std::exception& e) {
            result = std::string("X") + e.what();
        }
        for (size_t done = 0; done < result.size();) {
            ssize_t n = write(fds[1], result.data() + done, result.size() - done);
            if (n <= 0) break;
            done += static_cast<size_t>(n);
        }
        _exit(0);
    }
    close(fds[1]);
    std::string result;
    char buffer[4096];
    for (ssize_t n; (n = read(fds[0], buffer, sizeof buffer)) > 0;) {
        result.append(buffer, static_cast<size_t>(n));
    }
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (WIFSIGNALED(status)) {
        if (WTERMSIG(status) == SIGALRM) return {Outcome::TimedOut, {}};
        return {Outcome::Crashed, std::string("signal ") + strsignal(WTERMSIG(status))};
    }
    if (result.empty()) return {Outcome::Crashed, "exit status " + std::to_string(status)};
    std::string message = result.substr(1);
    if (result[0] == 'L') return {Outcome::Loaded, {}};
    if (result[0] == 'E') return {Outcome::IoErrorThrown, message};
    return {Outcome::OtherException, message};
}

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::vector<fs::path> files_in(const fs::path& dir, const std::vector<std::string>& extensions,
                               bool recursive) {
    std::vector<fs::path> out;
    auto take = [&](const fs::directory_entry& e) {
        if (!e.is_regular_file()) return;
        std::string ext = lower(e.path().extension().string());
        if (extensions.empty() ||
            std::find(extensions.begin(), extensions.end(), ext) != extensions.end()) {
            out.push_back(e.path());
        }
    };
    if (!fs::is_directory(dir)) return out;
    if (recursive) {
        for (const auto& e : fs::recursive_directory_iterator(dir)) take(e);
    } else {
        for (const auto& e : fs::directory_iterator(dir)) take(e);
    }
    std::sort(out.begin(), out.end());
    return out;
}

/// Loads each file; returns those that loaded. Failures name the file and what happened.
std::vector<fs::path> check_all(const std::vector<fs::path>& files) {
    std::vector<fs::path> loaded;
    for (const fs::path& file : files) {
        Outcome o = load_in_child(file);
        SCOPED_TRACE(file.string());
        if (o.kind == Outcome::Loaded) {
            loaded.push_back(file);
        } else if (o.kind == Outcome::IoErrorThrown) {
            EXPECT_NE(o.message.find(file.string()), std::string::npos)
                << "the message does not name the path: " << o.message;
        } else {
            ADD_FAILURE() << describe(o);
        }
        std::printf("  %-70s %s\n", fs::relative(file, models_dir()).c_str(),
                    describe(o).substr(0, 100).c_str());
    }
    return loaded;
}

TEST(AssimpTestModels, EveryInvalidFileLoadsOrGivesAnError) {
    fs::path dir = models_dir();
    if (dir.empty()) {
        GTEST_SKIP() << "assimp-testmodels is not installed (apt-get install assimp-testmodels; "
                        "scripts/install-deps.sh does)";
    }
    std::vector<fs::path> files = files_in(dir / "invalid", {}, false);
    ASSERT_GE(files.size(), 15u);
    check_all(files);
}

TEST(AssimpTestModels, BrokenGltfFilesLoadOrGiveAnError) {
    fs::path dir = models_dir();
    if (dir.empty()) GTEST_SKIP() << "assimp-testmodels is not installed";
    std::vector<fs::path> files;
    for (const char* sub :
         {"IndexOutOfRange", "RecursiveNodes", "MissingBin", "BoxWithInfinites-glTF-Binary",
          "BoxBadNormals-glTF-Binary", "IncorrectVertexArrays"}) {
        auto more = files_in(dir / "glTF2" / sub, {".gltf", ".glb"}, true);
        files.insert(files.end(), more.begin(), more.end());
    }
    ASSERT_GE(files.size(), 6u);
    std::vector<fs::path> loaded = check_all(files);
    // These four end assimp by a signal in any build; the heap overflows are silent without
    // AddressSanitizer and may load.
    for (const fs::path& file : loaded) {
        std::string name = file.filename().string();
        EXPECT_EQ(name.find("assert"), std::string::npos) << name << " loaded";
        EXPECT_EQ(name.find("null-deref"), std::string::npos) << name << " loaded";
    }
}

TEST(AssimpTestModels, SampleOfEachFormatLoadsOrGivesAnError) {
    fs::path dir = models_dir();
    if (dir.empty()) GTEST_SKIP() << "assimp-testmodels is not installed";
    std::vector<fs::path> files;
    for (auto [sub, ext] :
         {std::pair{"OBJ", ".obj"}, {"PLY", ".ply"}, {"STL", ".stl"}, {"OFF", ".off"}}) {
        auto more = files_in(dir / sub, {ext}, false);
        files.insert(files.end(), more.begin(), more.end());
    }
    // glTF2/ mixes valid files with broken ones (wrongTypes/, SchemaFailures/, ...).
    auto gltf = files_in(dir / "glTF2", {".gltf", ".glb"}, true);
    files.insert(files.end(), gltf.begin(), gltf.end());
    ASSERT_GE(files.size(), 60u);
    // Point clouds, line-only files and the broken ones give IoError; these must load.
    std::vector<fs::path> loaded = check_all(files);
    for (const char* must :
         {"OBJ/box.obj", "OBJ/spider.obj", "OBJ/cube_usemtl.obj", "PLY/cube.ply",
          "PLY/cube_binary.ply", "STL/Spider_ascii.stl", "STL/Spider_binary.stl", "OFF/Cube.off",
          "glTF2/BoxTextured-glTF/BoxTextured.gltf",
          "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb",
          "glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb", "glTF2/cameras/Cameras.gltf"}) {
        EXPECT_NE(std::find(loaded.begin(), loaded.end(), dir / must), loaded.end())
            << must << " did not load";
    }
}

// glTF files that fuzz/fuzz_assimp found crashing Debian's assimp 5.2.5 inside its glTF 1.0 and
// 2.0 importers (ai_assert aborts, NULL dereferences, heap overflows; docs/fuzzing.md). illum
// cannot fix assimp's code: import_mesh reads each file in a child process first and refuses
// the file when that child dies (io/isolated.h). The crashing ones must give IoError.
TEST(AssimpTestModels, FuzzerFoundGltfFilesLoadOrGiveAnError) {
    std::vector<fs::path> files =
        files_in(fs::path(ILLUM_SOURCE_DIR) / "tests/data/fuzz-regressions/assimp-open",
                 {".gltf", ".glb"}, false);
    ASSERT_GE(files.size(), 6u);
    std::vector<fs::path> loaded = check_all(files);
    // These four end assimp by a signal in any build; the heap overflows are silent without
    // AddressSanitizer and may load.
    for (const fs::path& file : loaded) {
        std::string name = file.filename().string();
        EXPECT_EQ(name.find("assert"), std::string::npos) << name << " loaded";
        EXPECT_EQ(name.find("null-deref"), std::string::npos) << name << " loaded";
    }
}

}  // namespace
}  // namespace illum::io
