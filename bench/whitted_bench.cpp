// The Whitted scene (examples/whitted/whitted.toml, 1920x1080, one ray per pixel) against its
// peers, in the same run (issue 4, item 7):
//   process/illum    `illum render examples/whitted/whitted.toml --renderer whitted
//                    --threads N -o OUT.png` as a child process, the command a user types (N =
//                    2 as POV-Ray's +WT2; the default, all cores, is 2 on the 2-core machine):
//                    the whole process (start-up, load, Embree build, render, PNG write);
//   process/povray   ../shared/peers/povray/run.sh noaa 1920 1080 (POV-Ray 3.7, 2 threads,
//                    whole process), skipped with a message when povray is not installed;
//   rays/illum       render_whitted on an already built TraceScene: all rays it traces
//                    (camera, reflected, refracted, shadow) per second;
//   rays/embree_mix  the same rays (recorded from one render_whitted) replayed through Embree's
//                    raw rtcIntersect1 (camera, reflected, refracted) and rtcOccluded1 (shadow
//                    rays, with the Opaque rule's ray mask), one ray per call, on the same
//                    Embree scene and thread count: what the ray queries alone cost;
//   rays/embree_camera  raw rtcIntersect1 on the camera rays only (the original
//                    comparison: coherent rays, one per call).
// Both Embree rates include illum's sphere callbacks (the spheres are user geometry). Each
// benchmark runs 5 times, repetitions randomly interleaved; ratios compare medians.
//
//   build-trace/bench/whitted_bench
//   ILLUM_BENCH_THREADS=1 build-trace/bench/whitted_bench   (default 2 threads, as POV-Ray's)
#include "interleaved_main.h"
#include "io/scene_toml.h"
#include "trace/trace_scene.h"
#include "trace/whitted.h"

#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

