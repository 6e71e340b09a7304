// A 10-million-triangle mesh (issue 3, item 7): load time beside assimp's, frames per second
// at 1920x1080, and peak resident memory per triangle.
//
//   build/bench/scale_bench
//   build/bench/scale_bench --benchmark_filter=load     # only the load comparison
//
// The mesh: a 2237 x 2237-vertex height field over [-1, 1]^2 (9,999,392 triangles, 5,004,169
// vertices), a smooth wavy surface, written once as a binary little-endian PLY file without
// normals into the build folder's bench-data/ (regenerated when missing or of the wrong size;
// building does not make it). A generated grid rather than the subdivided bunny: its size is
// exact (the bunny's 69,666 triangles go to 4.5 or 17.8 million by subdivision, not 10), it
// needs no package, and it is what big scans look like to a loader: one binary vertex and one
// binary face list of float positions and 32-bit indices, every triangle in view.
//
// - load/illum_vs_assimp: io::import_mesh (illum's PLY reader, then the average normals, as
//   every file without normals gets them) and Assimp::Importer::ReadFile(aiProcess_Triangulate),
//   the flags io::import_mesh uses for other formats; both in each repetition, their order
//   alternating. Counters: seconds of each, and ratio = illum / assimp (target <= 1.2).
// - render_1080p/{gouraud,phong}: the loaded mesh, Rasterizer::render_into at 1920x1080 with
//   one point and one directional light, all cores; fps.
// - peak_rss/{illum_load_render_1080p,assimp_import}: the peak resident memory of a child
//   process (this program again, with a hidden argument) that loads the file and renders it
//   once Gouraud and once Phong shaded at 1920x1080, or that only imports it with assimp; from
//   wait4()'s ru_maxrss, per triangle (target for illum: under 150 bytes). The children are
//   started by a small helper process forked first thing in main: Linux counts the parent's
//   resident memory at the fork into a child's ru_maxrss, so children of the benchmark itself
//   (which holds the loaded mesh) would be charged for it.
#include "core/error.h"
#include "image/image.h"
#include "interleaved_main.h"
#include "io/mesh_import.h"
#include "raster/rasterizer.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <spawn.h>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

extern char** environ;

using namespace illum;

