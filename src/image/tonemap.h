// Tone mapping: from linear HDR radiance to linear display values in [0, 1], applied before the
// sRGB transfer function when an 8-bit image is written. Linear outputs (EXR, PFM) are never
// tone mapped.
#pragma once

#include "core/color.h"
#include "core/enum_names.h"
#include "image/image.h"

#include <optional>
#include <string>
#include <string_view>

namespace illum::image {

using illum::ToneMap;  // core/color.h: a scene setting ([render] tonemap) as well

/// The operator on one linear value c (after exposure).
float tone_map_value(ToneMap tone_map, float c);

/// Each pixel scaled by 2^exposure (stops), then mapped. NaN becomes 0.
Image tone_mapped(const Image& img, ToneMap tone_map, float exposure_stops);

}  // namespace illum::image
