// From linear float colour to stored 8-bit values: OpenGL's unorm conversion and sRGB.
#pragma once

#include "core/color.h"

#include <cstdint>

namespace illum::image {

/// The sRGB transfer function (IEC 61966-2-1), linear [0, 1] -> encoded [0, 1].
float srgb_from_linear(float linear);
/// Its inverse, encoded [0, 1] -> linear [0, 1].
float linear_from_srgb(float encoded);

/// Clamp to [0, 1] and round to the nearest of 256 levels, as OpenGL writes a float colour to
/// an 8-bit unorm framebuffer (OpenGL 2.1, section 2.14.9: round to nearest).
uint8_t unorm8_from_float(float value);

}  // namespace illum::image