namespace {

namespace fs = std::filesystem;

constexpr int grid_side = 2237;  // vertices per side
constexpr uint64_t grid_vertices = uint64_t{grid_side} * grid_side;
constexpr uint64_t grid_triangles = uint64_t{grid_side - 1} * (grid_side - 1) * 2;
constexpr const char* child_flag = "--scale-bench-child";

fs::path grid_path() {
    return fs::path(ILLUM_BENCH_DATA_DIR) / fmt::format("grid_{}.ply", grid_side);
}

// ---- The mesh file ------------------------------------------------------------------------

std::string grid_header() {
    return fmt::format(
        "ply\n"
        "format binary_little_endian 1.0\n"
        "comment illum scale_bench: a {0} x {0} height field over [-1, 1]^2, no normals\n"
        "element vertex {1}\n"
        "property float x\nproperty float y\nproperty float z\n"
        "element face {2}\n"
        "property list uchar uint vertex_indices\n"
        "end_header\n",
        grid_side, grid_vertices, grid_triangles);
}

uint64_t grid_file_size() {
    return grid_header().size() + grid_vertices * 12 + grid_triangles * 13;
}

/// The surface: a few smooth waves, about +-0.15, so that the shading has something to show.
float height(float x, float y) {
    return 0.07f * std::sin(5.0f * x + 1.0f) * std::cos(4.0f * y) +
           0.05f * std::sin(9.0f * (x + y)) + 0.03f * std::cos(13.0f * x - 7.0f * y);
}

template <class T>
void put_le(std::string& out, T value) {
    char b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
    out.append(b, sizeof(T));
}

/// Writes the grid file unless it is there with the right size; row by row, so the benchmark
/// process stays small for the helper that it forks.
void ensure_grid_file() {
    const fs::path path = grid_path();
    std::error_code ec;
    if (fs::file_size(path, ec) == grid_file_size() && !ec) return;
    fs::create_directories(path.parent_path());
    std::fprintf(stderr, "writing %s (%.0f MB) ...\n", path.c_str(),
                 static_cast<double>(grid_file_size()) / 1e6);
    const fs::path temporary = path.string() + ".tmp";
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << grid_header();
    std::string row;
    const float step = 2.0f / (grid_side - 1);
    for (int j = 0; j < grid_side; ++j) {
        row.clear();
        for (int i = 0; i < grid_side; ++i) {
            float x = -1.0f + step * static_cast<float>(i),
                  y = -1.0f + step * static_cast<float>(j);
            put_le(row, x);
            put_le(row, y);
            put_le(row, height(x, y));
        }
        out << row;
    }
    for (int j = 0; j + 1 < grid_side; ++j) {
        row.clear();
        for (int i = 0; i + 1 < grid_side; ++i) {
            // Counter-clockwise seen from +z (x right, y up).
            uint32_t a = static_cast<uint32_t>(j * grid_side + i), c = a + grid_side;
            for (std::array<uint32_t, 3> t :
                 {std::array{a, a + 1, c + 1}, std::array{a, c + 1, c}}) {
                put_le(row, uint8_t{3});
                for (uint32_t v : t) put_le(row, v);
            }
        }
        out << row;
    }
    out.close();
    if (!out) throw IoError("cannot write " + temporary.string());
    fs::rename(temporary, path);
}

/// Reads the file once, so that every timed load finds it in the page cache.
void warm_page_cache(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::vector<char> block(1 << 20);
    while (in.read(block.data(), static_cast<std::streamsize>(block.size()))) {
    }
}

// ---- Loading and rendering ----------------------------------------------------------------

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// A scene that frames the grid from above one side, with the mesh moved in.
scene::Scene make_scene(scene::Mesh mesh, scene::ShadingMode shading) {
    scene::Scene s;
    s.image.width = 1920;
    s.image.height = 1080;
    s.image.encoding = Encoding::Raw;
    s.camera.eye = {0.0f, -2.3f, 1.5f};
    s.camera.target = {0.0f, 0.05f, 0.0f};
    s.camera.up = {0.0f, 0.0f, 1.0f};
    s.camera.fov = 45.0f;
    s.camera.near = 0.5f;
    s.camera.far = 10.0f;
    s.render.shading = shading;
    s.render.model = scene::IlluminationModel::OpenGL;
    scene::Material m;
    m.ambient = m.diffuse = {0.3f, 0.8f, 0.1f};
    m.specular = Vec3(0.9f);
    m.shininess = 30.0f;
    s.materials = {m};
    scene::Light point;
    point.position = {1.5f, -1.5f, 2.0f, 1.0f};
    point.ambient = Vec3(0.1f);
    scene::Light sun;
    sun.position = {-1.0f, 0.5f, 1.0f, 0.0f};
    sun.diffuse = sun.specular = Vec3(0.4f);
    s.lights = {point, sun};
    scene::Object grid;
    grid.name = "grid";
    grid.shape = scene::ShapeKind::Mesh;
    grid.file = grid_path().string();
    grid.mesh = std::move(mesh);
    s.objects.push_back(std::move(grid));
    return s;
}

/// Triangles of assimp's import (what aiProcess_Triangulate leaves as triangles).
uint64_t assimp_triangles(const aiScene& scene) {
    uint64_t triangles = 0;
    for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
        for (unsigned f = 0; f < scene.mMeshes[m]->mNumFaces; ++f) {
            triangles += scene.mMeshes[m]->mFaces[f].mNumIndices == 3;
        }
    }
    return triangles;
}

void bm_load(benchmark::State& state) {
    const std::string path = grid_path().string();
    static int runs = 0;  // alternates which loader goes first
    double illum_s = 0, assimp_s = 0;
    uint64_t illum_tris = 0, assimp_tris = 0;
    for (auto _ : state) {
        auto load_illum = [&] {
            auto t0 = std::chrono::steady_clock::now();
            io::ImportedMesh m = io::import_mesh(path);
            illum_s = seconds_since(t0);
            illum_tris = m.mesh.triangle_count();
            if (m.format.rfind("PLY", 0) != 0) {
                state.SkipWithError(
                    ("io::import_mesh did not use the PLY reader: " + m.format).c_str());
            }
        };
        auto load_assimp = [&] {
            auto t0 = std::chrono::steady_clock::now();
            Assimp::Importer importer;
            const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate);
            assimp_s = seconds_since(t0);  // with the import's own teardown excluded
            if (!scene) {
                state.SkipWithError(
                    ("assimp cannot read the file: " + std::string(importer.GetErrorString()))
                        .c_str());
                return;
            }
            assimp_tris = assimp_triangles(*scene);
        };
        if (runs++ % 2 == 0) {
            load_illum();
            load_assimp();
        } else {
            load_assimp();
            load_illum();
        }
        state.SetIterationTime(illum_s);
    }
    state.counters["illum_s"] = illum_s;
    state.counters["assimp_s"] = assimp_s;
    state.counters["ratio"] = assimp_s > 0 ? illum_s / assimp_s : 0.0;
    state.counters["triangles"] = static_cast<double>(illum_tris);
    if (illum_tris != assimp_tris) {
        state.SkipWithError(
            fmt::format("illum reads {} triangles, assimp {}", illum_tris, assimp_tris).c_str());
    }
}

