// The path tracer's film through the denoisers of image/denoise.h: the film's statistics and
// feature buffers as the denoiser's input, and the denoiser's error estimate as adaptive
// sampling's (PathOptions::adaptive.estimate_error).
#pragma once

#include "image/denoise.h"
#include "scene/scene.h"
#include "trace/film.h"

#include <functional>
#include <vector>

namespace illum::trace {

/// Emission-only camera rays per pixel at an emission edge when a render is denoised
/// (PathOptions::emission_spp): the denoiser adds the directly seen emission back as sampled,
/// so a light's edge keeps its pixel-coverage noise unless it is sampled apart. 256 take a
/// pixel's coverage error to 1/16 of 1 spp's.
inline constexpr int denoiser_emission_spp = 256;

/// The film's mean less the directly seen emission (denoise_film adds it back), its variance
/// of the mean, and the feature buffers. Throws
/// std::invalid_argument for a film without feature buffers (Film::keep_features).
image::DenoiseInput denoise_input(const Film& film);

/// The denoiser's options for `denoiser` (not Denoiser::None).
image::AprOptions denoiser_options(scene::Denoiser denoiser, int threads);

/// Denoises the film with `denoiser` (not Denoiser::None).
image::DenoiseResult denoise_film(const Film& film, scene::Denoiser denoiser, int threads);
/// The same with the denoiser's options given.
image::DenoiseResult denoise_film(const Film& film, const image::AprOptions& options);

/// Adaptive sampling's estimate when the image shown is the denoiser's: each pixel's estimated
/// relative error of the reconstruction (image/denoise.h), not of the noisy pixel.
std::function<std::vector<float>(const Film&, const std::vector<uint8_t>&)> denoiser_error(
    scene::Denoiser denoiser, int threads);

}  // namespace illum::trace
