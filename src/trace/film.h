// The path tracer's film: per-pixel sums of radiance samples in double precision, the pixel
// filter, and the images made from them.
//
// Pixel filters are applied by importance sampling (Ernst et al. 2006, "Filter importance
// sampling"; pbrt-v4's default): each sample of pixel (x, y) is taken at the film point
// (x + 0.5, y + 0.5) + offset, the offset drawn from the filter's own distribution, and counts
// with weight 1 in that pixel only. The pixel value is the plain mean of its samples, which
// estimates the filter-weighted integral of the image around the pixel centre. No splatting, so
// a pixel's value depends on its own samples only (the same at any thread count).
//   box      offset uniform in [-1/2, 1/2]^2 (the default; one pixel wide)
//   tent     separable triangle of radius 1 pixel (1 - |x|)(1 - |y|), inverted per axis
//   gaussian radially symmetric Gaussian, sigma = 0.5 pixel, truncated at radius 1.5 pixels
//            (exact inverse of the truncated radial distribution)
#pragma once

#include "core/color.h"
#include "core/enum_names.h"
#include "core/math.h"
#include "core/sampler.h"
#include "image/image.h"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace illum::trace {

using illum::PixelFilter;  // core/sampler.h: a scene setting ([render] filter) as well

/// The offset from the pixel centre, in pixels, for u in [0, 1)^2.
Vec2 sample_pixel_filter(PixelFilter filter, Vec2 u);

/// What the first visible surface of one camera sample shows, besides its radiance: the
/// feature buffers (AOVs) of denoisers and compositing. Taken at the first vertex of the path
/// whose BSDF is not purely specular (mirrors and glass are looked through, as Cycles' denoising
/// passes do), albedo scaled by the specular throughput up to it.
struct SampleFeatures {
    Color albedo{0.0f};   ///< diffuse + glossy reflectance (textured), times the throughput
    Vec3 normal{0.0f};    ///< world-space shading normal, on the side the ray came from
    Vec3 position{0.0f};  ///< world-space point
    float depth = -1.0f;  ///< distance along the camera ray to its first hit; < 0: no hit
    uint32_t object = 0;  ///< first hit's object index + 1; 0 = background
    /// What the camera ray sees emitted, directly: the first hit's emission or the background.
    /// Denoisers filter the rest (the radiance less this) and add it back: it has no noise but
    /// its pixel coverage, and filtering it with the lit surfaces around would blur a light.
    Color emission{0.0f};
};

/// Per-pixel sums of SampleFeatures, kept when a render asks for AOVs or a denoiser. Floats:
/// the features are bounded, and a feature film is 4 x 20 bytes per pixel.
struct FeatureFilm {
    std::vector<Vec3> albedo, albedo_sq;  ///< sums and sums of squares over all samples
    std::vector<Vec3> normal, normal_sq;
    std::vector<Vec3> position;               ///< over the samples that hit something
    std::vector<float> depth, depth_sq;       ///< over the samples that hit something
    std::vector<uint32_t> hits;               ///< samples that hit something
    std::vector<uint32_t> object;             ///< the object id of each pixel's sample 0
    std::vector<Vec3> emission, emission_sq;  ///< directly seen emission
    std::vector<Vec3> residual_sq;            ///< sums of (radiance - emission)^2
    /// Camera rays traced for the directly seen emission alone (add_seen_emission), beside
    /// the paths' own: the sums of what they saw and their count.
    std::vector<Vec3> seen_emission, seen_emission_sq;
    std::vector<uint32_t> seen_count;

    explicit FeatureFilm(size_t pixels = 0);
    /// Adds sample features f of a sample of radiance c (finite, as the film adds it).
    void add(size_t i, const SampleFeatures& f, const Color& c, bool first_sample);
    /// Adds what one emission-only camera ray of pixel i saw emitted (a non-finite value as 0).
    void add_seen_emission(size_t i, const Color& e);
};

struct Film {
    int width = 0;
    int height = 0;
    std::vector<DVec3> sum;       ///< per pixel, row 0 at the top
    std::vector<DVec3> sum_sq;    ///< per pixel and channel: sum of squared samples
    std::vector<uint32_t> count;  ///< samples per pixel (non-finite ones included, as 0)
    /// Optional (empty unless asked for): the sum of each pixel's even-numbered samples (0, 2,
    /// 4, ...), so that the film is two half-buffers of the same pixels: A (even) and B = sum -
    /// A (odd), two estimates whose difference measures the error of each.
    std::vector<DVec3> sum_even;
    std::optional<FeatureFilm> features;  ///< optional: the feature buffers

    Film() = default;
    Film(int w, int h);
    /// Turns the half-buffers and the feature buffers on (before the first sample).
    void keep_halves();
    void keep_features();

    size_t pixel_count() const { return sum.size(); }
    /// Adds one sample to pixel i; a sample with a NaN or infinite channel adds 0 instead and
    /// returns false (the caller counts it).
    bool add(size_t i, const Color& c) {
        const bool even = (count[i] & 1u) == 0;
        count[i] += 1;
        if (!is_finite(c)) return false;
        DVec3 d(c);
        sum[i] += d;
        sum_sq[i] += d * d;
        if (even && !sum_even.empty()) sum_even[i] += d;
        return true;
    }
    /// The mean of each pixel (0 where no sample yet).
    image::Image image() const;
    /// Per pixel and channel: the sample variance divided by the count, the squared standard
    /// error of the pixel mean for independent samples (an over-estimate for stratified ones).
    image::Image variance_of_mean() const;
    /// The mean of half-buffer A (even samples) and B (odd samples); needs keep_halves().
    image::Image half_image(bool odd) const;
    /// The feature means: albedo, normal (not renormalised: shorter where a pixel straddles
    /// an edge), position and depth (of the samples that hit; depth 1e10 where none did, as
    /// Cycles' Z pass), and their variances of the mean; needs keep_features().
    image::Image feature_albedo() const;
    image::Image feature_normal() const;
    image::Image feature_position() const;
    /// Depth in every channel.
    image::Image feature_depth() const;
    image::Image feature_albedo_variance() const;
    image::Image feature_normal_variance() const;
    image::Image feature_depth_variance() const;
    /// The directly seen emission's mean and its variance of the mean, over the paths' camera
    /// rays and the emission-only ones (FeatureFilm::seen_emission) together.
    image::Image feature_emission() const;
    image::Image feature_emission_variance() const;
    /// The directly seen emission's mean over the paths' camera rays alone: what the mean of
    /// the paths' radiance holds of it.
    image::Image path_emission() const;
    /// The variance of the mean of radiance less directly seen emission.
    image::Image residual_variance() const;
};

}  // namespace illum::trace
