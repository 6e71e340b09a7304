// Textures: linear-RGB texel data with its complete mip chain, and sampling by OpenGL 2.1's
// rules (section 3.8.8: level of detail, magnification, NEAREST / LINEAR within a level, the
// four mipmap filters) so that a textured render can be checked against OpenGL.
#pragma once

#include "core/color.h"
#include "core/enum_names.h"
#include "core/math.h"
#include "core/srgb.h"  // srgb_to_linear: the decode that sRGB textures go through

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace illum::scene {

/// What happens outside [0, 1] (GL_TEXTURE_WRAP_S / _T), applied to integer texel indices.
enum class TextureWrap {
    Repeat,          ///< GL_REPEAT: i mod size
    ClampToEdge,     ///< GL_CLAMP_TO_EDGE: clamp(i, 0, size - 1)
    MirroredRepeat,  ///< GL_MIRRORED_REPEAT: every other copy mirrored (0 1 2 | 2 1 0 | 0 1 2)
};

/// The scene-file spelling.
inline constexpr EnumName<TextureWrap> texture_wrap_names[] = {
    {"repeat", TextureWrap::Repeat},
    {"clamp", TextureWrap::ClampToEdge},
    {"mirrored_repeat", TextureWrap::MirroredRepeat},
};
constexpr EnumTable<TextureWrap> names_of(TextureWrap) { return texture_wrap_names; }
inline std::string to_string(TextureWrap value) { return std::string(enum_name(value)); }

/// GL_TEXTURE_MIN_FILTER / GL_TEXTURE_MAG_FILTER values.
enum class TextureFilter {
    Nearest,               ///< GL_NEAREST: the texel containing the point, level 0
    Linear,                ///< GL_LINEAR: bilinear between the 4 nearest texels, level 0
    NearestMipmapNearest,  ///< nearest texel of the nearest level
    LinearMipmapNearest,   ///< bilinear in the nearest level
    NearestMipmapLinear,   ///< nearest texel in the two nearest levels, blended
    LinearMipmapLinear,    ///< trilinear: bilinear in the two nearest levels, blended
};

inline constexpr EnumName<TextureFilter> texture_filter_names[] = {
    {"nearest", TextureFilter::Nearest},
    {"linear", TextureFilter::Linear},
    {"nearest_mipmap_nearest", TextureFilter::NearestMipmapNearest},
    {"linear_mipmap_nearest", TextureFilter::LinearMipmapNearest},
    {"nearest_mipmap_linear", TextureFilter::NearestMipmapLinear},
    {"linear_mipmap_linear", TextureFilter::LinearMipmapLinear},
};
constexpr EnumTable<TextureFilter> names_of(TextureFilter) { return texture_filter_names; }
inline std::string to_string(TextureFilter value) { return std::string(enum_name(value)); }

/// True for the four *_mipmap_* filters (they read levels other than 0).
constexpr bool uses_mipmaps(TextureFilter filter) {
    return filter != TextureFilter::Nearest && filter != TextureFilter::Linear;
}

/// How a texture file's 8- and 16-bit values are to be read: sRGB-encoded (colour images) or
/// already linear (normal maps, roughness, masks).
enum class ColorSpace { Srgb, Linear };

inline constexpr EnumName<ColorSpace> color_space_names[] = {
    {"srgb", ColorSpace::Srgb},
    {"linear", ColorSpace::Linear},
};
constexpr EnumTable<ColorSpace> names_of(ColorSpace) { return color_space_names; }
inline std::string to_string(ColorSpace value) { return std::string(enum_name(value)); }

/// OpenGL's sampler state, with OpenGL's defaults except min_filter: GL's default is
/// NEAREST_MIPMAP_LINEAR; illum defaults to trilinear, which is what renderers ask for.
struct TextureSampler {
    TextureWrap wrap_s = TextureWrap::Repeat;
    TextureWrap wrap_t = TextureWrap::Repeat;
    TextureFilter min_filter = TextureFilter::LinearMipmapLinear;
    /// Only Nearest or Linear are meaningful (as in OpenGL); callers should reject the others.
    /// If one is given anyway, sampling uses its within-level part: Nearest* -> Nearest,
    /// Linear* -> Linear.
    TextureFilter mag_filter = TextureFilter::Linear;
};

/// One mip level: linear RGB texels, row by row. Row 0 is t = 0, the BOTTOM row of the image
/// (glTexImage2D's convention: (s, t) = (0, 0) is the bottom-left corner).
struct TextureLevel {
    int width = 0;
    int height = 0;
    std::vector<Color> texels;  ///< width * height, texel (i, j) at j * width + i

    const Color& at(int i, int j) const {
        return texels[static_cast<size_t>(j) * static_cast<size_t>(width) + static_cast<size_t>(i)];
    }
};

struct Texture {
    std::string name;  ///< the file or embedded name, for messages and memory reports
    /// levels[0] is the image; each next level is max(1, floor(previous / 2)) per dimension,
    /// down to 1x1 (OpenGL's complete mip chain). Never empty for a texture from from_texels.
    std::vector<TextureLevel> levels;

    /// A texture of width x height linear texels (row 0 = bottom row) with its complete mip
    /// chain: each level is the area-weighted box filter of the previous one (the exact 2x2
    /// mean for even sizes; for an odd size each destination texel averages its exact
    /// footprint, 2.5 source texels wide for 5 -> 2, with fractional weights), so every level
    /// keeps the mean colour. Throws std::invalid_argument unless width, height >= 1 and
    /// texels.size() == width * height.
    static Texture from_texels(std::string name, int width, int height, std::vector<Color> texels);

    int width() const { return levels.empty() ? 0 : levels[0].width; }
    int height() const { return levels.empty() ? 0 : levels[0].height; }
    /// q: the index of the last (1x1) level.
    int max_level() const { return static_cast<int>(levels.size()) - 1; }

    /// OpenGL 2.1's level of detail lambda = log2(rho) (section 3.8.8, no bias, no LOD clamp),
    /// with u = s * width, v = t * height and rho = max(|(du/dx, dv/dx)|, |(du/dy, dv/dy)|):
    /// the larger of the two screen axes' texel footprints. duv_dx and duv_dy are in (s, t)
    /// units per pixel. rho = 0 (a constant uv) gives -infinity: magnification.
    float lod(Vec2 duv_dx, Vec2 duv_dy) const;

    /// The filtered colour at (s, t) = uv for level of detail `lambda`, by OpenGL 2.1's rules:
    /// - lambda <= c is magnification: mag_filter on level 0. c = 0.5 when mag_filter is
    ///   Linear and min_filter is NearestMipmapNearest or NearestMipmapLinear, else 0.
    /// - otherwise min_filter: Nearest / Linear read level 0; *MipmapNearest read level
    ///   d = ceil(lambda + 1/2) - 1 clamped to [0, q]; *MipmapLinear blend levels
    ///   floor(lambda) and floor(lambda) + 1 (each clamped to q) by frac(lambda).
    /// Robust to any input, with no undefined behaviour: a NaN coordinate counts as 0 (so a
    /// NaN uv reads texel 0 of the level, wrapped like any index), a coordinate beyond
    /// +-2^24 (where floats have no fractional bits left) is clamped there, a NaN lambda
    /// counts as 0 and an infinite one selects level 0 or q.
    Color sample(const TextureSampler& sampler, Vec2 uv, float lambda) const;

    /// sample(sampler, uv, lod(duv_dx, duv_dy)): derivatives in (s, t) units per pixel.
    Color sample(const TextureSampler& sampler, Vec2 uv, Vec2 duv_dx, Vec2 duv_dy) const {
        return sample(sampler, uv, lod(duv_dx, duv_dy));
    }

    /// Bytes held by this texture (texels of every level, plus bookkeeping), for memory reports.
    size_t memory_bytes() const;
};

}  // namespace illum::scene
