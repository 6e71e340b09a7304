#include "scene/normals.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <unordered_map>

namespace illum::scene {

namespace {

constexpr uint32_t none = std::numeric_limits<uint32_t>::max();

// Union-find over a small local index range, smaller index as root (so the root is the first
// corner in triangle order).
struct LocalUnionFind {
    std::vector<uint32_t> parent;
    void reset(size_t n) {
        parent.resize(n);
        for (size_t i = 0; i < n; ++i) parent[i] = static_cast<uint32_t>(i);
    }
    uint32_t find(uint32_t i) {
        while (parent[i] != i) {
            parent[i] = parent[parent[i]];  // path halving
            i = parent[i];
        }
        return i;
    }
    void join(uint32_t a, uint32_t b) {
        a = find(a);
        b = find(b);
        if (a < b) {
            parent[b] = a;
        } else if (b < a) {
            parent[a] = b;
        }
    }
};

bool usable_normal(const Vec3& n) {
    float len = glm::length(n);
    return std::isfinite(len) && len > 0.0f;
}

/// compute_normals at 180 degrees without smoothing groups, the case of every mesh file without
/// normals: each welded vertex is a single fan, so its normal is the weighted sum over its proper
/// faces, accumulated in one pass over the triangles. The general path keeps face normals,
/// corner lists and fan tables: 67 bytes per triangle at its peak beyond the mesh, 1.6 s, on a
/// 10-million-triangle grid; this one keeps 8 bytes per vertex beside the result (and the old
/// normals, if any), and peaks at 15 bytes per triangle (in the weld), 0.9 s. The sums run in
/// triangle order, as the general path's do, so the normals are bit for bit the same.
void compute_smooth_normals(Mesh& mesh, NormalWeighting weighting,
                            const std::vector<uint32_t>& weld) {
    const size_t n = mesh.positions.size();
    const auto& idx = mesh.indices;
    const auto& pos = mesh.positions;
    // Per welded vertex (indexed by its representative): the sum, then the normal; the sum of
    // the weights; the first proper face around it (for the fallback), none = no proper face.
    std::vector<Vec3> old_normals;
    if (!mesh.normals.empty()) {
        old_normals = std::move(mesh.normals);
        old_normals.resize(n, Vec3(0.0f));
    }
    std::vector<Vec3> normal(n, Vec3(0.0f));
    std::vector<float> weight_sum(n, 0.0f);
    std::vector<uint32_t> first_face(n, none);

    // The unit normal and twice the area of triangle t, from its welded corners; false when the
    // face is not proper (as in the general path).
    auto face = [&](size_t t, Vec3& unit, float& double_area) {
        uint32_t a = weld[idx[3 * t]], b = weld[idx[3 * t + 1]], c = weld[idx[3 * t + 2]];
        if (a == b || b == c || c == a) return false;
        Vec3 cr = glm::cross(pos[b] - pos[a], pos[c] - pos[a]);
        float len = glm::length(cr);
        if (!(std::isfinite(len) && len > 0.0f)) return false;
        unit = cr / len;
        double_area = len;
        return true;
    };
    const size_t triangles = mesh.triangle_count();
    for (size_t t = 0; t < triangles; ++t) {
        Vec3 unit;
        float double_area;
        if (!face(t, unit, double_area)) continue;
        for (size_t k = 0; k < 3; ++k) {
            const uint32_t v = weld[idx[3 * t + k]];
            float w = 1.0f;
            if (weighting == NormalWeighting::Area) {
                w = double_area;
            } else if (weighting == NormalWeighting::Angle) {
                const Vec3& p = pos[v];
                Vec3 e1 = pos[weld[idx[3 * t + (k + 1) % 3]]] - p;
                Vec3 e2 = pos[weld[idx[3 * t + (k + 2) % 3]]] - p;
                w = std::atan2(double_area, glm::dot(e1, e2));
            }
            normal[v] += w * unit;
            weight_sum[v] += w;
            if (first_face[v] == none) first_face[v] = static_cast<uint32_t>(t);
        }
    }
    // Representatives come first (weld[v] <= v), so a welded copy finds its normal done.
    for (size_t v = 0; v < n; ++v) {
        const uint32_t r = weld[v];
        if (first_face[r] != none) {
            if (r == v) {
                float len = glm::length(normal[v]);
                if (std::isfinite(len) && len > 1e-6f * weight_sum[v]) {
                    normal[v] = normal[v] / len;
                } else {
                    // Opposite faces can cancel: fall back to the first face.
                    float double_area;
                    face(first_face[v], normal[v], double_area);
                }
            } else {
                normal[v] = normal[r];
            }
        } else if (!old_normals.empty() && usable_normal(old_normals[v])) {
            normal[v] = glm::normalize(old_normals[v]);
        } else {
            normal[v] = Vec3(0.0f, 0.0f, 1.0f);
        }
    }
    mesh.normals = std::move(normal);
}

}  // namespace

std::vector<uint32_t> weld_positions(std::span<const Vec3> positions) {
    const size_t n = positions.size();
    if (n >= none) throw std::length_error("weld_positions: more than 2^32 - 1 positions");
    std::vector<uint32_t> weld(n);
    Vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
    uint32_t first_finite = none;
    for (size_t i = 0; i < n; ++i) {
        weld[i] = static_cast<uint32_t>(i);
        if (!is_finite(positions[i])) continue;
        if (first_finite == none) first_finite = static_cast<uint32_t>(i);
        lo = glm::min(lo, positions[i]);
        hi = glm::max(hi, positions[i]);
    }
    if (first_finite == none) return weld;
    const float eps = weld_relative_tolerance * glm::length(hi - lo);
    // Grid cells 16 eps wide (below).
    const float cell = 16.0f * eps;
    if (!(eps > 0.0f) || !std::isfinite(cell)) {
        // All finite positions are one point, or the box is too large for float (corners near
        // +-3e38: the grid's cells would be infinite and its cell numbers NaN): exact duplicates
        // only.
        std::map<std::array<float, 3>, uint32_t> first;
        for (size_t i = 0; i < n; ++i) {
            const Vec3& p = positions[i];
            if (!is_finite(p)) continue;
            weld[i] = first.try_emplace({p.x, p.y, p.z}, static_cast<uint32_t>(i)).first->second;
        }
        return weld;
    }
    // Grid of cells 16 eps wide holding the representatives (first of each welded set), which lie
    // more than eps apart; a point is compared with its own cell and, along each axis, with the
    // neighbouring cell only when it lies within eps of that side (1 in 8 points per axis, so
    // about 1.4 cells per point). At most 1e6 / 16 cells per axis, so a cell key packs exactly
    // into 64 bits. The cells live in an open-addressing table
    // (linear probing) of chain heads: std::unordered_map was ten times slower here.
    auto key = [](std::array<int64_t, 3> c) {
        return static_cast<uint64_t>(c[0] + 1) | (static_cast<uint64_t>(c[1] + 1) << 21) |
               (static_cast<uint64_t>(c[2] + 1) << 42);
    };
    int bits = 4;
    while ((size_t{1} << bits) < 2 * n) ++bits;
    const size_t mask = (size_t{1} << bits) - 1;
    auto slot_of = [bits](uint64_t k) {
        return static_cast<size_t>((k * 0x9E3779B97F4A7C15ull) >> (64 - bits));
    };
    std::vector<uint32_t> table(mask + 1, none);  // chain head per occupied slot
    std::vector<uint64_t> rep_key(n);             // cell of each representative
    std::vector<uint32_t> next(n, none);          // chain of representatives in a cell
    // The slot holding cell k, or the empty slot where it would go.
    auto find_slot = [&](uint64_t k) {
        size_t s = slot_of(k);
        while (table[s] != none && rep_key[table[s]] != k) s = (s + 1) & mask;
        return s;
    };
    for (size_t i = 0; i < n; ++i) {
        const Vec3& p = positions[i];
        if (!is_finite(p)) continue;
        Vec3 local = (p - lo) / cell;
        std::array<int64_t, 3> c{};
        std::array<int, 3> lo_side{}, hi_side{};
        for (int a = 0; a < 3; ++a) {
            float f = std::floor(local[a]);
            c[a] = static_cast<int64_t>(f);
            float frac = (local[a] - f) * cell;
            lo_side[a] = frac <= eps ? -1 : 0;
            hi_side[a] = frac >= cell - eps ? 1 : 0;
        }
        uint32_t found = none;
        auto search = [&](size_t s) {
            for (uint32_t r = table[s]; r != none; r = next[r]) {
                Vec3 d = glm::abs(positions[r] - p);
                if (d.x <= eps && d.y <= eps && d.z <= eps && r < found) found = r;
            }
        };
        const uint64_t own = key(c);
        const size_t own_slot = find_slot(own);
        search(own_slot);  // the own cell first: exact duplicates end here
        if (found == none) {
            for (int dx = lo_side[0]; dx <= hi_side[0]; ++dx) {
                for (int dy = lo_side[1]; dy <= hi_side[1]; ++dy) {
                    for (int dz = lo_side[2]; dz <= hi_side[2]; ++dz) {
                        if (dx == 0 && dy == 0 && dz == 0) continue;
                        search(find_slot(key({c[0] + dx, c[1] + dy, c[2] + dz})));
                    }
                }
            }
        }
        if (found != none) {
            weld[i] = found;
        } else {
            rep_key[i] = own;
            next[i] = table[own_slot];
            table[own_slot] = static_cast<uint32_t>(i);
        }
    }
    return weld;
}

namespace {

void check_normals_arguments(const Mesh& mesh, float crease_angle_degrees,
                             std::span<const uint32_t> smoothing_groups) {
    const size_t n = mesh.positions.size();
    if (mesh.indices.size() % 3 != 0) {
        throw std::invalid_argument(fmt::format(
            "compute_normals: {} indices is not a whole number of triangles", mesh.indices.size()));
    }
    if (mesh.indices.size() >= none) {
        throw std::length_error("compute_normals: more than 2^32 - 1 indices");
    }
    for (size_t c = 0; c < mesh.indices.size(); ++c) {
        if (mesh.indices[c] >= n) {
            throw std::invalid_argument(
                fmt::format("compute_normals: triangle {} uses vertex {}, but the mesh has {}",
                            c / 3, mesh.indices[c], n));
        }
    }
    if (!smoothing_groups.empty() && smoothing_groups.size() != mesh.triangle_count()) {
        throw std::invalid_argument(
            fmt::format("compute_normals: {} smoothing groups for {} triangles",
                        smoothing_groups.size(), mesh.triangle_count()));
    }
    if (!(crease_angle_degrees >= 0.0f && crease_angle_degrees <= 180.0f)) {
        throw std::invalid_argument(
            fmt::format("compute_normals: crease angle {} is out of range; allowed [0, 180]",
                        crease_angle_degrees));
    }
}

/// Face normals; a face is proper when it has three distinct welded corners and a finite,
/// non-zero cross product.
struct Faces {
    std::vector<Vec3> normal;
    std::vector<float> double_area;
    std::vector<uint8_t> proper;
};

Faces face_normals(const Mesh& mesh, const std::vector<uint32_t>& weld) {
    const size_t triangles = mesh.triangle_count();
    const auto& idx = mesh.indices;
    const auto& pos = mesh.positions;
    Faces f;
    f.normal.resize(triangles);
    f.double_area.assign(triangles, 0.0f);
    f.proper.assign(triangles, 0);
    for (size_t t = 0; t < triangles; ++t) {
        uint32_t a = weld[idx[3 * t]], b = weld[idx[3 * t + 1]], c = weld[idx[3 * t + 2]];
        if (a == b || b == c || c == a) continue;
        Vec3 cr = glm::cross(pos[b] - pos[a], pos[c] - pos[a]);
        float len = glm::length(cr);
        if (!(std::isfinite(len) && len > 0.0f)) continue;
        f.normal[t] = cr / len;
        f.double_area[t] = len;
        f.proper[t] = 1;
    }
    return f;
}

/// Weight of corner (3t + k) of a proper face.
float corner_weight(const Mesh& mesh, const std::vector<uint32_t>& weld, const Faces& faces,
                    NormalWeighting weighting, size_t corner) {
    const auto& idx = mesh.indices;
    const auto& pos = mesh.positions;
    size_t t = corner / 3;
    switch (weighting) {
        case NormalWeighting::Average: return 1.0f;
        case NormalWeighting::Area: return faces.double_area[t];
        case NormalWeighting::Angle: {
            size_t k = corner % 3;
            const Vec3& p = pos[weld[idx[corner]]];
            Vec3 e1 = pos[weld[idx[3 * t + (k + 1) % 3]]] - p;
            Vec3 e2 = pos[weld[idx[3 * t + (k + 2) % 3]]] - p;
            // |e1 x e2| is twice the area at every corner; atan2 is accurate at all angles.
            return std::atan2(faces.double_area[t], glm::dot(e1, e2));
        }
    }
    return 1.0f;
}

/// Corners of proper faces around each welded vertex (compressed rows, triangle order): those
/// of vertex v are corners[offset[v] .. offset[v + 1]).
struct CornerRows {
    std::vector<uint32_t> offset;
    std::vector<uint32_t> corners;
};

CornerRows corners_around(const Mesh& mesh, const std::vector<uint32_t>& weld, const Faces& faces) {
    const size_t n = mesh.positions.size();
    const auto& idx = mesh.indices;
    CornerRows rows;
    rows.offset.assign(n + 1, 0);
    for (size_t c = 0; c < idx.size(); ++c) {
        if (faces.proper[c / 3]) ++rows.offset[weld[idx[c]] + 1];
    }
    for (size_t v = 0; v < n; ++v) rows.offset[v + 1] += rows.offset[v];
    rows.corners.resize(rows.offset[n]);
    std::vector<uint32_t> fill(rows.offset.begin(), rows.offset.end() - 1);
    for (size_t c = 0; c < idx.size(); ++c) {
        if (faces.proper[c / 3]) rows.corners[fill[weld[idx[c]]]++] = static_cast<uint32_t>(c);
    }
    return rows;
}

/// Smooth fans around each welded vertex, each with its normal.
struct Fans {
    std::vector<Vec3> normals;
    std::vector<uint32_t> of_corner;  ///< per corner: its fan, or none (improper face)
    std::vector<uint32_t> first;      ///< per welded vertex: its first fan, or none
};

Fans smooth_fans(const Mesh& mesh, const std::vector<uint32_t>& weld, const Faces& faces,
                 const CornerRows& rows, NormalWeighting weighting, float crease_angle_degrees,
                 std::span<const uint32_t> smoothing_groups) {
    const size_t n = mesh.positions.size();
    const auto& idx = mesh.indices;
    const bool fully_smooth = crease_angle_degrees >= 180.0f;
    const float cos_crease = std::cos(radians(crease_angle_degrees));
    // Group 0 is flat; without groups every face is in group 1.
    auto group = [&](size_t t) { return smoothing_groups.empty() ? 1u : smoothing_groups[t]; };
    Fans fans;
    fans.of_corner.assign(idx.size(), none);
    fans.first.assign(n, none);
    LocalUnionFind uf;
    std::vector<std::pair<uint32_t, uint32_t>> across;  // (other welded vertex, local corner)
    std::vector<std::pair<uint32_t, uint32_t>> group_root;
    std::vector<Vec3> sum;
    std::vector<float> weight_sum;
    std::vector<uint32_t> fan_of_root;
    for (size_t v = 0; v < n; ++v) {
        const uint32_t begin = rows.offset[v], k = rows.offset[v + 1] - rows.offset[v];
        if (k == 0) continue;
        const uint32_t* local = rows.corners.data() + begin;
        uf.reset(k);
        if (fully_smooth) {
            group_root.clear();
            for (uint32_t j = 0; j < k; ++j) {
                uint32_t g = group(local[j] / 3);
                if (g == 0) continue;
                auto it = std::find_if(group_root.begin(), group_root.end(),
                                       [g](const auto& e) { return e.first == g; });
                if (it == group_root.end()) {
                    group_root.emplace_back(g, j);
                } else {
                    uf.join(it->second, j);
                }
            }
        } else {
            // Faces around v that share an edge (v, w) have the same other corner w.
            across.clear();
            for (uint32_t j = 0; j < k; ++j) {
                size_t t = local[j] / 3, corner = local[j] % 3;
                across.emplace_back(weld[idx[3 * t + (corner + 1) % 3]], j);
                across.emplace_back(weld[idx[3 * t + (corner + 2) % 3]], j);
            }
            std::sort(across.begin(), across.end());
            for (size_t r = 0; r < across.size();) {
                size_t end = r + 1;
                while (end < across.size() && across[end].first == across[r].first) ++end;
                for (size_t i = r; i < end; ++i) {
                    for (size_t j = i + 1; j < end; ++j) {
                        size_t ti = local[across[i].second] / 3, tj = local[across[j].second] / 3;
                        uint32_t g = group(ti);
                        if (g != 0 && g == group(tj) &&
                            glm::dot(faces.normal[ti], faces.normal[tj]) >= cos_crease) {
                            uf.join(across[i].second, across[j].second);
                        }
                    }
                }
                r = end;
            }
        }
        sum.assign(k, Vec3(0.0f));
        weight_sum.assign(k, 0.0f);
        for (uint32_t j = 0; j < k; ++j) {
            float w = corner_weight(mesh, weld, faces, weighting, local[j]);
            uint32_t root = uf.find(j);
            sum[root] += w * faces.normal[local[j] / 3];
            weight_sum[root] += w;
        }
        fan_of_root.assign(k, none);
        for (uint32_t j = 0; j < k; ++j) {
            uint32_t root = uf.find(j);
            if (fan_of_root[root] == none) {
                fan_of_root[root] = static_cast<uint32_t>(fans.normals.size());
                float len = glm::length(sum[root]);
                // Opposite faces can cancel: fall back to the fan's first face.
                fans.normals.push_back(std::isfinite(len) && len > 1e-6f * weight_sum[root]
                                           ? sum[root] / len
                                           : faces.normal[local[root] / 3]);
            }
            fans.of_corner[local[j]] = fan_of_root[root];
        }
        fans.first[v] = fans.of_corner[local[0]];
    }
    return fans;
}

/// Gives each corner its fan's vertex: the first fan that reaches an original vertex keeps its
/// index, later different fans get a duplicate. Returns, per added vertex, the one it copies.
std::vector<uint32_t> assign_fan_vertices(Mesh& mesh, const std::vector<uint32_t>& weld,
                                          const Faces& faces, const Fans& fans) {
    const size_t n = mesh.positions.size();
    const auto& idx = mesh.indices;
    std::vector<Vec3> old_normals = std::move(mesh.normals);
    old_normals.resize(n, Vec3(0.0f));
    mesh.normals.assign(n, Vec3(0.0f, 0.0f, 1.0f));
    std::vector<uint32_t> assigned(n, none);
    std::unordered_map<uint64_t, uint32_t> split;
    std::vector<uint32_t> duplicated_from;
    for (size_t c = 0; c < idx.size(); ++c) {
        if (!faces.proper[c / 3]) continue;
        const uint32_t orig = idx[c], fan = fans.of_corner[c];
        if (assigned[orig] == none) {
            assigned[orig] = fan;
            mesh.normals[orig] = fans.normals[fan];
        } else if (assigned[orig] != fan) {
            auto [it, inserted] = split.try_emplace((uint64_t{orig} << 32) | fan, 0u);
            if (inserted) {
                if (mesh.positions.size() >= none) {
                    throw std::length_error("compute_normals: more than 2^32 - 1 vertices");
                }
                it->second = static_cast<uint32_t>(mesh.positions.size());
                Vec3 p = mesh.positions[orig];
                mesh.positions.push_back(p);
                mesh.normals.push_back(fans.normals[fan]);
                duplicated_from.push_back(orig);
            }
            mesh.indices[c] = it->second;
        }
    }
    for (size_t v = 0; v < n; ++v) {
        if (assigned[v] != none) continue;
        // Unused by proper faces: take the welded vertex's normal, else keep the old one.
        if (fans.first[weld[v]] != none) {
            mesh.normals[v] = fans.normals[fans.first[weld[v]]];
        } else if (usable_normal(old_normals[v])) {
            mesh.normals[v] = glm::normalize(old_normals[v]);
        }
    }
    return duplicated_from;
}

}  // namespace

std::vector<uint32_t> compute_normals(Mesh& mesh, NormalWeighting weighting,
                                      float crease_angle_degrees,
                                      std::span<const uint32_t> smoothing_groups) {
    check_normals_arguments(mesh, crease_angle_degrees, smoothing_groups);
    const std::vector<uint32_t> weld = weld_positions(mesh.positions);
    if (crease_angle_degrees >= 180.0f && smoothing_groups.empty()) {
        compute_smooth_normals(mesh, weighting, weld);
        return {};
    }
    const Faces faces = face_normals(mesh, weld);
    const CornerRows rows = corners_around(mesh, weld, faces);
    const Fans fans =
        smooth_fans(mesh, weld, faces, rows, weighting, crease_angle_degrees, smoothing_groups);
    return assign_fan_vertices(mesh, weld, faces, fans);
}

bool is_closed_surface(const Mesh& mesh) {
    const std::vector<uint32_t> weld = weld_positions(mesh.positions);
    // Directed edges (from << 32 | to), sorted: each must appear once, and so must its reverse.
    std::vector<uint64_t> edges;
    edges.reserve(mesh.indices.size());
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        uint32_t v[3];
        for (int k = 0; k < 3; ++k) {
            uint32_t i = mesh.indices[t + static_cast<size_t>(k)];
            if (i >= weld.size()) return false;
            v[k] = weld[i];
        }
        if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) continue;  // degenerate
        for (int k = 0; k < 3; ++k) {
            edges.push_back(uint64_t{v[k]} << 32 | v[(k + 1) % 3]);
        }
    }
    if (edges.empty()) return false;
    std::sort(edges.begin(), edges.end());
    if (std::adjacent_find(edges.begin(), edges.end()) != edges.end()) return false;
    for (uint64_t e : edges) {
        uint64_t reverse = (e << 32) | (e >> 32);
        if (!std::binary_search(edges.begin(), edges.end(), reverse)) return false;
    }
    return true;
}

}  // namespace illum::scene
