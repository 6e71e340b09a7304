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

struct Film {
    int width = 0;
    int height = 0;
    std::vector<DVec3> sum;       ///< per pixel, row 0 at the top
    std::vector<DVec3> sum_sq;    ///< per pixel and channel: sum of squared samples
    std::vector<uint32_t> count;  ///< samples per pixel (non-finite ones included, as 0)

    Film() = default;
    Film(int w, int h);

    size_t pixel_count() const { return sum.size(); }
    /// Adds one sample to pixel i; a sample with a NaN or infinite channel adds 0 instead and
    /// returns false (the caller counts it).
    bool add(size_t i, const Color& c) {
        count[i] += 1;
        if (!is_finite(c)) return false;
        DVec3 d(c);
        sum[i] += d;
        sum_sq[i] += d * d;
        return true;
    }
    /// The mean of each pixel (0 where no sample yet).
    image::Image image() const;
    /// Per pixel and channel: the sample variance divided by the count, the squared standard
    /// error of the pixel mean for independent samples (an over-estimate for stratified ones).
    image::Image variance_of_mean() const;
};

}  // namespace illum::trace
