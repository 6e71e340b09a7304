// An indexed triangle mesh: the one geometry type every renderer consumes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/math.h"

namespace illum::scene {

struct Mesh {
    std::vector<Vec3> positions;
    /// One per position (same index): unit length for built-in shapes and computed normals;
    /// normals read from a file are kept exactly as written (renderers renormalise).
    std::vector<Vec3> normals;
    /// Three indices per triangle, in the file's order: the order decides the facing
    /// (counter-clockwise = front, as GL_CCW) and the provoking vertex (the last one, as GL).
    std::vector<uint32_t> indices;

    size_t triangle_count() const { return indices.size() / 3; }
    size_t vertex_count() const { return positions.size(); }
    /// Unit normal of triangle t from its positions (counter-clockwise front); zero if degenerate.
    Vec3 face_normal(size_t t) const;
    std::string to_string() const;
};

}  // namespace illum::scene