namespace {

using namespace illum;

int bench_threads() {
    const char* t = std::getenv("ILLUM_BENCH_THREADS");
    return t != nullptr && std::atoi(t) > 0 ? std::atoi(t) : 2;
}

const std::string scene_file = ILLUM_SOURCE_DIR "/examples/whitted/whitted.toml";

std::string povray_script() {
    const char* env = std::getenv("ILLUM_POVRAY_RUN");
    return env != nullptr ? env : ILLUM_SOURCE_DIR "/../shared/peers/povray/run.sh";
}

std::filesystem::path out_dir() {
    auto dir = std::filesystem::temp_directory_path() / "illum-whitted-bench";
    std::filesystem::create_directories(dir);
    return dir;
}

double wall_seconds_of(const std::string& command) {
    auto t0 = std::chrono::steady_clock::now();
    int rc = std::system(command.c_str());
    auto t1 = std::chrono::steady_clock::now();
    if (rc != 0) return -1.0;
    return std::chrono::duration<double>(t1 - t0).count();
}

void run_process(benchmark::State& state, const std::string& command) {
    for (auto _ : state) {
        double s = wall_seconds_of(command);
        if (s < 0) {
            state.SkipWithError(("command failed: " + command).c_str());
            return;
        }
        state.SetIterationTime(s);
    }
}

void bm_process_illum(benchmark::State& state) {
    std::string cmd = std::string(ILLUM_CLI) + " render " + scene_file +
                      " --renderer whitted --threads " + std::to_string(bench_threads()) + " -o " +
                      (out_dir() / "illum.png").string() + " 2>/dev/null";
    run_process(state, cmd);
}

void bm_process_povray(benchmark::State& state) {
    if (std::system("command -v povray >/dev/null 2>&1") != 0) {
        state.SkipWithError("povray is not installed (bash scripts/install-peers.sh): skipped");
        return;
    }
    if (bench_threads() != 2) {
        state.SkipWithError("run.sh always uses 2 threads (+WT2): set ILLUM_BENCH_THREADS=2");
        return;
    }
    std::string cmd = "bash " + povray_script() + " noaa 1920 1080 " +
                      (out_dir() / "povray.png").string() + " >/dev/null 2>&1";
    run_process(state, cmd);
}

/// The scene and its Embree scene, built once for the in-process benchmarks.
struct Loaded {
    scene::Scene scene;
    std::unique_ptr<trace::TraceScene> ts;
};
Loaded& loaded() {
    static Loaded l = [] {
        Loaded x;
        x.scene = io::load_scene(scene_file);
        x.ts = std::make_unique<trace::TraceScene>(x.scene);
        return x;
    }();
    return l;
}

void bm_rays_illum(benchmark::State& state) {
    Loaded& l = loaded();
    trace::WhittedOptions options{bench_threads(), 1};
    trace::render_whitted(*l.ts, options);  // warm-up
    uint64_t rays = 0;
    for (auto _ : state) {
        trace::WhittedStats stats;
        benchmark::DoNotOptimize(trace::render_whitted(*l.ts, options, &stats));
        rays += stats.total();
    }
    state.counters["rays/s"] = benchmark::Counter(double(rays), benchmark::Counter::kIsRate);
}

/// The rays of one render, recorded once.
const trace::WhittedRayLog& ray_log() {
    static trace::WhittedRayLog log = [] {
        trace::WhittedRayLog l;
        trace::WhittedOptions options{bench_threads(), 1, &l};
        trace::render_whitted(*loaded().ts, options);
        return l;
    }();
    return log;
}

void bm_rays_embree_mix(benchmark::State& state) {
    const trace::WhittedRayLog& log = ray_log();
    RTCScene rtc = loaded().ts->rtc_scene();
    const unsigned opaque = trace::rtc_ray_mask(trace::Occluders::Opaque);
    const size_t n_rays = log.rays.size(), n_shadow = log.shadow_rays.size();
    tbb::task_arena arena(bench_threads());
    std::atomic<uint64_t> hits{0};
    auto to_rtc = [](const Ray& ray, RTCRay& r) {
        r.org_x = ray.origin.x, r.org_y = ray.origin.y, r.org_z = ray.origin.z;
        r.dir_x = ray.direction.x, r.dir_y = ray.direction.y, r.dir_z = ray.direction.z;
        r.tnear = ray.tmin, r.tfar = ray.tmax;
        r.time = 0, r.mask = ~0u, r.id = 0, r.flags = 0;
    };
    auto pass = [&] {
        arena.execute([&] {
            const size_t total = n_rays + n_shadow;
            tbb::parallel_for(tbb::blocked_range<size_t>(0, total, 4096),
                              [&](const tbb::blocked_range<size_t>& r) {
                                  uint64_t n = 0;
                                  RTCIntersectContext ctx;
                                  rtcInitIntersectContext(&ctx);
                                  for (size_t i = r.begin(); i < r.end(); ++i) {
                                      if (i < n_rays) {
                                          RTCRayHit rh;
                                          to_rtc(log.rays[i], rh.ray);
                                          rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                                          rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                                          rtcIntersect1(rtc, &ctx, &rh);
                                          n += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
                                      } else {
                                          RTCRay ray;
                                          to_rtc(log.shadow_rays[i - n_rays], ray);
                                          ray.mask = opaque;
                                          rtcOccluded1(rtc, &ctx, &ray);
                                          n += ray.tfar < 0.0f;
                                      }
                                  }
                                  hits += n;
                              });
        });
    };
    pass();  // warm-up
    uint64_t rays = 0;
    for (auto _ : state) {
        pass();
        rays += n_rays + n_shadow;
    }
    benchmark::DoNotOptimize(hits.load());
    state.counters["rays/s"] = benchmark::Counter(double(rays), benchmark::Counter::kIsRate);
}

void bm_rays_embree_camera(benchmark::State& state) {
    Loaded& l = loaded();
    const scene::Scene& s = l.scene;
    const int w = s.image.width, h = s.image.height;
    trace::CameraRays camera(s.camera, w, h);
    RTCScene rtc = l.ts->rtc_scene();
    tbb::task_arena arena(bench_threads());
    std::atomic<uint64_t> hits{0};
    auto pass = [&] {
        arena.execute([&] {
            tbb::parallel_for(
                tbb::blocked_range<int>(0, h, 16), [&](const tbb::blocked_range<int>& r) {
                    uint64_t n = 0;
                    RTCIntersectContext ctx;
                    rtcInitIntersectContext(&ctx);
                    for (int y = r.begin(); y < r.end(); ++y) {
                        for (int x = 0; x < w; ++x) {
                            Ray ray = camera.ray({float(x) + 0.5f, float(y) + 0.5f});
                            RTCRayHit rh;
                            rh.ray.org_x = ray.origin.x, rh.ray.org_y = ray.origin.y,
                            rh.ray.org_z = ray.origin.z;
                            rh.ray.dir_x = ray.direction.x, rh.ray.dir_y = ray.direction.y,
                            rh.ray.dir_z = ray.direction.z;
                            rh.ray.tnear = ray.tmin, rh.ray.tfar = ray.tmax;
                            rh.ray.time = 0, rh.ray.mask = ~0u, rh.ray.id = 0, rh.ray.flags = 0;
                            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                            rtcIntersect1(rtc, &ctx, &rh);
                            n += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
                        }
                    }
                    hits += n;
                });
        });
    };
    pass();  // warm-up
    uint64_t rays = 0;
    for (auto _ : state) {
        pass();
        rays += uint64_t(w) * uint64_t(h);
    }
    benchmark::DoNotOptimize(hits.load());
    state.counters["rays/s"] = benchmark::Counter(double(rays), benchmark::Counter::kIsRate);
}

using Run = benchmark::BenchmarkReporter::Run;

/// The console output, then illum / POV-Ray process time and illum / Embree ray rate.
class RatioReporter : public benchmark::ConsoleReporter {
public:
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& run : runs) {
            if (!illum::bench::is_representative(run)) continue;
            std::string name = illum::bench::registered_name(run);
            m_seconds[name] = run.GetAdjustedRealTime() / 1e3;  // milliseconds
            auto it = run.counters.find("rays/s");
            if (it != run.counters.end()) m_rate[name] = it->second.value;
        }
        ConsoleReporter::ReportRuns(runs);
    }
    void Finalize() override {
        ConsoleReporter::Finalize();
        std::printf("\nWhitted scene 1920x1080, %d threads, medians of the same run:\n",
                    bench_threads());
        auto illum = m_seconds.find("process/illum"), pov = m_seconds.find("process/povray");
        if (illum != m_seconds.end() && pov != m_seconds.end()) {
            std::printf(
                "  whole process: illum %.3f s, POV-Ray %.3f s, ratio %.3f (target <= 0.33)\n",
                illum->second, pov->second, illum->second / pov->second);
        } else {
            std::printf("  whole process: POV-Ray not measured (not installed?)\n");
        }
        if (m_rate.count("rays/embree_mix") != 0) {
            const trace::WhittedRayLog& log = ray_log();
            size_t camera =
                size_t(loaded().scene.image.width) * size_t(loaded().scene.image.height);
            std::printf("  rays of one frame: %zu camera, %zu reflected/refracted, %zu shadow\n",
                        camera, log.rays.size() - camera, log.shadow_rays.size());
        }
        auto ri = m_rate.find("rays/illum"), rm = m_rate.find("rays/embree_mix"),
             rc = m_rate.find("rays/embree_camera");
        if (ri != m_rate.end() && rc != m_rate.end()) {
            std::printf(
                "  rays: illum %.2f M/s (all Whitted rays, shaded) against Embree raw "
                "rtcIntersect1 on the camera rays %.2f M/s: %.0f %% (target >= 70 %%)\n",
                ri->second / 1e6, rc->second / 1e6, 100.0 * ri->second / rc->second);
        }
        if (ri != m_rate.end() && rm != m_rate.end()) {
            std::printf(
                "  rays: illum %.2f M/s against Embree raw rtcIntersect1/rtcOccluded1 on "
                "the same ray mix %.2f M/s: %.0f %%\n",
                ri->second / 1e6, rm->second / 1e6, 100.0 * ri->second / rm->second);
        }
    }

private:
    std::map<std::string, double> m_seconds, m_rate;
};

}  // namespace

int main(int argc, char** argv) {
    benchmark::RegisterBenchmark("process/illum", bm_process_illum)
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime()
        ->Iterations(1);
    benchmark::RegisterBenchmark("process/povray", bm_process_povray)
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime()
        ->Iterations(1);
    benchmark::RegisterBenchmark("rays/illum", bm_rays_illum)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->Iterations(2);
    benchmark::RegisterBenchmark("rays/embree_mix", bm_rays_embree_mix)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->Iterations(2);
    benchmark::RegisterBenchmark("rays/embree_camera", bm_rays_embree_camera)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->Iterations(5);
    RatioReporter reporter;
    return illum::bench::run_interleaved(argc, argv, 5, &reporter);
}
