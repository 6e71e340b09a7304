// Frames per second of illum's rasterizer beside Mesa's llvmpipe on the same scenes, in the
// same run, and the ratio between them.
//
//   build/bench/raster_bench                       # all scenes, 2 threads each
//   ILLUM_BENCH_THREADS=1 build/bench/raster_bench --benchmark_filter=sphere16k
//
// Scenes (issue 2, item 10): (a) a UV sphere of 1,000,000 triangles (501 stacks x 1000
// slices) at 1920x1080, (b) a sphere of 16,128 triangles (64 x 128) at 512x512; one point and
// one directional light, model = opengl. illum renders flat, Gouraud and Phong shading;
// llvmpipe draws the same geometry from buffer objects with the fixed-function pipeline
// (GL_FLAT, GL_SMOOTH) and with the GLSL per-fragment program for Phong shading. A frame is
// clear + draw to completion (illum: the linear float image in memory; llvmpipe: glFinish, no
// read-back). Both use the same number of threads (llvmpipe: LP_NUM_THREADS).
//
// (d) pbr (issue 14): scenes (a) and (b) with glTF's metallic-roughness material (base
// (0.3, 0.8, 0.1), metallic 0.3, roughness 0.4), Phong and Gouraud shading. Its peer is the
// viewer's GLSL program (apps/illum-view/shaders: glTF's BRDF, tested equal to the rasterizer
// in tests/viewer) on llvmpipe, drawn into its RGBA32F framebuffer object, glFinish, no
// read-back; built when the viewer is.
//
// (e) shadows (issue 14): scenes (a) and (b) with a floor under the sphere and shadow maps
// (render.shadows: a cube map for the point light, one orthographic view for the directional
// one, 1024 x 1024 texels each, filter radius 1), Gouraud and Phong shading. Its peer is the
// viewer's GLSL with the same shadow maps (drawn on llvmpipe every frame, as illum draws them
// every frame), tested equal to the rasterizer in tests/viewer.
//
// (c) bunny_1080p (issue 3, item 6): examples/bunny/bunny.toml, the Stanford bunny from Debian's
// glmark2-data (69,666 triangles, angle-weighted normals), loaded with io::load_scene and drawn
// at 1920x1080 with model = opengl and flat_rule = provoking (what llvmpipe's fixed-function
// path draws), by both renderers. Without the package the bunny benchmarks are skipped with an
// error message; the others still run.
#include "core/error.h"
#include "image/image.h"
#include "interleaved_main.h"
#include "io/scene_toml.h"
#include "raster/rasterizer.h"
#include "scene/primitives.h"
#include "support/gl_reference.h"
#ifdef ILLUM_BENCH_VIEWER
#include "gl_context.h"
#include "gl_renderer.h"
#endif

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

using namespace illum;

