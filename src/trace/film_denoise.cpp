#include "trace/film_denoise.h"

#include <cmath>
#include <stdexcept>

namespace illum::trace {

namespace {
constexpr int feedback_radius = 2;
/// Below this albedo a channel's radiance is not light times albedo (emission, a black texel):
/// its albedo's noise is not propagated.
constexpr float min_albedo = 0.02f;

}  // namespace

image::DenoiseInput denoise_input(const Film& film) {
    if (!film.features) throw std::invalid_argument("denoising needs the film's feature buffers");
    image::DenoiseInput in;
    // The directly seen emission is left out, and added back after (denoise_film).
    const image::Image emission = film.path_emission();
    in.color = film.image();
    for (size_t i = 0; i < in.color.pixels.size(); ++i) in.color.pixels[i] -= emission.pixels[i];
    in.color_variance = film.residual_variance();
    in.albedo = film.feature_albedo();
    in.normal = film.feature_normal();
    in.depth = film.feature_depth();
    in.albedo_variance = film.feature_albedo_variance();
    in.normal_variance = film.feature_normal_variance();
    in.depth_variance = film.feature_depth_variance();
    return in;
}

image::AprOptions denoiser_options(scene::Denoiser denoiser, int threads) {
    if (denoiser == scene::Denoiser::None) throw std::invalid_argument("no denoiser chosen");
    image::AprOptions o;
    o.threads = threads;
    if (denoiser == scene::Denoiser::FirstOrder) o.fixed_order = 1;
    return o;
}

image::DenoiseResult denoise_film(const Film& film, scene::Denoiser denoiser, int threads) {
    return denoise_film(film, denoiser_options(denoiser, threads));
}

image::DenoiseResult denoise_film(const Film& film, const image::AprOptions& options) {
    const image::DenoiseInput in = denoise_input(film);
    image::DenoiseResult r = image::denoise_apr(in, options);
    // Emission back in (with the emission-only camera rays' samples, where the render took
    // them: path.h, PathOptions::emission_spp); its coverage noise joins the estimated error.
    const image::Image emission = film.feature_emission();
    const image::Image emission_variance = film.feature_emission_variance();
    // The fit takes each pixel's albedo as given, so the albedo's own sampling error (a fine
    // texture or an edge in the pixel, seen by few camera rays) passes into the result unseen
    // by the fit's variance: to first order (y / albedo)^2 var(albedo) per channel. Without it
    // adaptive sampling stops such pixels at the first round.
    const image::Image& albedo = in.albedo;
    const image::Image& albedo_variance = in.albedo_variance;

    for (size_t i = 0; i < r.image.pixels.size(); ++i) {
        const Color before = r.image.pixels[i];
        const Color after = before + emission.pixels[i];
        r.image.pixels[i] = after;
        float albedo_mse = 0.0f;
        for (int c = 0; c < 3; ++c) {
            const float a = albedo.pixels[i][c];
            if (a > min_albedo)
                albedo_mse += before[c] * before[c] / (a * a) * albedo_variance.pixels[i][c];
        }
        const float e = r.relative_error[i];
        const float b2 = image::error_scale(before);
        const float a2 = image::error_scale(after);
        const Color& ev = emission_variance.pixels[i];
        r.relative_error[i] =
            std::sqrt((e * e * b2 + (ev.x + ev.y + ev.z + albedo_mse) / 3.0f) / a2);
    }
    return r;
}

std::function<std::vector<float>(const Film&, const std::vector<uint8_t>&)> denoiser_error(
    scene::Denoiser denoiser, int threads) {
    (void)denoiser_options(denoiser, threads);  // refuses Denoiser::None now, not per round
    return [denoiser, threads](const Film& film, const std::vector<uint8_t>& active) {
        image::AprOptions o = denoiser_options(denoiser, threads);
        o.only = &active;
        // Between rounds the estimate only says where to sample: a 5 x 5 window, first order and
        // one stage cost a quarter of the final reconstruction and, measured on the Cornell
        // box, reach the same error in the same time (docs/path-tracing.md, "Adaptive
        // sampling").
        o.radius = feedback_radius;
        o.max_order = 1;
        o.stages = 1;
        return denoise_film(film, o).relative_error;
    };
}

}  // namespace illum::trace
