#include "image/image.h"

namespace illum::image {

Image downsample_box(const Image& src, int factor) {
    if (factor == 1) return src;
    Image dst(src.width / factor, src.height / factor);
    float inv = 1.0f / static_cast<float>(factor * factor);
    for (int y = 0; y < dst.height; ++y) {
        for (int x = 0; x < dst.width; ++x) {
            Color sum(0.0f);
            for (int j = 0; j < factor; ++j) {
                for (int i = 0; i < factor; ++i) sum += src.at(x * factor + i, y * factor + j);
            }
            dst.at(x, y) = sum * inv;
        }
    }
    return dst;
}

}  // namespace illum::image
