#include "trace/film.h"

#include "core/warp.h"

#include <algorithm>
#include <cmath>

namespace illum::trace {

namespace {

/// Inverse CDF of the triangle density 1 - |x| on [-1, 1].
float sample_tent(float u) {
    return u < 0.5f ? std::sqrt(2.0f * u) - 1.0f : 1.0f - std::sqrt(2.0f - 2.0f * u);
}

constexpr float gaussian_sigma = 0.5f;
constexpr float gaussian_radius = 1.5f;

}  // namespace

Vec2 sample_pixel_filter(PixelFilter filter, Vec2 u) {
    switch (filter) {
        case PixelFilter::Box: return u - Vec2(0.5f);
        case PixelFilter::Tent: return {sample_tent(u.x), sample_tent(u.y)};
        case PixelFilter::Gaussian: {
            // Radial CDF of exp(-r^2 / 2 sigma^2) r dr truncated at R, inverted exactly.
            float tail = 1.0f - std::exp(-gaussian_radius * gaussian_radius /
                                         (2.0f * gaussian_sigma * gaussian_sigma));
            float r = gaussian_sigma * std::sqrt(-2.0f * std::log1p(-u.x * tail));
            float phi = two_pi * u.y;
            return {r * std::cos(phi), r * std::sin(phi)};
        }
    }
    return u - Vec2(0.5f);
}

Film::Film(int w, int h)
    : width(w),
      height(h),
      sum(static_cast<size_t>(w) * static_cast<size_t>(h), DVec3(0.0)),
      sum_sq(sum.size(), DVec3(0.0)),
      count(sum.size(), 0) {}

image::Image Film::image() const {
    image::Image img(width, height);
    for (size_t i = 0; i < sum.size(); ++i) {
        if (count[i] > 0) img.pixels[i] = Color(sum[i] / static_cast<double>(count[i]));
    }
    return img;
}

image::Image Film::variance_of_mean() const {
    image::Image img(width, height);
    for (size_t i = 0; i < sum.size(); ++i) {
        double n = count[i];
        if (n < 2) continue;
        DVec3 mean = sum[i] / n;
        DVec3 var = glm::max((sum_sq[i] - n * mean * mean) / (n - 1.0), DVec3(0.0));
        img.pixels[i] = Color(var / n);
    }
    return img;
}

}  // namespace illum::trace
