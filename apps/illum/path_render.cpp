#include "path_render.h"

#include "common.h"
#include "core/error.h"
#include "image/tonemap.h"
#include "interrupt.h"
#include "io/exr.h"
#include "io/file_write.h"
#include "io/image_io.h"
#include "io/render_state.h"
#include "render/render.h"
#include "scene/limits.h"
#include "trace/film_denoise.h"
#include "trace/path.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <limits>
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

/// The feature layers --aov writes, with Cycles' pass and channel names where Cycles has the
/// pass (Denoising Albedo, Denoising Normal, Depth, Position, IndexOB, Noisy Image, Sample
/// Count).
struct AovKind {
    const char* name;
    const char* layer;
    std::vector<std::string> channels;
};
const std::vector<AovKind>& aov_kinds() {
    static const std::vector<AovKind> kinds = {
        {"albedo", "Denoising Albedo", {"R", "G", "B"}},
        {"normal", "Denoising Normal", {"X", "Y", "Z"}},
        {"depth", "Depth", {"Z"}},
        {"position", "Position", {"X", "Y", "Z"}},
        {"object", "IndexOB", {"X"}},
        {"variance", "Variance", {"R", "G", "B"}},
        {"halves", "Half A", {"R", "G", "B"}},  // and "Half B"
        {"samples", "Sample Count", {"X"}},
        {"error", "Relative Error", {"X"}},
        {"noisy", "Noisy Image", {"R", "G", "B"}},
    };
    return kinds;
}

std::string format_count(double n) {
    if (n >= 1e9) return fmt::format("{:.2f}G", n / 1e9);
    if (n >= 1e6) return fmt::format("{:.2f}M", n / 1e6);
    if (n >= 1e3) return fmt::format("{:.1f}k", n / 1e3);
    return fmt::format("{:.0f}", n);
}

/// Every pixel divided by the largest finite value of its first channel (for a preview).
image::Image normalised(image::Image img) {
    float top = 0.0f;
    for (const Color& c : img.pixels)
        if (std::isfinite(c.x) && c.x < 1e9f) top = std::max(top, c.x);
    for (Color& c : img.pixels) c = c.x < 1e9f && top > 0.0f ? Color(c.x / top) : Color(0.0f);
    return img;
}

/// A layer's image, and its PNG preview (colours in [0, 1]).
struct AovImage {
    image::Image linear;
    image::Image preview;
};

AovImage aov_image(const std::string& name, const trace::Film& film,
                   const std::optional<image::DenoiseResult>& denoised, bool odd_half) {
    const size_t n = film.pixel_count();
    AovImage a;
    if (name == "albedo") {
        a.linear = film.feature_albedo();
        a.preview = a.linear;
    } else if (name == "normal") {
        a.linear = film.feature_normal();
        a.preview = a.linear;
        for (Color& c : a.preview.pixels) c = 0.5f * c + Color(0.5f);
    } else if (name == "depth") {
        a.linear = film.feature_depth();
        a.preview = normalised(a.linear);
    } else if (name == "position") {
        a.linear = film.feature_position();
        a.preview = a.linear;
        Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
        for (size_t i = 0; i < n; ++i) {
            if (film.features->hits[i] == 0) continue;
            lo = glm::min(lo, a.linear.pixels[i]);
            hi = glm::max(hi, a.linear.pixels[i]);
        }
        for (Color& c : a.preview.pixels)
            c = glm::clamp((c - lo) / glm::max(hi - lo, Vec3(1e-20f)), 0.0f, 1.0f);
    } else if (name == "object") {
        a.linear = image::Image(film.width, film.height);
        a.preview = a.linear;
        for (size_t i = 0; i < n; ++i) {
            uint32_t id = film.features->object[i];
            a.linear.pixels[i] = Color(static_cast<float>(id));
            // A colour per id (a multiplicative hash), black for the background.
            uint32_t h = id * 2654435761u;
            if (id != 0)
                a.preview.pixels[i] =
                    Color(static_cast<float>((h >> 8) & 255u), static_cast<float>((h >> 16) & 255u),
                          static_cast<float>((h >> 24) & 255u)) /
                    255.0f;
        }
    } else if (name == "variance") {
        a.linear = film.variance_of_mean();
        a.preview = a.linear;
        image::Image mean = film.image();
        // The relative standard error, 1 = white.
        for (size_t i = 0; i < n; ++i)
            a.preview.pixels[i] = glm::min(
                glm::sqrt(a.linear.pixels[i]) / (mean.pixels[i] + Color(0.01f)), Color(1.0f));
    } else if (name == "halves") {
        a.linear = film.half_image(odd_half);
        a.preview = a.linear;
    } else if (name == "samples") {
        a.linear = image::Image(film.width, film.height);
        for (size_t i = 0; i < n; ++i)
            a.linear.pixels[i] = Color(static_cast<float>(film.count[i]));
        a.preview = normalised(a.linear);
    } else if (name == "error") {
        std::vector<float> e = denoised ? denoised->relative_error : trace::relative_error(film);
        a.linear = image::Image(film.width, film.height);
        for (size_t i = 0; i < n; ++i) a.linear.pixels[i] = Color(e[i]);
        a.preview = normalised(a.linear);
    } else if (name == "noisy") {
        a.linear = film.image();
        a.preview = a.linear;
    }
    return a;
}