namespace {

int bench_threads() {
    const char* env = std::getenv("ILLUM_BENCH_THREADS");
    if (env && std::atoi(env) > 0) return std::atoi(env);
    return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

struct SceneSpec {
    const char* name;
    int width, height, stacks, slices;
};
constexpr SceneSpec sphere1m = {"sphere1M_1080p", 1920, 1080, 501, 1000};
constexpr SceneSpec sphere16k = {"sphere16k_512", 512, 512, 64, 128};

scene::Scene make_scene(const SceneSpec& spec, scene::ShadingMode shading) {
    scene::Scene s;
    s.image.width = spec.width;
    s.image.height = spec.height;
    s.image.encoding = Encoding::Raw;
    s.camera.eye = {0.0f, 0.0f, 3.0f};
    s.camera.fov = 45.0f;
    s.camera.near = 0.5f;
    s.camera.far = 10.0f;
    s.render.shading = shading;
    s.render.model = scene::IlluminationModel::OpenGL;
    s.render.flat_rule = scene::FlatRule::Provoking;  // what GL_FLAT does
    scene::Material m;
    m.ambient = m.diffuse = {0.3f, 0.8f, 0.1f};
    m.specular = Vec3(0.9f);
    m.shininess = 30.0f;
    s.materials = {m};
    scene::Light point;
    point.position = {2.0f, 3.0f, 4.0f, 1.0f};
    point.ambient = Vec3(0.1f);
    scene::Light sun;
    sun.position = {-1.0f, 0.5f, 1.0f, 0.0f};
    sun.diffuse = sun.specular = Vec3(0.4f);
    s.lights = {point, sun};
    scene::Object sphere;
    sphere.shape = scene::ShapeKind::Sphere;
    sphere.stacks = spec.stacks;
    sphere.slices = spec.slices;
    sphere.mesh = scene::make_sphere(1.0f, spec.stacks, spec.slices);
    s.objects = {sphere};
    return s;
}

void run_illum(benchmark::State& state, const scene::Scene& s) {
    raster::Rasterizer rasterizer;
    raster::RasterOptions options;
    options.threads = bench_threads();
    image::Image img;
    rasterizer.render_into(s, options, img);  // warm-up: buffers allocated, pages touched
    for (auto _ : state) {
        rasterizer.render_into(s, options, img);
        benchmark::DoNotOptimize(img.pixels.data());
        benchmark::ClobberMemory();
    }
    state.counters["fps"] =
        benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["threads"] = options.threads;
}

void run_llvmpipe(benchmark::State& state, const scene::Scene& s) {
    test::GlReference gl(s.image.width, s.image.height);
    try {
        gl.upload(s);
    } catch (const std::exception& e) {
        state.SkipWithError(("llvmpipe cannot draw this scene: " + std::string(e.what())).c_str());
        return;
    }
    gl.draw();  // warm-up: shaders compiled, buffers resident
    for (auto _ : state) gl.draw();
    state.counters["fps"] =
        benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.SetLabel(gl.renderer());
}

void bm_illum(benchmark::State& state, SceneSpec spec, scene::ShadingMode shading) {
    run_illum(state, make_scene(spec, shading));
}

void bm_llvmpipe(benchmark::State& state, SceneSpec spec, scene::ShadingMode shading) {
    run_llvmpipe(state, make_scene(spec, shading));
}

/// Scene (a) or (b) with glTF's metallic-roughness material.
scene::Scene make_pbr_scene(const SceneSpec& spec, scene::ShadingMode shading) {
    scene::Scene s = make_scene(spec, shading);
    s.materials[0].pbr = scene::PbrMaterial{{0.3f, 0.8f, 0.1f}, 0.3f, 0.4f};
    return s;
}

void bm_illum_pbr(benchmark::State& state, SceneSpec spec, scene::ShadingMode shading) {
    run_illum(state, make_pbr_scene(spec, shading));
}

/// Scene (a) or (b) on a floor, with shadow maps.
scene::Scene make_shadow_scene(const SceneSpec& spec, scene::ShadingMode shading) {
    scene::Scene s = make_scene(spec, shading);
    s.render.shadows = true;
    scene::Object floor;
    floor.shape = scene::ShapeKind::Plane;
    floor.mesh = scene::make_plane();
    floor.translate = {0.0f, -1.05f, 0.0f};
    floor.scale = {4.0f, 1.0f, 4.0f};
    s.objects.push_back(floor);
    return s;
}

void bm_illum_shadows(benchmark::State& state, SceneSpec spec, scene::ShadingMode shading) {
    run_illum(state, make_shadow_scene(spec, shading));
}

#ifdef ILLUM_BENCH_VIEWER
/// The viewer's GLSL on llvmpipe: draw into its framebuffer object, glFinish, no read-back.
void run_viewer(benchmark::State& state, const scene::Scene& s) {
    std::unique_ptr<view::GlContext> context;
    try {
        context = view::GlContext::headless();
    } catch (const std::exception& e) {
        state.SkipWithError(("no OpenGL 3.3 context: " + std::string(e.what())).c_str());
        return;
    }
    view::GlRenderer gl;
    gl.upload(s);
    view::DrawOptions options;
    options.reuse_shadow_maps = false;                   // drawn every frame, as illum draws them
    gl.draw(s, s.image.width, s.image.height, options);  // warm-up: programs compiled
    gl.finish();
    for (auto _ : state) {
        gl.draw(s, s.image.width, s.image.height, options);
        gl.finish();
    }
    state.counters["fps"] =
        benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.SetLabel("viewer GLSL");
}

void bm_llvmpipe_pbr(benchmark::State& state, SceneSpec spec, scene::ShadingMode shading) {
    run_viewer(state, make_pbr_scene(spec, shading));
}

void bm_llvmpipe_shadows(benchmark::State& state, SceneSpec spec, scene::ShadingMode shading) {
    run_viewer(state, make_shadow_scene(spec, shading));
}
#endif

constexpr const char* bunny_scene_file = ILLUM_SOURCE_DIR "/examples/bunny/bunny.toml";

/// examples/bunny/bunny.toml, loaded once (the import and the normals take a while), or why it
/// could not be loaded.
struct LoadedBunny {
    scene::Scene scene;
    std::string error;
};
const LoadedBunny& bunny_scene() {
    static const LoadedBunny loaded = [] {
        LoadedBunny b;
        try {
            b.scene = io::load_scene(bunny_scene_file);
        } catch (const InputError& e) {
            b.error = std::string("cannot load ") + bunny_scene_file +
                      " (is Debian's glmark2-data "
                      "installed? scripts/install-deps.sh): " +
                      e.what();
        } catch (const std::exception& e) {
            b.error = std::string("cannot load ") + bunny_scene_file + ": " + e.what();
        }
        return b;
    }();
    return loaded;
}

/// The bunny scene at 1920x1080 with `shading`, set up so that llvmpipe draws the same thing.
const scene::Scene* bunny_1080p(benchmark::State& state, scene::ShadingMode shading,
                                scene::Scene& out) {
    const LoadedBunny& b = bunny_scene();
    if (!b.error.empty()) {
        state.SkipWithError(b.error.c_str());
        return nullptr;
    }
    out = b.scene;
    out.image.width = 1920;
    out.image.height = 1080;
    out.image.encoding = Encoding::Raw;
    out.render.shading = shading;
    out.render.model = scene::IlluminationModel::OpenGL;  // llvmpipe's fixed-function lighting
    out.render.flat_rule = scene::FlatRule::Provoking;    // what GL_FLAT does
    return &out;
}

void bm_illum_bunny(benchmark::State& state, scene::ShadingMode shading) {
    scene::Scene s;
    if (bunny_1080p(state, shading, s)) run_illum(state, s);
}

void bm_llvmpipe_bunny(benchmark::State& state, scene::ShadingMode shading) {
    scene::Scene s;
    if (bunny_1080p(state, shading, s)) run_llvmpipe(state, s);
}

/// Prints the usual console output, then illum's frame rate over llvmpipe's per scene and mode.
class RatioReporter : public benchmark::ConsoleReporter {
public:
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& run : runs) {
            if (!illum::bench::is_representative(run)) continue;
            m_seconds[illum::bench::registered_name(run)] = run.GetAdjustedRealTime();
        }
        ConsoleReporter::ReportRuns(runs);
    }
    void Finalize() override {
        ConsoleReporter::Finalize();
        std::printf(
            "\nillum / llvmpipe frame-rate ratio (same run, %d threads each; > 1: illum "
            "faster)\n",
            bench_threads());
        for (const auto& [name, seconds] : m_seconds) {
            if (name.rfind("illum/", 0) != 0) continue;
            std::string peer = "llvmpipe/" + name.substr(6);
            auto it = m_seconds.find(peer);
            if (it == m_seconds.end()) continue;
            std::printf("  %-24s illum %8.2f fps   llvmpipe %8.2f fps   ratio %.2fx\n",
                        name.substr(6).c_str(), 1.0 / seconds * time_unit_scale(),
                        1.0 / it->second * time_unit_scale(), it->second / seconds);
        }
    }

private:
    // Adjusted times are in the benchmark's unit: milliseconds here.
    static double time_unit_scale() { return 1e3; }
    std::map<std::string, double> m_seconds;
};

}  // namespace

