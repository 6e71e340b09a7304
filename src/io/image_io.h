// Image files: PNG (8-bit, via stb_image_write) and PFM (32-bit float), chosen by extension.
// Writes are atomic: the bytes go to a temporary file in the same folder, which is fsynced and
// renamed over the target, so a failure or a kill never leaves a half-written or clobbered
// file (io/file_write.h).
#pragma once

#include "core/color.h"
#include "image/image.h"

#include <filesystem>
#include <string>
#include <vector>

namespace illum::io {

/// Writes `img` to `path`: ".png" -> 8-bit RGB, each channel clamped and then encoded as
/// `encoding` says (raw: OpenGL's round-to-nearest; srgb: the sRGB transfer function first);
/// ".pfm" -> linear float RGB, unclamped (encoding ignored); ".exr" -> OpenEXR, 32-bit float RGB,
/// linear and unclamped (io/exr.h; encoding ignored). Throws IoError naming the path
/// and the reason (unknown extension, cannot create, disk full, ...).
void write_image(const image::Image& img, const std::filesystem::path& path, Encoding encoding);

/// Reads a PNG, PFM or EXR file (EXR: linear float, io/exr.h). PNG values are returned as
/// stored / 255, with no decoding (for tests that compare stored values). Throws IoError.
image::Image read_image(const std::filesystem::path& path);

/// The lower-case extension that chooses the image format: `path`'s (".png", ".exr", ...), or
/// ".png" for a path written straight without one (-o /dev/stdout, -o /dev/null).
std::string image_extension(const std::filesystem::path& path);

}  // namespace illum::io
