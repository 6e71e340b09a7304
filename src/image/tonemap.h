// Tone mapping: from linear HDR radiance to linear display values in [0, 1], applied before the
// sRGB transfer function when an 8-bit image is written. Linear outputs (EXR, PFM) are never
// tone mapped.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "core/color.h"
#include "core/enum_names.h"
#include "image/image.h"

namespace illum::image {

enum class ToneMap {
    None,      ///< exposure only, then clipped to [0, 1] by the writer
    Reinhard,  ///< c / (1 + c) per channel (Reinhard et al. 2002, the simple global operator)
    Aces,      ///< Narkowicz's fit of the ACES filmic curve (2015), per channel, clamped to [0, 1]
};

inline constexpr EnumName<ToneMap> tone_map_names[] = {
    {"none", ToneMap::None},
    {"reinhard", ToneMap::Reinhard},
    {"aces", ToneMap::Aces},
};
constexpr EnumTable<ToneMap> names_of(ToneMap) { return tone_map_names; }
inline std::string to_string(ToneMap value) { return std::string(enum_name(value)); }

/// The operator on one linear value c (after exposure).
float tone_map_value(ToneMap tone_map, float c);

/// Each pixel scaled by 2^exposure (stops), then mapped. NaN becomes 0.
Image tone_mapped(const Image& img, ToneMap tone_map, float exposure_stops);

}  // namespace illum::image
