// The sRGB transfer function's decoding half, in core so that every layer can use it: scene's
// textures and io's texture loader decode with it. (The encoding half, for written images,
// is image::srgb_from_linear in image/encode.h.)
#pragma once

#include <cmath>

namespace illum {

/// sRGB-encoded [0, 1] -> linear [0, 1] (IEC 61966-2-1; OpenGL's EXT_texture_sRGB decode):
/// c / 12.92 up to 0.04045, ((c + 0.055) / 1.055)^2.4 above. No clamping: values outside
/// [0, 1] follow the same two formulas.
inline float srgb_to_linear(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

}  // namespace illum
