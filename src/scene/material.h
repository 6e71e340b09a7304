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
    SourceLoc loc;

    std::string to_string() const;
};

}  // namespace illum::scene
