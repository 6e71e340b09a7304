#include "image/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace illum::image {

namespace {

void require_same_size(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height) {
        throw std::invalid_argument("image metrics: images differ in size (" +
                                    std::to_string(a.width) + "x" + std::to_string(a.height) +
                                    " vs " + std::to_string(b.width) + "x" +
                                    std::to_string(b.height) + ")");
    }
}

}  // namespace

double rmse(const Image& a, const Image& b) {
    require_same_size(a, b);
    if (a.pixels.empty()) return 0.0;
    double sum = 0.0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            double d = static_cast<double>(a.pixels[i][c]) - static_cast<double>(b.pixels[i][c]);
            sum += d * d;
        }
    }
    return std::sqrt(sum / static_cast<double>(3 * a.pixels.size()));
}

double psnr(const Image& a, const Image& b) {
    double e = rmse(a, b);
    if (e == 0.0) return std::numeric_limits<double>::infinity();
    return -20.0 * std::log10(e);  // 10 log10(1 / mse) for a peak of 1
}

double max_error(const Image& a, const Image& b) {
    require_same_size(a, b);
    double worst = 0.0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            double d =
                std::abs(static_cast<double>(a.pixels[i][c]) - static_cast<double>(b.pixels[i][c]));
            if (std::isnan(d)) return d;  // a NaN difference is the worst there is
            worst = std::max(worst, d);
        }
    }
    return worst;
}

double fraction_within(const Image& a, const Image& b, float tolerance) {
    require_same_size(a, b);
    if (a.pixels.empty()) return 1.0;
    size_t good = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        bool ok = true;
        for (int c = 0; c < 3; ++c) {
            // Written so that a NaN difference fails.
            if (!(std::abs(a.pixels[i][c] - b.pixels[i][c]) <= tolerance)) ok = false;
        }
        if (ok) ++good;
    }
    return static_cast<double>(good) / static_cast<double>(a.pixels.size());
}

Image difference_image(const Image& a, const Image& b, float full_scale) {
    require_same_size(a, b);
    Image diff(a.width, a.height);
    float scale = full_scale > 0.0f ? 1.0f / full_scale : 1.0f;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        diff.pixels[i] = clamp01(glm::abs(a.pixels[i] - b.pixels[i]) * scale);
    }
    return diff;
}

}  // namespace illum::image
