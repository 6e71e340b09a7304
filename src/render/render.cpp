#include "render/render.h"

#include "raster/rasterizer.h"
#include "scene/limits.h"
#include "trace/film_denoise.h"
#include "trace/trace_scene.h"

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>
#include <utility>

namespace illum::render {

scene::RenderKind render_kind(Renderer renderer) {
    switch (renderer) {
        case Renderer::Raster: return scene::RenderKind::Raster;
        case Renderer::Whitted: return scene::RenderKind::Whitted;
        case Renderer::Path: return scene::RenderKind::Path;
    }
    return scene::RenderKind::Raster;
}

RenderResult render(const scene::Scene& scene, Renderer renderer, RenderOptions options) {
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    if (renderer != Renderer::Path && (options.aa < 1 || options.aa > scene::max_aa)) {
        throw std::invalid_argument(
            fmt::format("aa {} is out of range; allowed [1, {}]", options.aa, scene::max_aa));
    }
    RenderResult result;
    switch (renderer) {
        case Renderer::Raster: {
            raster::RasterOptions o;
            o.threads = options.threads;
            o.aa = options.aa;
            o.stop = options.stop;
            result.image = raster::render(scene, o);
            result.stopped = options.stop != nullptr && *options.stop != 0;
            break;
        }
        case Renderer::Whitted: {
            trace::WhittedOptions o;
            o.threads = options.threads;
            o.aa = options.aa;
            o.stop = options.stop;
            result.image = trace::render_whitted(scene, o, &result.whitted);
            result.stopped = result.whitted.stopped;
            break;
        }
        case Renderer::Path: {
            trace::TraceScene ts(scene);
            trace::PathOptions o;
            o.spp = options.spp.value_or(scene.render.spp);
            o.seed = options.seed.value_or(scene.render.seed);
            o.max_depth = scene.render.max_depth;
            o.filter = options.filter.value_or(scene.render.filter);
            o.sequence = options.sampler.value_or(scene.render.sampler);
            o.threads = options.threads;
            o.time_limit = options.time_limit;
            o.stop = options.stop;
            o.on_pass = std::move(options.on_pass);
            const scene::Denoiser denoiser = options.denoise.value_or(scene.render.denoise);
            o.adaptive.target_error = options.target_error.value_or(scene.render.target_error);
            o.adaptive.min_spp = options.min_spp;
            o.keep_features = options.features || denoiser != scene::Denoiser::None;
            o.keep_halves = options.features;
            if (denoiser != scene::Denoiser::None) o.emission_spp = trace::denoiser_emission_spp;
            if (o.adaptive.target_error > 0.0f && denoiser != scene::Denoiser::None)
                o.adaptive.estimate_error = trace::denoiser_error(denoiser, options.threads);
            trace::PathResult r = options.resume
                                      ? trace::render_path(ts, o, std::move(*options.resume))
                                      : trace::render_path(ts, o);
            if (denoiser != scene::Denoiser::None && r.stats.mean_spp > 0.0) {
                result.denoised = trace::denoise_film(r.film, denoiser, options.threads);
                result.image = result.denoised->image;
            } else {
                result.image = r.film.image();
            }
            result.path = r.stats;
            result.stopped = r.stats.stopped;
            result.film = std::move(r.film);
            break;
        }
    }
    result.seconds = std::chrono::duration<double>(clock::now() - start).count();
    return result;
}

}  // namespace illum::render
