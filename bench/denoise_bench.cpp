// Adaptive sampling and APR denoising (issue 13) against plain Monte Carlo and against Blender
// Cycles, whole `illum render` processes (what a user waits for), in one run:
//
//   build/bench/denoise_bench                 # both parts, 3 interleaved repetitions
//   build/bench/denoise_bench --reps 5
//   build/bench/denoise_bench --scenes-only   # part 2 only (no blender needed)
//
// Part 1, Cornell box (examples/cornell, 256 x 256) against tests/data/cornell's Cycles
// reference (8192 spp):
//   1. Cycles at 256 spp, REPS times: its RMSE (the median) is the target.
//   2. Cycles with its own adaptive sampling (at most 1024 spp): the largest noise threshold of
//      0.01, 0.009, 0.008, 0.007, 0.005, 0.0035 whose RMSE reaches the target.
//   3. illum adaptive + APR (`--spp 1024 --target-error E --denoise apr`): the largest E of
//      0.5 ... 0.02 whose mean squared error over seeds 1, 2, 3 reaches the target's square.
//   4. REPS interleaved whole-process timings of the three at their settings; ratios of the
//      medians, and illum's split (render with its error estimates, denoise) from its summary.
// Part 2, equal time, each of the Cornell box and examples/denoising/{glossy,glass,texture}
// against its reference (tests/data/denoising/README.md), for N = 16 and 64 spp:
//   uniform: APR on N spp (render + denoise, time t_apr) against plain MC at the spp that
//            takes t_apr (N t_apr / t_mc, rounded);
//   adaptive: APR with adaptive sampling (--target-error E --min-spp N/8), the smallest E of a
//            list whose whole process takes no longer than plain MC at N spp, against that MC.
// Also APR at 256 spp (consistency: the error must keep falling), the error in the band around
// the reference's edges, and the mean against the reference's (energy).
#include "cycles_peer.h"
#include "image/metrics.h"
#include "io/image_io.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace illum;
namespace fs = std::filesystem;
using bench::median;
using bench::seconds_since;