/// Writes the image and the --aov layers as one multi-layer EXR (Cycles' names:
/// "ViewLayer.Combined.R", ...) and, with --aov-png, OUT.LAYER.png previews.
void write_with_aovs(const image::Image& combined, const trace::Film& film,
                     const std::optional<image::DenoiseResult>& denoised,
                     const std::filesystem::path& out, const PathCliOptions& o,
                     const PathSettings& ps) {
    std::vector<std::string> names;
    for (const std::string& name : o.aov) {
        if (name == "all") {
            for (const AovKind& k : aov_kinds()) names.push_back(k.name);
        } else {
            names.push_back(name);
        }
    }
    std::vector<AovImage> images;
    std::vector<io::ExrLayer> layers;
    images.reserve(names.size() + 1);
    std::vector<std::string> written;
    for (const std::string& name : names) {
        if (std::find(written.begin(), written.end(), name) != written.end()) continue;
        written.push_back(name);
        for (const AovKind& k : aov_kinds()) {
            if (name != k.name) continue;
            images.push_back(aov_image(name, film, denoised, false));
            if (name == "halves") images.push_back(aov_image(name, film, denoised, true));
        }
    }
    layers.push_back({"ViewLayer.Combined", {"R", "G", "B"}, &combined});
    size_t at = 0;
    for (const std::string& name : written) {
        for (const AovKind& k : aov_kinds()) {
            if (name != k.name) continue;
            layers.push_back(
                {std::string("ViewLayer.") + k.layer, k.channels, &images[at++].linear});
            if (name == "halves")
                layers.push_back({"ViewLayer.Half B", k.channels, &images[at++].linear});
        }
    }
    io::write_exr_layers(layers, out);
    if (!o.aov_png) return;
    std::filesystem::path base = out;
    base.replace_extension();
    at = 0;
    for (const std::string& name : written) {
        auto png = [&](const std::string& suffix, const image::Image& preview) {
            std::filesystem::path p = base;
            p += "." + suffix + ".png";
            const bool colour = name == "halves" || name == "noisy";
            io::write_image(colour ? image::tone_mapped(preview, ps.tonemap, ps.exposure) : preview,
                            p, colour || name == "albedo" ? Encoding::Srgb : Encoding::Raw);
        };
        if (name == "halves") {
            png("half_a", images[at++].preview);
            png("half_b", images[at++].preview);
        } else {
            png(name, images[at++].preview);
        }
    }
}

}  // namespace

std::string aov_names_list() {
    std::string list;
    for (const AovKind& k : aov_kinds()) list += (list.empty() ? "" : ", ") + std::string(k.name);
    return list;
}

