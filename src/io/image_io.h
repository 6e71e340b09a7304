// Image files: PNG (8-bit, via stb_image_write) and PFM (32-bit float), chosen by extension.
// Writes are atomic: the bytes go to a temporary file in the same folder, which is then
// renamed over the target, so a failure or a kill never leaves a half-written or clobbered file.
#pragma once

#include <filesystem>
#include <vector>

#include "image/image.h"
#include "scene/scene.h"

namespace illum::io {

/// Writes `img` to `path`: ".png" -> 8-bit RGB, each channel clamped and then encoded as
/// `encoding` says (raw: OpenGL's round-to-nearest; srgb: the sRGB transfer function first);
/// ".pfm" -> linear float RGB, unclamped (encoding ignored); ".exr" -> OpenEXR, 32-bit float RGB,
/// linear and unclamped (io/exr.h; encoding ignored). Throws IoError naming the path
/// and the reason (unknown extension, cannot create, disk full, ...).
void write_image(const image::Image& img, const std::filesystem::path& path,
                 scene::Encoding encoding);

/// Reads a PNG, PFM or EXR file (EXR: linear float, io/exr.h). PNG values are returned as
/// stored / 255, with no decoding (for tests that compare stored values). Throws IoError.
image::Image read_image(const std::filesystem::path& path);

/// Writes `bytes` to a fresh temporary file beside `path` and renames it over `path` (what
/// write_image does after encoding). Throws IoError naming the path and the reason.
void write_file_atomically(const std::filesystem::path& path,
                           const std::vector<unsigned char>& bytes);

}  // namespace illum::io