namespace {

const fs::path source_dir = ILLUM_SOURCE_DIR;
const fs::path work = fs::temp_directory_path() / "illum_denoise_bench";

struct IllumRun {
    double wall = NAN;     ///< the whole process
    double render = NAN;   ///< the path tracer's own time (with adaptive error estimates)
    double denoise = 0.0;  ///< the denoiser's
    double mean_spp = NAN;
    image::Image image;
};

/// `illum render SCENE --renderer path ARGS -o OUT.exr` as a process; its times from stderr.
IllumRun run_illum(const fs::path& scene, const std::string& args) {
    fs::create_directories(work);
    const fs::path out = work / "illum.exr", log = work / "illum_err.txt";
    std::string cmd = "'" + std::string(ILLUM_CLI) + "' render '" + scene.string() +
                      "' --renderer path " + args + " -o '" + out.string() + "' 2> '" +
                      log.string() + "'";
    auto start = std::chrono::steady_clock::now();
    int status = std::system(cmd.c_str());
    IllumRun r;
    r.wall = seconds_since(start);
    if (status != 0) {
        std::printf("  illum failed: %s (see %s)\n", cmd.c_str(), log.c_str());
        return r;
    }
    std::ifstream in(log);
    std::string line;
    while (std::getline(in, line)) {
        size_t p;
        if ((p = line.find("illum: path tracer: ")) != std::string::npos) {
            // "... paths/s, ... rays/s, 0.515 s, seed ..."
            size_t s = line.find(" s, seed");
            size_t c = line.rfind(", ", s);
            if (s != std::string::npos && c != std::string::npos)
                r.render = std::atof(line.c_str() + c + 2);
            size_t spp = line.find("path tracer: ");
            r.mean_spp = std::atof(line.c_str() + spp + 13);
        }
        if ((p = line.find("illum: denoise ")) != std::string::npos) {
            size_t colon = line.find(": ", p + 15);
            r.denoise = std::atof(line.c_str() + colon + 2);
        }
        if ((p = line.find(", mean ")) != std::string::npos &&
            line.find("adaptive sampling") != std::string::npos)
            r.mean_spp = std::atof(line.c_str() + p + 7);
    }
    r.image = io::read_image(out);
    return r;
}

double mse(const image::Image& a, const image::Image& b) {
    double e = image::rmse(a, b);
    return e * e;
}

void cornell_against_cycles(int reps) {
    const fs::path scene = source_dir / "examples/cornell/cornell.toml";
    const image::Image reference =
        io::read_image(source_dir / "tests/data/cornell/cycles_cornell_256.exr");
    std::printf("Part 1: Cornell box, 256 x 256, against Cycles (same run, whole processes)\n");
    std::vector<bench::CyclesRun> c256;
    for (int r = 1; r <= reps; ++r)
        c256.push_back(bench::run_cycles(source_dir, 256, r, reference));
    std::vector<double> rmses;
    for (const auto& c : c256) rmses.push_back(c.rmse);
    const double target = median(rmses);
    std::printf("  Cycles 256 spp: RMSE %.5f (median of %d): the target\n", target, reps);

    double threshold = 0.0;
    for (double t : {0.01, 0.009, 0.008, 0.007, 0.005, 0.0035}) {
        bench::CyclesRun c = bench::run_cycles(source_dir, 1024, 1, reference, t);
        std::printf("  Cycles adaptive, threshold %.4f: RMSE %.5f, %.2f s whole\n", t, c.rmse,
                    c.wall);
        if (c.rmse <= target) {
            threshold = t;
            break;
        }
    }

    double error = 0.0;
    for (double e : {0.5, 0.4, 0.3, 0.25, 0.2, 0.15, 0.12, 0.1, 0.08, 0.06, 0.04, 0.02}) {
        double sum = 0.0;
        for (int seed = 1; seed <= 3; ++seed) {
            IllumRun r =
                run_illum(scene, "--spp 1024 --seed " + std::to_string(seed) + " --target-error " +
                                     std::to_string(e) + " --denoise apr");
            sum += mse(r.image, reference);
        }
        std::printf("  illum adaptive + APR, target error %.3f: RMSE %.5f (mean over 3 seeds)\n", e,
                    std::sqrt(sum / 3.0));
        if (sum / 3.0 <= target * target) {
            error = e;
            break;
        }
    }
    if (error == 0.0) {
        std::printf("  illum adaptive + APR did not reach the target\n");
        return;
    }
    std::vector<double> cw, cr, aw, iw, ir, id, ispp;
    for (int r = 1; r <= reps; ++r) {
        bench::CyclesRun c = bench::run_cycles(source_dir, 256, 10 + r, reference);
        cw.push_back(c.wall);
        cr.push_back(c.render);
        if (threshold > 0.0)
            aw.push_back(bench::run_cycles(source_dir, 1024, 10 + r, reference, threshold).wall);
        IllumRun i =
            run_illum(scene, "--spp 1024 --seed " + std::to_string(10 + r) + " --target-error " +
                                 std::to_string(error) + " --denoise apr");
        iw.push_back(i.wall);
        ir.push_back(i.render);
        id.push_back(i.denoise);
        ispp.push_back(i.mean_spp);
    }
    std::printf("  timings (median of %d, interleaved):\n", reps);
    std::printf("    Cycles 256 spp:              %.2f s whole (%.2f s render)\n", median(cw),
                median(cr));
    if (threshold > 0.0)
        std::printf("    Cycles adaptive %.4f:       %.2f s whole\n", threshold, median(aw));
    else
        std::printf("    Cycles adaptive: no threshold tried reached the target\n");
    std::printf(
        "    illum adaptive+APR %.3f:      %.2f s whole: render %.2f s (mean %.1f spp, error "
        "estimates included), denoise %.2f s, start-up, load and write the rest\n",
        error, median(iw), median(ir), median(ispp), median(id));
    std::printf("  ratio illum / Cycles 256 spp (whole process): %.3f (target <= 0.15)\n",
                median(iw) / median(cw));
    if (threshold > 0.0)
        std::printf("  ratio illum / Cycles adaptive (whole process): %.3f (target <= 0.25)\n",
                    median(iw) / median(aw));
}

struct SceneCase {
    const char* name;
    fs::path scene;
    fs::path reference;
};

void equal_time(int reps) {
    const SceneCase cases[] = {
        {"cornell", source_dir / "examples/cornell/cornell.toml",
         source_dir / "tests/data/cornell/cycles_cornell_256.exr"},
        {"glossy", source_dir / "examples/denoising/glossy.toml",
         source_dir / "tests/data/denoising/glossy_ref.exr"},
        {"glass", source_dir / "examples/denoising/glass.toml",
         source_dir / "tests/data/denoising/glass_ref.exr"},
        {"texture", source_dir / "examples/denoising/texture.toml",
         source_dir / "tests/data/denoising/texture_ref.exr"},
    };
    std::printf("\nPart 2: equal time (whole processes), against plain Monte Carlo at N spp\n");
    std::printf(
        "  uniform: APR on N spp (render + denoise, time t) against MC at the spp that "
        "takes t\n");
    std::printf(
        "  adaptive: --target-error E --min-spp N/8 --denoise apr, the smallest E of "
        "0.3 ... 0.018 that takes no longer than MC at N spp\n");
    std::printf("  %-8s %4s  %9s | %9s %9s %6s | %9s %6s %7s | %9s %9s  %7s\n", "scene", "N", "MC",
                "APR unif", "MC @t", "ratio", "APR adapt", "ratio", "E", "edge MC", "edge APR",
                "mean");
    for (const SceneCase& c : cases) {
        const image::Image reference = io::read_image(c.reference);
        double ref_mean = 0.0;
        for (const Color& p : reference.pixels) ref_mean += p.x + p.y + p.z;
        const std::vector<uint8_t> band = image::edge_band(reference);
        double previous = INFINITY;
        for (int spp : {16, 64, 256}) {
            const std::string n = std::to_string(spp);
            std::vector<double> t_mc, t_apr;
            IllumRun mc, apr;
            for (int r = 0; r < (spp == 256 ? 1 : reps); ++r) {  // 256: the trend only
                mc = run_illum(c.scene, "--spp " + n + " --seed 5");
                apr = run_illum(c.scene, "--spp " + n + " --seed 5 --denoise apr");
                t_mc.push_back(mc.wall);
                t_apr.push_back(apr.wall);
            }
            const double rel_apr = image::rel_mse(apr.image, reference);
            const bool falling = rel_apr < previous;
            previous = rel_apr;
            if (spp == 256) {
                std::printf("  %-8s %4d  %9s | %9.3g %s\n", c.name, spp, "", rel_apr,
                            falling ? "(APR's error still falling)" : "(APR's error NOT falling)");
                continue;
            }
            const double rel_mc = image::rel_mse(mc.image, reference);
            const int equal_spp =
                static_cast<int>(std::lround(spp * median(t_apr) / std::max(1e-9, median(t_mc))));
            IllumRun mc_eq = run_illum(c.scene, "--spp " + std::to_string(equal_spp) + " --seed 5");
            const double rel_eq = image::rel_mse(mc_eq.image, reference);
            // Adaptive APR within MC's time at N spp.
            IllumRun best;
            double best_e = 0.0;
            for (double e : {0.3, 0.2, 0.15, 0.12, 0.1, 0.08, 0.06, 0.045, 0.035, 0.025, 0.018}) {
                std::vector<double> t;
                IllumRun a;
                for (int r = 0; r < reps; ++r) {
                    a = run_illum(c.scene, "--spp " + std::to_string(16 * spp) + " --min-spp " +
                                               std::to_string(std::max(2, spp / 8)) +
                                               " --target-error " + std::to_string(e) +
                                               " --seed 5 --denoise apr");
                    t.push_back(a.wall);
                }
                if (median(t) > median(t_mc)) break;
                best = std::move(a);
                best_e = e;
            }
            const double rel_ad = best_e > 0.0 ? image::rel_mse(best.image, reference) : NAN;
            const image::Image& shown = best_e > 0.0 ? best.image : apr.image;
            double mean = 0.0;
            for (const Color& p : shown.pixels) mean += p.x + p.y + p.z;
            std::printf(
                "  %-8s %4d  %9.3g | %9.3g %9.3g %5.1fx | %9.3g %5.1fx %7.3f | %9.3g %9.3g "
                " %+6.2f%%  (MC %.2f s, APR uniform %.2f s = MC at %d spp)%s\n",
                c.name, spp, rel_mc, rel_apr, rel_eq, rel_eq / rel_apr, rel_ad, rel_mc / rel_ad,
                best_e, image::rel_mse_where(mc.image, reference, band, 1),
                image::rel_mse_where(shown, reference, band, 1), 100.0 * (mean / ref_mean - 1.0),
                median(t_mc), median(t_apr), equal_spp,
                falling ? "" : " (APR's error NOT falling)");
            std::fflush(stdout);
        }
    }
}

}  // namespace

int main(int argc, char** argv) {
    int reps = 3;
    bool scenes_only = false;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "--reps" && i + 1 < argc) {
            reps = std::max(1, std::atoi(argv[++i]));
        } else if (a == "--scenes-only") {
            scenes_only = true;
        } else {
            std::fprintf(stderr, "usage: denoise_bench [--reps N] [--scenes-only]\n");
            return 2;
        }
    }
    if (!scenes_only) {
        if (bench::have_blender()) {
            cornell_against_cycles(reps);
        } else {
            std::printf("Part 1 skipped: no blender on PATH (apt-get install -y blender)\n");
        }
    }
    equal_time(reps);
    return 0;
}
