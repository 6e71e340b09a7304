// Subdivision of triangle meshes: midpoint (flat, recovers Gouraud's missed highlights) and
// Loop (1987, smooth, with Hoppe et al.'s boundary rules).
#pragma once

#include "core/enum_names.h"
#include "scene/mesh.h"

#include <optional>
#include <string>
#include <string_view>

namespace illum::scene {

enum class SubdivisionScheme {
    /// Each triangle into four at its edge midpoints; no vertex moves, so the shape (and its
    /// silhouette) is unchanged and only the shading gets more samples.
    Midpoint,
    /// Loop subdivision: the same 1-to-4 split, then every vertex moved by Loop's masks, so the
    /// mesh converges to a smooth (C2 almost everywhere) surface.
    Loop,
};

/// The scene-file spelling.
inline constexpr EnumName<SubdivisionScheme> subdivision_scheme_names[] = {
    {"midpoint", SubdivisionScheme::Midpoint},
    {"loop", SubdivisionScheme::Loop},
};
constexpr EnumTable<SubdivisionScheme> names_of(SubdivisionScheme) {
    return subdivision_scheme_names;
}
inline std::string to_string(SubdivisionScheme value) { return std::string(enum_name(value)); }

/// Subdivides `mesh` `levels` times (levels >= 0; 0 returns a copy). Each level splits every
/// triangle (a, b, c) into (a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca): 4^levels times
/// the triangles, the winding (and so the facing) of the parent kept. The old vertices keep
/// their indices; the edge vertices follow, one per edge, shared by the faces of that edge.
///
/// Midpoint: new vertices at the edge midpoints, old vertices unmoved, works on any mesh. The
/// new vertex's normal is the interpolated and renormalised normal of the edge's two ends,
/// normalize(n_a / |n_a| + n_b / |n_b|), i.e. the normal Phong shading would use there; old
/// vertices keep theirs exactly. This is what recovers the highlight Gouraud shading misses: on
/// a tessellated sphere with its analytic normals the new normals bisect the old ones (as the
/// true surface normal does), so the lighting gets evaluated nearer to the highlight's peak,
/// while normals recomputed from the (coplanar) new faces would just reproduce the facets. A
/// mesh without normals (normals.size() != positions.size()) first gets
/// compute_normals(Average, 180).
///
/// Loop: even (old) vertex with n neighbours: (1 - n beta) v + beta sum(neighbours), beta =
/// 3 / (8 n) for n > 3 and 3 / 16 for n = 3 (Warren's form of Loop's weights); odd (edge)
/// vertex: 3/8 (a + b) + 1/8 (c + d), c and d opposite the edge. Boundary (one-face) edge:
/// 1/2 (a + b); boundary vertex: 3/4 v + 1/8 (b0 + b1), its two boundary neighbours (Hoppe et
/// al. 1994). A vertex on more than two boundary edges (a non-manifold vertex) stays put. The
/// topology is that of the welded positions (weld_positions), so duplicated vertices at UV seams
/// are smoothed across and stay together, each keeping its own index. Afterwards the normals are
/// recomputed, smooth: compute_normals(Average, 180).
///
/// Texture coordinates (both schemes): old vertices keep theirs, an edge vertex gets the mean of
/// the edge's two ends. Edges are split per vertex index, so at a UV seam each side keeps its
/// own coordinates.
///
/// Throws std::invalid_argument for levels < 0, bad indices, a uv count other than 0 or the
/// position count, and (Loop only) an edge shared by
/// more than two triangles or a triangle with two corners at the same position; the message
/// names the vertices. Throws std::length_error when the result would need more than 2^32 - 1
/// vertices.
Mesh subdivide(const Mesh& mesh, SubdivisionScheme scheme, int levels);

}  // namespace illum::scene
