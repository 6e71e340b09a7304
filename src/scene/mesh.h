// An indexed triangle mesh: the one geometry type every renderer consumes.
#pragma once

#include "core/math.h"

#include <cstdint>
#include <string>
#include <vector>

namespace illum::scene {

struct Mesh {
    std::vector<Vec3> positions;
    /// One per position (same index): unit length for built-in shapes and computed normals;
    /// normals read from a file are kept exactly as written (renderers renormalise).
    std::vector<Vec3> normals;
    /// Texture coordinates (s, t), one per position or none. OpenGL's convention: (0, 0) is the
    /// bottom-left corner of the texture image, (1, 1) its top-right; outside [0, 1] the
    /// texture's wrap mode applies.
    std::vector<Vec2> uvs;
    /// Three indices per triangle, in the file's order: the order decides the facing
    /// (counter-clockwise = front, as GL_CCW) and the provoking vertex (the last one, as GL).
    std::vector<uint32_t> indices;

    size_t triangle_count() const { return indices.size() / 3; }
    size_t vertex_count() const { return positions.size(); }
    bool has_uvs() const { return !uvs.empty(); }
    /// Unit normal of triangle t from its positions (counter-clockwise front); zero if degenerate.
    Vec3 face_normal(size_t t) const;
    std::string to_string() const;
};

}  // namespace illum::scene
