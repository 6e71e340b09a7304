// A material with OpenGL's fields and defaults (glMaterial; the lecture's ka, kd, ks, s).
#pragma once

#include "core/color.h"
#include "core/math.h"
#include "core/source_loc.h"
#include "scene/texture.h"

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

namespace illum::scene {

/// A texture matrix with its rotation's cosine and sine worked out once (TextureMap::matrix),
/// for renderers that apply it per pixel or per hit.
struct TextureMatrix {
    Vec2 scale{1.0f};
    Vec2 offset{0.0f};
    float cos_rotation = 1.0f, sin_rotation = 0.0f;

    /// A derivative of the coordinates, transformed (no offset).
    Vec2 apply_derivative(Vec2 d) const {
        d *= scale;
        return {cos_rotation * d.x - sin_rotation * d.y, sin_rotation * d.x + cos_rotation * d.y};
    }
    Vec2 apply(Vec2 uv) const { return apply_derivative(uv) + offset; }
};

/// A material's texture: where its image comes from, how it is sampled, and (once the loader
/// has decoded it) which of Scene::textures it is.
struct TextureMap {
    /// The image file, resolved against the scene's or model's folder; "*N" for texture N
    /// embedded in a model file. Empty: no texture.
    std::string file;
    TextureSampler sampler;
    ColorSpace color_space = ColorSpace::Srgb;  ///< how the file's values are decoded
    /// The texture matrix: coordinates are scaled, rotated counter-clockwise by `rotation`
    /// degrees about (0, 0), then offset (glTF's KHR_texture_transform is one).
    Vec2 scale{1.0f};
    Vec2 offset{0.0f};
    float rotation = 0.0f;
    int32_t index = -1;     ///< into Scene::textures; -1 = none (no file, or it failed to load)
    bool embedded = false;  ///< `file` names an image inside the model file, not a file

    bool has_file() const { return !file.empty(); }
    TextureMatrix matrix() const {
        return {scale, offset, std::cos(radians(rotation)), std::sin(radians(rotation))};
    }
    bool loaded() const { return index >= 0; }
};

/// The colours of one side of a surface in OpenGL's equation (glMaterial's GL_FRONT or GL_BACK).
struct FaceColors {
    Color ambient{0.2f};
    Color diffuse{0.8f};
    Color specular{0.0f};
    Color emission{0.0f};
    float shininess = 0.0f;

    bool operator==(const FaceColors&) const = default;
};

/// glTF 2.0's metallic-roughness parameters (shading/pbr.h has the BRDF), with glTF's
/// defaults.
struct PbrMaterial {
    Color base_color{1.0f};  ///< linear; the material's texture modulates it
    float metallic = 1.0f;   ///< [0, 1]
    float roughness = 1.0f;  ///< [0, 1]; alpha = roughness^2

    bool operator==(const PbrMaterial&) const = default;
};

struct Material {
    std::string name = "default";
    Color ambient{0.2f};     ///< ka
    Color diffuse{0.8f};     ///< kd
    Color specular{0.0f};    ///< ks
    Color emission{0.0f};    ///< emitted colour, added unlit
    float shininess = 0.0f;  ///< s, [0, 128] in OpenGL; illum accepts any value >= 0
    // For the ray tracers; the OpenGL equation does not read these. Mapped from
    // MTL and glTF as docs/import.md says.
    Color reflectivity{0.0f};  ///< mirror reflection colour (MTL illum 3-9: Ks)
    Color transmission{0.0f};  ///< colour transmitted through the surface (MTL illum 4, 6, 7, 9)
    float ior = 1.0f;          ///< index of refraction (MTL Ni)
    float opacity = 1.0f;      ///< 1 = opaque, 0 = invisible (MTL d or 1 - Tr; glTF alpha)
    /// The texture that modulates emission, ambient and diffuse (GL_MODULATE): MTL map_Kd,
    /// glTF baseColorTexture, or the scene file's `texture`.
    TextureMap texture;
    int illum_model = -1;  ///< MTL illum as given (0..10); -1 = not given or not an MTL material
    /// OpenGL's back material (glMaterial GL_BACK; [material.NAME.back]): the colours a back
    /// face is lit with where render.two_sided is on. None: the back is lit as the front.
    std::optional<FaceColors> back;
    /// glTF's metallic-roughness model ([material.NAME.pbr]; glTF imports): where set, every
    /// renderer lights the surface with shading/pbr.h's BRDF instead of render.model's lobes;
    /// `diffuse`, `specular` and `shininess` are then not read, `ambient` (the loaders set it to
    /// the base colour unless given) and `emission` are.
    std::optional<PbrMaterial> pbr;
    SourceLoc loc;

    FaceColors front() const { return {ambient, diffuse, specular, emission, shininess}; }
    /// The material as its back faces are lit with two-sided lighting: `back`'s colours in
    /// place of the front ones (everything else, the texture included, as the front).
    Material back_face() const;
    std::string to_string() const;
};

}  // namespace illum::scene