std::vector<std::string> aov_choices() {
    std::vector<std::string> names{"all"};
    for (const AovKind& k : aov_kinds()) names.push_back(k.name);
    return names;
}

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
    if (target_error)
        flag("render.target_error", fmt::format("{}", *target_error), "--target-error");
    if (denoise) flag("render.denoise", std::string(enum_name(*denoise)), "--denoise");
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
    cmd.add_option("--target-error", o.target_error,
                   "Adaptive sampling: stop each pixel once its estimated relative error (the "
                   "square root of its relMSE; with --denoise, the denoised pixel's) is below "
                   "E, --spp being each pixel's most; 0 = off (default: [render] target_error, "
                   "0). Cycles' noise threshold is alike (0.01 by default)")
        ->check(non_negative_number())  // the upper bound is [render] target_error's
        ->type_name("E")
        ->group(group);
    cmd.add_option("--min-spp", o.min_spp,
                   "Adaptive sampling: samples every pixel takes before the first error "
                   "estimate (Cycles' Min Samples); 0 = automatic: spp / 16 in [4, 16]")
        ->check(CLI::Range(0, 1 << 24))
        ->group(group);
    add_enum_option(cmd, "--denoise", o.denoise,
                    "Denoiser: none, apr (Adaptive Polynomial Rendering, Moon et al. 2016), "
                    "first-order (its first-order regression alone) (default: [render] "
                    "denoise, none)")
        ->group(group);
    cmd.add_option("--aov", o.aov,
                   "Write feature layers (AOVs) beside the image in the EXR output (-o "
                   "OUT.exr), comma-separated: " +
                       aov_names_list() + ", or all")
        ->delimiter(',')
        ->check(CLI::IsMember(aov_choices()))
        ->group(group);
    cmd.add_flag("--aov-png", o.aov_png,
                 "With --aov: also a PNG preview of each layer, OUT.LAYER.png")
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

    if (!o.aov.empty() && ext != ".exr")
        throw UsageError(
            fmt::format("--aov: the layers go into one EXR file; -o {} is not .exr", out.string()));
    const bool adaptive = scene.render.target_error > 0.0f;
    const bool denoising = scene.render.denoise != scene::Denoiser::None;
    // A render state holds the sums of a uniform render: adaptive counts and feature buffers
    // are not in it, so such renders neither write one nor resume from one.
    const bool stateful = !adaptive && !denoising && o.aov.empty();
    const char* stateless_why = adaptive    ? "an adaptive render (--target-error)"
                                : denoising ? "a denoised render (--denoise)"
                                            : "a render with --aov";
    if (!o.resume.empty() && !stateful)
        throw UsageError(
            fmt::format("--resume: {} cannot be resumed; its state is not kept", stateless_why));

    InterruptGuard interrupt;  // from here on, SIGINT and SIGTERM stop the render cleanly
    render::RenderOptions options;
    options.spp = ps.spp;
    options.seed = ps.seed;
    options.time_limit = o.time_limit;
    options.filter = ps.filter;
    options.sampler = ps.sampler;
    options.threads = threads;
    options.features = !o.aov.empty();
    options.min_spp = o.min_spp;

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
        if (stream || !state_fits || !stateful || state_spp == spp) return;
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
    if (!o.aov.empty()) {
        write_with_aovs(result.image, *result.film, result.denoised, out, o, ps);
    } else if (result.denoised) {
        write_output(result.image, out, scene, ps);
    } else {
        write_image_at(*result.film, s.spp);
    }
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
    if (s.emission_rays > 0) {
        fmt::print(stderr,
                   "illum: emission edges: {} emission-only camera rays at {} pixels (a light's or "
                   "the background's outline)\n",
                   s.emission_rays, s.emission_pixels);
    }
    if (adaptive) {
        fmt::print(stderr,
                   "illum: adaptive sampling: target error {}, mean {:.1f} spp (min {}, max {}), "
                   "{} rounds ({:.3f} s of error estimates), {}\n",
                   scene.render.target_error, s.mean_spp, s.min_spp, s.spp, s.adaptive_rounds,
                   s.estimate_seconds,
                   s.converged ? "every pixel below the target or at --spp"
                               : "stopped before every pixel reached the target");
    }
    if (result.denoised) {
        const image::DenoiseResult& d = *result.denoised;
        size_t orders[5] = {};
        for (uint8_t k : d.order) ++orders[std::min<size_t>(k, 4)];
        const double n = std::max<double>(1.0, static_cast<double>(d.order.size()));
        fmt::print(
            stderr,
            "illum: denoise {}: {:.3f} s (after the render's {:.3f} s), {} outlier pixels "
            "spread; order 0/1/2/3/input: {:.0f}/{:.0f}/{:.0f}/{:.0f}/{:.0f} %\n",
            to_string(scene.render.denoise), d.seconds, s.seconds, d.outliers,
            100.0 * static_cast<double>(orders[0]) / n, 100.0 * static_cast<double>(orders[1]) / n,
            100.0 * static_cast<double>(orders[2]) / n, 100.0 * static_cast<double>(orders[3]) / n,
            100.0 * static_cast<double>(orders[4]) / n);
    }
    if (s.stopped) {
        throw Interrupted(fmt::format(
            "interrupted by {}: wrote {} with the {} whole samples per pixel done{}",
            signal_name(InterruptGuard::signal_number()), out.string(), s.spp,
            stream        ? std::string()
            : !stateful   ? fmt::format("; no render state: {} cannot be resumed", stateless_why)
            : !state_fits ? fmt::format("; no render state: its name would be too long")
                          : fmt::format("; continue with --resume {}", state_path.string())));
    }
}

}  // namespace illum::cli
