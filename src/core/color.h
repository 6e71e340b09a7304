// Linear RGB colour. Colours stay linear floats until an image is written (ARCHITECTURE.md).
#pragma once

#include "core/math.h"

namespace illum {

using Color = glm::vec3;

/// Each channel clamped to [0, 1], as OpenGL clamps lit colours.
inline Color clamp01(const Color& c) { return glm::clamp(c, Color(0.0f), Color(1.0f)); }

}  // namespace illum