/// The grid, loaded once for all render benchmarks.
const scene::Mesh& loaded_grid() {
    static const scene::Mesh mesh = io::import_mesh(grid_path()).mesh;
    return mesh;
}

void bm_render(benchmark::State& state, scene::ShadingMode shading) {
    scene::Scene s = make_scene(loaded_grid(), shading);
    raster::Rasterizer rasterizer;
    raster::RasterOptions options;  // all cores
    image::Image img;
    rasterizer.render_into(s, options, img);  // warm-up: buffers allocated, pages touched
    for (auto _ : state) {
        rasterizer.render_into(s, options, img);
        benchmark::DoNotOptimize(img.pixels.data());
        benchmark::ClobberMemory();
    }
    state.counters["fps"] =
        benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["triangles"] = static_cast<double>(s.objects[0].mesh.triangle_count());
}

// ---- Peak memory in child processes -------------------------------------------------------

/// This process's peak resident set (VmHWM), in bytes: the child's own view, beside the
/// parent's ru_maxrss.
uint64_t own_peak_bytes() {
    std::ifstream in("/proc/self/status");
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("VmHWM:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
    }
    return 0;
}

/// The child: loads (and renders) and prints "<VmHWM bytes> <triangles>".
int run_child(const std::string& mode) {
    try {
        const std::string path = grid_path().string();
        uint64_t triangles = 0;
        if (mode == "illum") {
            io::ImportedMesh m = io::import_mesh(path);
            triangles = m.mesh.triangle_count();
            scene::Scene s = make_scene(std::move(m.mesh), scene::ShadingMode::Gouraud);
            m = {};
            raster::Rasterizer rasterizer;
            image::Image img;
            rasterizer.render_into(s, {}, img);
            s.render.shading = scene::ShadingMode::Phong;
            rasterizer.render_into(s, {}, img);
        } else if (mode == "assimp") {
            Assimp::Importer importer;
            const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate);
            if (!scene) throw IoError(importer.GetErrorString());
            triangles = assimp_triangles(*scene);
        } else {
            throw std::invalid_argument("unknown child mode " + mode);
        }
        std::printf("%llu %llu\n", static_cast<unsigned long long>(own_peak_bytes()),
                    static_cast<unsigned long long>(triangles));
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "scale_bench child: %s\n", e.what());
        return 1;
    }
}

/// A small process forked before anything is loaded, which starts the children on request, so
/// that their ru_maxrss starts from its small resident set, not the benchmark's.
class ChildLauncher {
public:
    struct Result {
        bool ok = false;
        uint64_t max_rss_bytes = 0;   ///< wait4's ru_maxrss
        uint64_t own_peak_bytes = 0;  ///< the child's VmHWM
        uint64_t triangles = 0;
        double seconds = 0;
    };

    void start() {
        int request[2], response[2];
        if (pipe(request) != 0 || pipe(response) != 0) return;
        pid_t pid = fork();
        if (pid < 0) return;
        if (pid == 0) {
            close(request[1]);
            close(response[0]);
            serve(request[0], response[1]);
            _exit(0);
        }
        close(request[0]);
        close(response[1]);
        m_request = request[1];
        m_response = fdopen(response[0], "r");
        m_pid = pid;
    }

    Result run(const std::string& mode) {
        Result r;
        if (m_pid < 0) return r;
        std::string line = mode + "\n";
        if (write(m_request, line.data(), line.size()) != static_cast<ssize_t>(line.size()))
            return r;
        char buffer[256];
        if (!std::fgets(buffer, sizeof buffer, m_response)) return r;
        int ok = 0;
        unsigned long long rss = 0, own = 0, tris = 0;
        if (std::sscanf(buffer, "%d %llu %lf %llu %llu", &ok, &rss, &r.seconds, &own, &tris) != 5) {
            return r;
        }
        r.ok = ok == 1;
        r.max_rss_bytes = rss;
        r.own_peak_bytes = own;
        r.triangles = tris;
        return r;
    }

