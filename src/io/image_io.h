// Image files: PNG (8-bit, via stb_image_write) and PFM (32-bit float), chosen by extension.
// Writes are atomic: the bytes go to a temporary file in the same folder, which is fsynced and
// renamed over the target, so a failure or a kill never leaves a half-written or clobbered
// file. A symbolic link is written through (its target is replaced, the link stays); a FIFO
// or device (/dev/null, /dev/stdout) is written straight into (file_write.cpp).
#pragma once

#include "image/image.h"
#include "scene/scene.h"

#include <filesystem>
#include <span>
#include <string>
#include <vector>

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

/// Writes `bytes` to a fresh temporary file beside `path` (beside the last link's target when
/// `path` is a symbolic link), fsyncs it, renames it over and fsyncs the folder (what
/// write_image does after encoding); into a FIFO, device or socket, and through /proc or
/// /dev/fd links, writes straight (appending). Throws IoError naming the path and the reason.
void write_file_atomically(const std::filesystem::path& path,
                           const std::vector<unsigned char>& bytes);
/// The same for bytes in several parts (written in order, without copying them together).
void write_file_atomically(const std::filesystem::path& path,
                           std::span<const std::span<const unsigned char>> parts);

/// True when write_file_atomically writes `path` straight, not by replacing a file: an
/// existing FIFO, device or socket (after links), or a path through /proc or /dev/fd.
bool writes_straight(const std::filesystem::path& path);

/// The lower-case extension that chooses the image format: `path`'s (".png", ".exr", ...), or
/// ".png" for a path written straight without one (-o /dev/stdout, -o /dev/null).
std::string image_extension(const std::filesystem::path& path);

}  // namespace illum::io
