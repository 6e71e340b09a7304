#include "image/tonemap.h"

#include <algorithm>
#include <cmath>

namespace illum::image {

float tone_map_value(ToneMap tone_map, float c) {
    if (std::isnan(c)) return 0.0f;
    c = std::max(c, 0.0f);
    switch (tone_map) {
        case ToneMap::None: return c;
        case ToneMap::Reinhard: return std::isinf(c) ? 1.0f : c / (1.0f + c);
        case ToneMap::Aces: {
            if (std::isinf(c)) return 1.0f;
            // Narkowicz 2015: (x (a x + b)) / (x (c x + d) + e).
            constexpr float a = 2.51f, b = 0.03f, cc = 2.43f, d = 0.59f, e = 0.14f;
            return std::clamp((c * (a * c + b)) / (c * (cc * c + d) + e), 0.0f, 1.0f);
        }
    }
    return c;
}

Image tone_mapped(const Image& img, ToneMap tone_map, float exposure_stops) {
    Image out(img.width, img.height);
    float scale = std::exp2(exposure_stops);
    for (size_t i = 0; i < img.pixels.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            out.pixels[i][c] = tone_map_value(tone_map, img.pixels[i][c] * scale);
        }
    }
    return out;
}

}  // namespace illum::image
