// OpenEXR images (OpenEXR 3.1, Debian libopenexr-dev): linear RGB radiance, for HDR output and
// for reading references in tests. Encoded in memory and written atomically like every other
// image (io/image_io.h: a temporary file renamed over the target).
#pragma once

#include "image/image.h"

#include <filesystem>
#include <vector>

namespace illum::io {

enum class ExrPixelType {
    Half,   ///< 16-bit float (OpenEXR's HALF): ~3 decimal digits, range 6e-5 .. 65504
    Float,  ///< 32-bit float
};

/// The bytes of an EXR file holding `img` as R, G, B channels (scan lines, ZIP compression,
/// row 0 at the top, as EXR's default INCREASING_Y line order), linear and unclamped.
std::vector<unsigned char> encode_exr(const image::Image& img, ExrPixelType type);
/// An EXR file's R, G, B channels (any pixel type; a missing channel reads as 0, a file with
/// only Y as grey) over its data window. Throws IoError naming `name` and OpenEXR's reason.
image::Image decode_exr(const std::vector<unsigned char>& bytes, const std::string& name);

/// Writes `img` to `path` atomically. Throws IoError.
void write_exr(const image::Image& img, const std::filesystem::path& path,
               ExrPixelType type = ExrPixelType::Float);
/// Reads an EXR file. Throws IoError.
image::Image read_exr(const std::filesystem::path& path);

}  // namespace illum::io