    ~ChildLauncher() {
        if (m_pid < 0) return;
        close(m_request);  // the launcher ends at the end of its input
        std::fclose(m_response);
        waitpid(m_pid, nullptr, 0);
    }

private:
    int m_request = -1;
    std::FILE* m_response = nullptr;
    pid_t m_pid = -1;

    // In the launcher: one child per request line, answered with
    // "<ok> <ru_maxrss bytes> <seconds> <child's output>".
    static void serve(int requests, int responses) {
        std::FILE* in = fdopen(requests, "r");
        char mode[64];
        while (in && std::fgets(mode, sizeof mode, in)) {
            mode[std::strcspn(mode, "\n")] = '\0';
            int out[2];
            if (pipe(out) != 0) break;
            posix_spawn_file_actions_t actions;
            posix_spawn_file_actions_init(&actions);
            posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
            posix_spawn_file_actions_addclose(&actions, out[0]);
            posix_spawn_file_actions_addclose(&actions, out[1]);
            char exe[] = "/proc/self/exe";
            char flag[64];
            std::snprintf(flag, sizeof flag, "%s", child_flag);
            char* argv[] = {exe, flag, mode, nullptr};
            pid_t pid = -1;
            auto t0 = std::chrono::steady_clock::now();
            int spawned = posix_spawn(&pid, exe, &actions, nullptr, argv, environ);
            posix_spawn_file_actions_destroy(&actions);
            close(out[1]);
            std::string output;
            char buffer[256];
            for (ssize_t n; (n = read(out[0], buffer, sizeof buffer)) > 0;) {
                output.append(buffer, static_cast<size_t>(n));
            }
            close(out[0]);
            int status = 0;
            rusage usage{};
            bool ok = spawned == 0 && wait4(pid, &status, 0, &usage) == pid && WIFEXITED(status) &&
                      WEXITSTATUS(status) == 0;
            double seconds = seconds_since(t0);
            output.erase(output.find_last_not_of("\n") + 1);
            std::string answer = fmt::format("{} {} {} {}\n", ok ? 1 : 0,
                                             static_cast<uint64_t>(usage.ru_maxrss) * 1024, seconds,
                                             ok ? output : "0 0");
            if (write(responses, answer.data(), answer.size()) < 0) break;
        }
    }
};

ChildLauncher launcher;

void bm_peak(benchmark::State& state, std::string mode) {
    ChildLauncher::Result r;
    for (auto _ : state) {
        r = launcher.run(mode);
        if (!r.ok || r.triangles == 0) {
            state.SkipWithError(("the " + mode + " child failed (see its message above)").c_str());
            return;
        }
        state.SetIterationTime(r.seconds);
    }
    const double triangles = static_cast<double>(r.triangles);
    state.counters["bytes_per_triangle"] = static_cast<double>(r.max_rss_bytes) / triangles;
    state.counters["peak_MiB"] = static_cast<double>(r.max_rss_bytes) / (1 << 20);
    state.counters["own_hwm_bytes_per_tri"] = static_cast<double>(r.own_peak_bytes) / triangles;
    state.counters["triangles"] = triangles;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc == 3 && std::string(argv[1]) == child_flag) return run_child(argv[2]);
    launcher.start();  // before anything big is in memory
    try {
        ensure_grid_file();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "scale_bench: cannot make the mesh file: %s\n", e.what());
        return 1;
    }
    warm_page_cache(grid_path());

    benchmark::RegisterBenchmark("load/illum_vs_assimp", bm_load)
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime()
        ->Iterations(1);
    for (scene::ShadingMode mode : {scene::ShadingMode::Gouraud, scene::ShadingMode::Phong}) {
        benchmark::RegisterBenchmark(("render_1080p/" + scene::to_string(mode)).c_str(), bm_render,
                                     mode)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime()
            ->MinTime(2.0);
    }
    for (std::string mode : {"illum", "assimp"}) {
        std::string name =
            mode == "illum" ? "peak_rss/illum_load_render_1080p" : "peak_rss/assimp_import";
        benchmark::RegisterBenchmark(name.c_str(), bm_peak, mode)
            ->Unit(benchmark::kMillisecond)
            ->UseManualTime()
            ->Iterations(1)
            ->Repetitions(1);
    }
    return illum::bench::run_interleaved(argc, argv, 3);
}
