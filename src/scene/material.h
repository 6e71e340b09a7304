// A material with OpenGL's fields and defaults (glMaterial; the lecture's ka, kd, ks, s).
#pragma once

#include <string>

#include "core/color.h"
#include "core/source_loc.h"

namespace illum::scene {

struct Material {
    std::string name = "default";
    Color ambient{0.2f};   ///< ka
    Color diffuse{0.8f};   ///< kd
    Color specular{0.0f};  ///< ks
    Color emission{0.0f};  ///< emitted colour, added unlit
    float shininess = 0.0f;  ///< s, [0, 128] in OpenGL; illum accepts any value >= 0
    // For the ray tracer (issue 4); the OpenGL equation does not read these. Mapped from
    // MTL and glTF as docs/import.md says.
    Color reflectivity{0.0f};  ///< mirror reflection colour (MTL illum 3-9: Ks)
    Color transmission{0.0f};  ///< colour transmitted through the surface (MTL illum 4, 6, 7, 9)
    float ior = 1.0f;          ///< index of refraction (MTL Ni)
    float opacity = 1.0f;      ///< 1 = opaque, 0 = invisible (MTL d or 1 - Tr; glTF alpha)
    /// Diffuse / base-colour texture (MTL map_Kd, glTF baseColorTexture): a path resolved
    /// against the model's folder, or assimp's "*N" for texture N embedded in the file;
    /// empty = none.
    std::string diffuse_texture;
    int illum_model = -1;  ///< MTL illum as given (0..10); -1 = not given or not an MTL material
    SourceLoc loc;

    std::string to_string() const;
};

}  // namespace illum::scene
