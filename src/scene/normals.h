// Vertex normals computed from the faces: the lecture's average, area- and angle-weighted sums,
// crease angles and smoothing groups; and the position welding that they (and subdivision) use.
#pragma once

#include "core/enum_names.h"
#include "core/math.h"
#include "scene/mesh.h"

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace illum::scene {

/// How the face normals around a vertex are summed before the sum is renormalised.
enum class NormalWeighting {
    /// The lecture's rule: the unweighted mean of the unit normals of the neighbouring faces.
    Average,
    /// Weighted by face area: the sum of the unnormalised cross products (b - a) x (c - a).
    Area,
    /// Weighted by the face's corner angle at the vertex (Thürrner & Wüthrich 1998); the result
    /// does not depend on how a polygon was triangulated.
    Angle,
};

/// The scene-file spelling.
inline constexpr EnumName<NormalWeighting> normal_weighting_names[] = {
    {"average", NormalWeighting::Average},
    {"area", NormalWeighting::Area},
    {"angle", NormalWeighting::Angle},
};
constexpr EnumTable<NormalWeighting> names_of(NormalWeighting) { return normal_weighting_names; }
inline std::string to_string(NormalWeighting value) { return std::string(enum_name(value)); }

/// Positions closer than this times the bounding-box diagonal are welded (the same vertex).
/// Large enough for float round-off (a UV sphere's seam, where sin(2 pi) != 0 in float), far
/// below any real feature size.
inline constexpr float weld_relative_tolerance = 1e-6f;

/// For each position, the index of the first position equal to it: within
/// weld_relative_tolerance * (bounding-box diagonal) in every coordinate. So weld[i] <= i and
/// weld[weld[i]] == weld[i]. Non-finite positions are never welded (weld[i] == i).
std::vector<uint32_t> weld_positions(std::span<const Vec3> positions);

/// Whether the mesh is a closed, consistently oriented surface (or several): with positions
/// welded, every edge of a non-degenerate triangle is used once in each direction by the
/// triangles around it. From outside such a surface, the first surface a ray meets always faces
/// it, so its back faces are hidden by its own front faces (what the viewer's back-face culling
/// relies on). Degenerate triangles (welded corners, as at a UV sphere's poles) are skipped.
bool is_closed_surface(const Mesh& mesh);

/// Recomputes `mesh.normals` (one unit normal per position) from the faces.
///
/// - Welding: positions that are equal (weld_positions) are one vertex while normals are
///   computed, so duplicates at seams and UV splits get the same normal. Vertices keep their
///   indices, and triangles their order.
/// - Creases: at each vertex, the faces around it are joined into smooth fans across the edges
///   whose two face normals differ by at most `crease_angle_degrees` (in [0, 180]); each fan gets
///   its own normal. A vertex used by several fans is duplicated (appended after the existing
///   vertices: same position; the first fan in triangle order keeps the original index).
///   180 means fully smooth: all faces around the vertex are joined, connected by an edge or not
///   (the lecture's rule), and nothing is duplicated unless smoothing groups split.
/// - Smoothing groups (optional, one per triangle, e.g. OBJ's `s`): faces in different groups
///   never share a normal; group 0 means flat (the face shares with nobody).
/// - Degenerate triangles (zero area, non-finite or welded-together corners) contribute nothing.
///   A vertex no proper face uses keeps its old normal renormalised, or (0, 0, 1) when it had
///   none (or a zero or non-finite one): every normal is a finite unit vector.
///
/// Returns, for each appended vertex `vertex_count_before + i`, the index of the vertex it
/// copies, so that a caller with more per-vertex attributes (uvs, colours) can copy them too.
/// Throws std::invalid_argument for indices out of range, an index count that is not a multiple
/// of 3, a smoothing-group count other than 0 or the triangle count, or a crease angle outside
/// [0, 180].
std::vector<uint32_t> compute_normals(Mesh& mesh, NormalWeighting weighting,
                                      float crease_angle_degrees = 180.0f,
                                      std::span<const uint32_t> smoothing_groups = {});

}  // namespace illum::scene
