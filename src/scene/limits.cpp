#include "scene/limits.h"

#include <fmt/format.h>

namespace illum::scene {

std::string check_image_size(int64_t width, int64_t height, int64_t aa) {
    for (auto [name, v] : {std::pair{"width", width}, std::pair{"height", height}}) {
        if (v < 1 || v > max_image_side) {
            return fmt::format("{} {} is out of range; allowed [1, {}]", name, v, max_image_side);
        }
    }
    int64_t pixels = width * height;
    if (pixels > max_image_pixels) {
        return fmt::format("{} x {} = {} pixels is too large; at most {} (2^28) pixels are allowed",
                           width, height, pixels, max_image_pixels);
    }
    if (pixels * aa * aa > max_image_samples) {
        return fmt::format(
            "{} x {} pixels with {} x {} anti-aliasing samples is {} samples; at "
            "most {} (2^30) are allowed",
            width, height, aa, aa, pixels * aa * aa, max_image_samples);
    }
    return {};
}

}  // namespace illum::scene
