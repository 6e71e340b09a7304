// Texture images: decoded with stb_image into linear-RGB scene::Texture values (with their mip
// chains), from files, from bytes embedded in a model file, or from raw RGBA8 texels.
//
// Formats: PNG (8- and 16-bit), JPEG, TGA, BMP, GIF (first frame), PSD (composited image),
// PNM (PPM/PGM) and Radiance HDR. Grey and grey + alpha images are expanded to RGB; alpha is
// dropped (illum's materials have one opacity value, not a per-texel one). Rows are flipped so
// that level 0 row 0 is the image's bottom row (t = 0, as glTexImage2D). The decode:
// - 8-bit values: the sRGB transfer function when `cs` is Srgb, else value / 255;
// - 16-bit values (PNG, PNM, PSD): value / 65535, then sRGB-decoded when `cs` is Srgb;
// - Radiance HDR: already linear floats, `cs` is ignored.
// Every error is an IoError naming the file (or the embedded name) and the reason.
#pragma once

#include "scene/texture.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <utility>

namespace illum::io {

/// Both dimensions of a texture image must lie in [1, max_texture_size] (OpenGL 4.6
/// implementations commonly allow 16384; larger images would need gigabytes as float texels).
inline constexpr int max_texture_size = 16384;

/// Reads and decodes the image file at `path`; the texture's name is the path.
/// Throws IoError "cannot read 'PATH': REASON" (missing file, unreadable, not an image of a
/// supported format, corrupt, or a size outside [1, 16384] in either dimension).
scene::Texture load_texture(const std::filesystem::path& path, scene::ColorSpace cs);

/// The image's width and height from its file's header, without decoding it (for the memory
/// estimate made before a scene is loaded); nullopt when the file cannot be read or is not an
/// image stb_image knows (load_texture then says why).
std::optional<std::pair<int, int>> texture_file_size(const std::filesystem::path& path);

/// The same from an encoded image held in memory (a texture embedded in a glTF / GLB file);
/// the texture is called `name`. Throws IoError "cannot decode texture 'NAME': REASON".
scene::Texture decode_texture(std::span<const uint8_t> encoded, const std::string& name,
                              scene::ColorSpace cs);

/// A texture from uncompressed 8-bit RGBA texels, top row first (assimp's uncompressed
/// embedded textures, once the caller has reordered them from BGRA); alpha is dropped.
/// Throws IoError naming `name` unless width and height lie in [1, 16384] and
/// rgba.size() == 4 * width * height.
scene::Texture texture_from_rgba8(std::string name, int width, int height,
                                  std::span<const uint8_t> rgba, scene::ColorSpace cs);

}  // namespace illum::io
