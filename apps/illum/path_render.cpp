#include "path_render.h"

#include "common.h"
#include "core/error.h"
#include "image/tonemap.h"
#include "interrupt.h"
#include "io/file_write.h"
#include "io/image_io.h"
#include "io/render_state.h"
#include "render/render.h"
#include "scene/limits.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <unistd.h>

namespace illum::cli {

namespace {

/// The path tracer's settings: each flag, or the scene's key of the same name.
struct PathSettings {
    int spp;
    uint32_t seed;
    PixelFilter filter;
    float exposure;
    ToneMap tonemap;
    SampleSequence sampler;
};

/// The flags are in the scene's keys already (key_overrides); `--spp 0` is the flag's own.
PathSettings resolve(const PathCliOptions& o, const scene::RenderSettings& r) {
    return {o.spp == 0 ? 0 : r.spp, r.seed, r.filter, r.exposure, r.tonemap, r.sampler};
}

void write_output(const image::Image& linear, const std::filesystem::path& out,
                  const scene::Scene& scene, const PathSettings& o) {
    std::string ext = io::image_extension(out);
    if (ext == ".png") {
        io::write_image(image::tone_mapped(linear, o.tonemap, o.exposure), out,
                        scene.image.encoding);
    } else {
        io::write_image(linear, out, scene.image.encoding);  // linear radiance
    }
}

std::string format_count(double n) {
    if (n >= 1e9) return fmt::format("{:.2f}G", n / 1e9);
    if (n >= 1e6) return fmt::format("{:.2f}M", n / 1e6);
    if (n >= 1e3) return fmt::format("{:.1f}k", n / 1e3);
    return fmt::format("{:.0f}", n);
}

}  // namespace

std::vector<io::KeyOverride> PathCliOptions::key_overrides() const {
    std::vector<io::KeyOverride> out;
    auto flag = [&](const char* key, std::string value, const char* name) {
        out.push_back({key, std::move(value), name});
    };
    if (spp && *spp > 0) flag("render.spp", std::to_string(*spp), "--spp");
    if (seed) flag("render.seed", std::to_string(*seed), "--seed");
    if (filter) flag("render.filter", std::string(enum_name(*filter)), "--filter");
    if (exposure) flag("render.exposure", fmt::format("{}", *exposure), "--exposure");
    if (tonemap) flag("render.tonemap", std::string(enum_name(*tonemap)), "--tonemap");
    if (sampler) flag("render.sampler", std::string(enum_name(*sampler)), "--sampler");
    return out;
}

void add_path_options(CLI::App& cmd, PathCliOptions& o) {
    const char* group = "Path tracer (--renderer path)";
    cmd.add_option("--spp", o.spp,
                   "Samples per pixel; 0 = as many as --time-limit allows (default: [render] spp, "
                   "64)")
        ->check(non_negative_number())  // the upper bound is [render] spp's (the reader's)
        ->group(group);
    cmd.add_option("--seed", o.seed, "Seed of the sample sequence (default: [render] seed, 0)")
        ->group(group);
    cmd.add_option("--time-limit", o.time_limit,
                   "Stop after this many seconds (between passes); 0 = no limit")
        ->check(non_negative_number())
        ->group(group);
    cmd.add_option("--checkpoint", o.checkpoint,
                   "Write the image so far and its render state OUT.illum-state every K seconds "
                   "(atomically); 0 = only at the end")
        ->check(non_negative_number())
        ->group(group);
    add_enum_option(cmd, "--filter", o.filter,
                    "Pixel filter: box (1 pixel), tent (radius 1), gaussian (default: [render] "
                    "filter, box)")
        ->group(group);
    cmd.add_option("--exposure", o.exposure,
                   "PNG only: scale by 2^EXPOSURE before tone mapping (default: [render] "
                   "exposure, 0)")
        ->check(finite_number())
        ->group(group);
    add_enum_option(cmd, "--tonemap", o.tonemap,
                    "PNG only: none (clip), reinhard or aces (default: [render] tonemap, none)")
        ->group(group);
    add_enum_option(cmd, "--sampler", o.sampler,
                    "Sample sequence: sobol (Owen-scrambled) or independent (default: [render] "
                    "sampler, sobol)")
        ->group(group);
    cmd.add_option("--resume", o.resume,
                   "Continue the render state STATE (OUT.illum-state, written at checkpoints, "
                   "on Ctrl-C/SIGTERM and at the end of a checkpointed render) to --spp in "
                   "all: the image is bit-identical to an uninterrupted render. The scene and "
                   "settings must be the state's")
        ->type_name("STATE")
        ->group(group);
}

void run_path_render(const scene::Scene& scene, const std::filesystem::path& out,
                     const PathCliOptions& o, int threads) {
    const PathSettings ps = resolve(o, scene.render);
    using clock = std::chrono::steady_clock;
    if (ps.spp == 0 && !(o.time_limit > 0.0)) throw UsageError("--spp 0 needs a --time-limit");
    std::string ext = io::image_extension(out);
    if (ext != ".png" && ext != ".pfm" && ext != ".exr")
        throw UsageError(
            fmt::format("-o {}: the path tracer writes .png, .pfm or .exr", out.string()));

    InterruptGuard interrupt;  // from here on, SIGINT and SIGTERM stop the render cleanly
    render::RenderOptions options;
    options.spp = ps.spp;
    options.seed = ps.seed;
    options.time_limit = o.time_limit;
    options.filter = ps.filter;
    options.sampler = ps.sampler;
    options.threads = threads;

    // The render state: what the film depends on, checked against a state to resume.
    io::RenderStateInfo info;
    info.version = ILLUM_VERSION;
    info.width = scene.image.width;
    info.height = scene.image.height;
    info.seed = ps.seed;
    info.max_depth = scene.render.max_depth;
    info.filter = to_string(ps.filter);
    info.sampler = to_string(ps.sampler);
    info.scene = io::scene_digest(scene);
    trace::Film film(scene.image.width, scene.image.height);
    uint64_t resumed_nonfinite = 0;
    if (!o.resume.empty()) {
        io::RenderState state = io::read_render_state(o.resume);
        std::vector<std::string> differences = io::render_state_differences(state.info, info);
        if (!differences.empty()) {
            std::string list;
            for (const std::string& d : differences) list += (list.empty() ? "" : "; ") + d;
            throw IoError(
                fmt::format("cannot resume from '{}': it is the state of another "
                            "render ({})",
                            o.resume, list));
        }
        if (ps.spp > 0 && state.info.spp > static_cast<uint32_t>(ps.spp)) {
            throw UsageError(fmt::format("--resume {}: the state has {} spp, more than --spp {}",
                                         o.resume, state.info.spp, ps.spp));
        }
        film.sum = std::move(state.sum);
        film.sum_sq = std::move(state.sum_sq);
        std::fill(film.count.begin(), film.count.end(), state.info.spp);
        resumed_nonfinite = state.info.nonfinite_samples;
        fmt::print(stderr, "illum: resuming {} at {} spp\n", o.resume, state.info.spp);
    }
    // No state beside /dev/stdout or a FIFO: there is no folder to put it in.
    const bool stream = io::writes_straight(out);
    const std::filesystem::path state_path = io::render_state_path(out);
    // The state's name is the image's plus ".illum-state": for an image name near the file
    // system's limit it cannot exist. Checkpoints need it, so refuse them now rather than after
    // the first K seconds; an interrupt then writes the image alone and says so.
    const long name_max =
        ::pathconf(out.parent_path().empty() ? "." : out.parent_path().c_str(), _PC_NAME_MAX);
    const bool state_fits = stream || state_path.filename().string().size() <=
                                          static_cast<size_t>(name_max > 0 ? name_max : 255);
    if (!state_fits && (o.checkpoint > 0.0 || !o.resume.empty())) {
        throw UsageError(fmt::format(
            "-o {}: the render state's name '{}' would be longer than "
            "the {} bytes a file name may have; --checkpoint and "
            "--resume need it: choose a shorter -o",
            out.string(), state_path.filename().string(), name_max > 0 ? name_max : 255));
    }
    int image_spp = -1, state_spp = -1;  // what is on disk, to write each only once
    auto write_image_at = [&](const trace::Film& f, int spp) {
        if (image_spp == spp) return;
        write_output(f.image(), out, scene, ps);
        image_spp = spp;
    };
    auto write_state_at = [&](const trace::Film& f, int spp, uint64_t nonfinite) {
        if (stream || !state_fits || state_spp == spp) return;
        info.spp = static_cast<uint32_t>(spp);
        info.nonfinite_samples = resumed_nonfinite + nonfinite;
        io::write_render_state(state_path, info, f.sum, f.sum_sq);
        state_spp = spp;
    };

    options.stop = InterruptGuard::flag();

    const bool tty = ::isatty(::fileno(stderr)) != 0;
    auto last_write = clock::now();
    auto last_line = clock::now();
    bool printed_bar = false;
    options.on_pass = [&](const trace::PathProgress& p, const trace::Film& film) {
        auto now = clock::now();
        if (o.checkpoint > 0.0 &&
            std::chrono::duration<double>(now - last_write).count() >= o.checkpoint) {
            write_image_at(film, p.spp_done);
            write_state_at(film, p.spp_done, p.nonfinite_samples);
            last_write = now;
        }
        double fraction = p.spp_target > 0     ? static_cast<double>(p.spp_done) / p.spp_target
                          : o.time_limit > 0.0 ? std::min(1.0, p.elapsed / o.time_limit)
                                               : 0.0;
        std::string left = p.remaining >= 0.0 ? fmt::format("{:.1f} s left", p.remaining) : "";
        std::string spp = p.spp_target > 0 ? fmt::format("{}/{} spp", p.spp_done, p.spp_target)
                                           : fmt::format("{} spp", p.spp_done);
        if (tty) {
            constexpr int bar_width = 30;
            int filled = static_cast<int>(fraction * bar_width);
            fmt::print(stderr, "\r[{}{}] {:3.0f}% {}  {} samples/s  {:.1f} s  {}   ",
                       std::string(static_cast<size_t>(filled), '#'),
                       std::string(static_cast<size_t>(bar_width - filled), ' '), 100.0 * fraction,
                       spp, format_count(p.samples_per_second), p.elapsed, left);
            printed_bar = true;
        } else if (std::chrono::duration<double>(now - last_line).count() >= 1.0) {
            fmt::print(stderr, "illum: path {} ({:.0f}%), {} samples/s, {:.1f} s, {}\n", spp,
                       100.0 * fraction, format_count(p.samples_per_second), p.elapsed, left);
            last_line = now;
        }
    };

    options.resume = std::move(film);
    render::RenderResult result = render::render(scene, render::Renderer::Path, std::move(options));
    if (printed_bar) fmt::print(stderr, "\n");

    const trace::PathStats& s = result.path;
    if (s.stopped && s.spp == 0) {
        // A black image would clobber what `out` held, and a state of nothing saves nothing.
        throw Interrupted(
            fmt::format("interrupted by {} before the first samples were whole: "
                        "nothing written",
                        signal_name(InterruptGuard::signal_number())));
    }
    write_image_at(*result.film, s.spp);
    if (s.stopped || o.checkpoint > 0.0 || !o.resume.empty())
        write_state_at(*result.film, s.spp, s.nonfinite_samples);
    if (s.nonfinite_samples > 0) {
        fmt::print(stderr, "illum: warning: {} samples were NaN or infinite; counted as 0\n",
                   s.nonfinite_samples);
    }
    fmt::print(stderr,
               "illum: path tracer: {} spp{}, {} paths/s, {} rays/s, {:.3f} s, seed {}, filter "
               "{}, max_depth {}\n",
               s.spp,
               s.stopped
                   ? fmt::format(" (stopped by {})", signal_name(InterruptGuard::signal_number()))
               : s.timed_out ? std::string(" (time limit)")
                             : std::string(),
               format_count(static_cast<double>(s.paths) / std::max(s.seconds, 1e-9)),
               format_count(static_cast<double>(s.rays) / std::max(s.seconds, 1e-9)), s.seconds,
               ps.seed, to_string(ps.filter), scene.render.max_depth);
    if (s.stopped) {
        throw Interrupted(fmt::format(
            "interrupted by {}: wrote {} with the {} whole samples per pixel done{}",
            signal_name(InterruptGuard::signal_number()), out.string(), s.spp,
            stream        ? std::string()
            : !state_fits ? fmt::format("; no render state: its name would be too long")
                          : fmt::format("; continue with --resume {}", state_path.string())));
    }
}

}  // namespace illum::cli
