// A float RGB image in linear colour. Row 0 is the top row of the written file.
#pragma once

#include "core/color.h"

#include <cstddef>
#include <vector>

namespace illum::image {

struct Image {
    int width = 0;
    int height = 0;
    std::vector<Color> pixels;  ///< row-major, width * height, row 0 at the top

    Image() = default;
    Image(int w, int h, Color fill = Color(0.0f))
        : width(w), height(h), pixels(static_cast<size_t>(w) * static_cast<size_t>(h), fill) {}

    Color& at(int x, int y) { return pixels[static_cast<size_t>(y) * width + x]; }
    const Color& at(int x, int y) const { return pixels[static_cast<size_t>(y) * width + x]; }
};

/// The mean of each factor x factor block: a box filter from supersampled to final resolution.
/// `src` dimensions must be multiples of `factor`.
Image downsample_box(const Image& src, int factor);

}  // namespace illum::image
