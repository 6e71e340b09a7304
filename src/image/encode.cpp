#include "image/encode.h"

#include "core/srgb.h"

#include <cmath>

namespace illum::image {

float srgb_from_linear(float linear) {
    // IEC 61966-2-1: a linear toe below 0.0031308, a 1/2.4 power above.
    if (!(linear > 0.0f)) return 0.0f;  // also maps NaN to 0
    if (linear >= 1.0f) return 1.0f;
    if (linear <= 0.0031308f) return 12.92f * linear;
    return 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

float linear_from_srgb(float encoded) {
    if (!(encoded > 0.0f)) return 0.0f;
    if (encoded >= 1.0f) return 1.0f;
    return srgb_to_linear(encoded);  // the one definition, in core
}

uint8_t unorm8_from_float(float value) {
    if (!(value > 0.0f)) return 0;  // negative and NaN both give 0
    if (value >= 1.0f) return 255;
    // Round to nearest: floor(v * 255 + 0.5), in double so that the float product adds no
    // error of its own near the k + 0.5 boundaries.
    return static_cast<uint8_t>(std::floor(static_cast<double>(value) * 255.0 + 0.5));
}

}  // namespace illum::image
