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

FeatureFilm::FeatureFilm(size_t pixels)
    : albedo(pixels, Vec3(0.0f)),
      albedo_sq(pixels, Vec3(0.0f)),
      normal(pixels, Vec3(0.0f)),
      normal_sq(pixels, Vec3(0.0f)),
      position(pixels, Vec3(0.0f)),
      depth(pixels, 0.0f),
      depth_sq(pixels, 0.0f),
      hits(pixels, 0),
      object(pixels, 0),
      emission(pixels, Vec3(0.0f)),
      emission_sq(pixels, Vec3(0.0f)),
      residual_sq(pixels, Vec3(0.0f)),
      seen_emission(pixels, Vec3(0.0f)),
      seen_emission_sq(pixels, Vec3(0.0f)),
      seen_count(pixels, 0) {}

void FeatureFilm::add(size_t i, const SampleFeatures& f, const Color& c, bool first_sample) {
    // Features are finite by construction (unit normals, bounded albedo); a NaN albedo from a
    // NaN material would poison the sums, so it counts as black.
    Color a = is_finite(f.albedo) ? f.albedo : Color(0.0f);
    albedo[i] += a;
    albedo_sq[i] += a * a;
    normal[i] += f.normal;
    normal_sq[i] += f.normal * f.normal;
    if (f.depth >= 0.0f && std::isfinite(f.depth)) {
        position[i] += f.position;
        depth[i] += f.depth;
        depth_sq[i] += f.depth * f.depth;
        hits[i] += 1;
    }
    if (first_sample) object[i] = f.object;
    // A non-finite sample counts as 0 in the film: its emission does too.
    Color e = is_finite(c) && is_finite(f.emission) ? f.emission : Color(0.0f);
    Color r = is_finite(c) ? c - e : Color(0.0f);
    emission[i] += e;
    emission_sq[i] += e * e;
    residual_sq[i] += r * r;
}

void FeatureFilm::add_seen_emission(size_t i, const Color& e) {
    const Color v = is_finite(e) ? e : Color(0.0f);
    seen_emission[i] += v;
    seen_emission_sq[i] += v * v;
    seen_count[i] += 1;
}

void Film::keep_halves() {
    if (sum_even.empty()) sum_even.assign(pixel_count(), DVec3(0.0));
}

void Film::keep_features() {
    if (!features) features.emplace(pixel_count());
}

namespace {

/// The variance of the mean of n samples with sum s and sum of squares q (0 for n < 2).
template <class T>
T variance_of_mean_of(T s, T q, double n) {
    if (n < 2.0) return T(0);
    T mean = s / static_cast<float>(n);
    T var = (q - static_cast<float>(n) * mean * mean) / static_cast<float>(n - 1.0);
    return glm::max(var, T(0)) / static_cast<float>(n);
}

}  // namespace

image::Image Film::half_image(bool odd) const {
    image::Image img(width, height);
    if (sum_even.empty()) return img;
    for (size_t i = 0; i < sum.size(); ++i) {
        uint32_t n_even = (count[i] + 1) / 2, n_odd = count[i] / 2;
        uint32_t n = odd ? n_odd : n_even;
        if (n == 0) continue;
        DVec3 s = odd ? sum[i] - sum_even[i] : sum_even[i];
        img.pixels[i] = Color(s / static_cast<double>(n));
    }
    return img;
}

image::Image Film::feature_albedo() const {
    image::Image img(width, height);
    if (!features) return img;
    for (size_t i = 0; i < sum.size(); ++i)
        if (count[i] > 0) img.pixels[i] = features->albedo[i] / static_cast<float>(count[i]);
    return img;
}

image::Image Film::feature_normal() const {
    image::Image img(width, height);
    if (!features) return img;
    for (size_t i = 0; i < sum.size(); ++i)
        if (count[i] > 0) img.pixels[i] = features->normal[i] / static_cast<float>(count[i]);
    return img;
}

image::Image Film::feature_position() const {
    image::Image img(width, height);
    if (!features) return img;
    for (size_t i = 0; i < sum.size(); ++i)
        if (features->hits[i] > 0)
            img.pixels[i] = features->position[i] / static_cast<float>(features->hits[i]);
    return img;
}

/// Cycles' Z pass writes 1e10 where nothing is hit.
constexpr float no_hit_depth = 1e10f;

image::Image Film::feature_depth() const {
    image::Image img(width, height);
    if (!features) return img;
    for (size_t i = 0; i < sum.size(); ++i) {
        float d = features->hits[i] > 0 ? features->depth[i] / static_cast<float>(features->hits[i])
                                        : no_hit_depth;
        img.pixels[i] = Color(d);
    }
    return img;
}

image::Image Film::feature_albedo_variance() const {
    image::Image img(width, height);
    if (!features) return img;
    for (size_t i = 0; i < sum.size(); ++i)
        img.pixels[i] = variance_of_mean_of(features->albedo[i], features->albedo_sq[i], count[i]);
    return img;
}

image::Image Film::feature_normal_variance() const {
    image::Image img(width, height);
    if (!features) return img;
    for (size_t i = 0; i < sum.size(); ++i)
        img.pixels[i] = variance_of_mean_of(features->normal[i], features->normal_sq[i], count[i]);
    return img;
}

image::Image Film::feature_depth_variance() const {
    image::Image img(width, height);
    if (!features) return img;
    for (size_t i = 0; i < sum.size(); ++i) {
        float v = variance_of_mean_of(features->depth[i], features->depth_sq[i], features->hits[i]);
        img.pixels[i] = Color(v);
    }
    return img;
}

image::Image Film::feature_emission() const {
    image::Image img(width, height);
    if (!features) return img;
    const FeatureFilm& f = *features;
    for (size_t i = 0; i < sum.size(); ++i)
        if (uint32_t n = count[i] + f.seen_count[i]; n > 0)
            img.pixels[i] = (f.emission[i] + f.seen_emission[i]) / static_cast<float>(n);
    return img;
}

image::Image Film::feature_emission_variance() const {
    image::Image img(width, height);
    if (!features) return img;
    const FeatureFilm& f = *features;
    for (size_t i = 0; i < sum.size(); ++i)
        img.pixels[i] = variance_of_mean_of(f.emission[i] + f.seen_emission[i],
                                            f.emission_sq[i] + f.seen_emission_sq[i],
                                            count[i] + f.seen_count[i]);
    return img;
}

image::Image Film::path_emission() const {
    image::Image img(width, height);
    if (!features) return img;
    for (size_t i = 0; i < sum.size(); ++i)
        if (count[i] > 0) img.pixels[i] = features->emission[i] / static_cast<float>(count[i]);
    return img;
}

image::Image Film::residual_variance() const {
    image::Image img(width, height);
    if (!features) return img;
    for (size_t i = 0; i < sum.size(); ++i) {
        Vec3 residual = Vec3(sum[i]) - features->emission[i];
        img.pixels[i] = variance_of_mean_of(residual, features->residual_sq[i], count[i]);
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
