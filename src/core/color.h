// Linear RGB colour. Colours stay linear floats until an image is written (ARCHITECTURE.md).
#pragma once

#include "core/enum_names.h"
#include "core/math.h"

#include <string>

namespace illum {

using Color = glm::vec3;

/// Each channel clamped to [0, 1], as OpenGL clamps lit colours.
inline Color clamp01(const Color& c) { return glm::clamp(c, Color(0.0f), Color(1.0f)); }

/// How 8-bit output stores a colour: `raw` writes the clamped value as OpenGL writes it to a
/// non-sRGB framebuffer (round to nearest); `srgb` applies the sRGB transfer function first.
enum class Encoding { Raw, Srgb };
inline constexpr EnumName<Encoding> encoding_names[] = {
    {"raw", Encoding::Raw},
    {"srgb", Encoding::Srgb},
};
constexpr EnumTable<Encoding> names_of(Encoding) { return encoding_names; }
inline std::string to_string(Encoding value) { return std::string(enum_name(value)); }

/// How linear HDR values become display values in [0, 1] for an 8-bit image (the path
/// tracer's PNG output; the operators are in image/tonemap.h).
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

}  // namespace illum