int main(int argc, char** argv) {
    // llvmpipe reads its thread count when the context is made: match illum's.
    std::string threads = std::to_string(bench_threads());
    setenv("LP_NUM_THREADS", threads.c_str(), 0);

    using scene::ShadingMode;
    for (const SceneSpec& spec : {sphere1m, sphere16k}) {
        for (ShadingMode mode : {ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong}) {
            std::string suffix = std::string(spec.name) + "/" + scene::to_string(mode);
            benchmark::RegisterBenchmark(("illum/" + suffix).c_str(), bm_illum, spec, mode)
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime()
                ->MinTime(2.0);
            benchmark::RegisterBenchmark(("llvmpipe/" + suffix).c_str(), bm_llvmpipe, spec, mode)
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime()
                ->MinTime(2.0);
        }
    }
    for (const SceneSpec& spec : {sphere1m, sphere16k}) {
        for (ShadingMode mode : {ShadingMode::Gouraud, ShadingMode::Phong}) {
            std::string suffix = std::string(spec.name) + "/pbr-" + scene::to_string(mode);
            benchmark::RegisterBenchmark(("illum/" + suffix).c_str(), bm_illum_pbr, spec, mode)
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime()
                ->MinTime(2.0);
#ifdef ILLUM_BENCH_VIEWER
            benchmark::RegisterBenchmark(("llvmpipe/" + suffix).c_str(), bm_llvmpipe_pbr, spec,
                                         mode)
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime()
                ->MinTime(2.0);
#endif
        }
    }
    for (const SceneSpec& spec : {sphere1m, sphere16k}) {
        for (ShadingMode mode : {ShadingMode::Gouraud, ShadingMode::Phong}) {
            std::string suffix = std::string(spec.name) + "/shadows-" + scene::to_string(mode);
            benchmark::RegisterBenchmark(("illum/" + suffix).c_str(), bm_illum_shadows, spec, mode)
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime()
                ->MinTime(2.0);
#ifdef ILLUM_BENCH_VIEWER
            benchmark::RegisterBenchmark(("llvmpipe/" + suffix).c_str(), bm_llvmpipe_shadows, spec,
                                         mode)
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime()
                ->MinTime(2.0);
#endif
        }
    }
    for (ShadingMode mode : {ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong}) {
        std::string suffix = std::string("bunny_1080p/") + scene::to_string(mode);
        benchmark::RegisterBenchmark(("illum/" + suffix).c_str(), bm_illum_bunny, mode)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime()
            ->MinTime(2.0);
        benchmark::RegisterBenchmark(("llvmpipe/" + suffix).c_str(), bm_llvmpipe_bunny, mode)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime()
            ->MinTime(2.0);
    }
    RatioReporter reporter;
    return illum::bench::run_interleaved(argc, argv, 3, &reporter);
}
