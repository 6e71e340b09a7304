#include "scene/subdivision.h"

#include "scene/normals.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <limits>
#include <span>
#include <stdexcept>
#include <utility>

namespace illum::scene {

namespace {

constexpr uint32_t none = std::numeric_limits<uint32_t>::max();

// The undirected edges of a triangle list. Half-edge h = 3 t + k runs from corner k to corner
// k + 1 of triangle t. Edges are numbered by (smaller end, larger end).
struct EdgeTable {
    std::vector<uint32_t> edge_of_halfedge;
    std::vector<uint32_t> first_halfedge;  // per edge
    std::vector<uint32_t> halfedge_count;  // per edge: 1 boundary, 2 interior, more non-manifold
    size_t edge_count() const { return first_halfedge.size(); }
};

uint32_t halfedge_from(std::span<const uint32_t> idx, size_t h) { return idx[h]; }
uint32_t halfedge_to(std::span<const uint32_t> idx, size_t h) {
    return idx[h - h % 3 + (h % 3 + 1) % 3];
}

EdgeTable build_edges(size_t vertex_count, std::span<const uint32_t> idx) {
    // Half-edges bucketed by their smaller end, each bucket sorted by the larger end: O(E log k)
    // for vertices of valence k, and no hash table.
    std::vector<uint32_t> offset(vertex_count + 1, 0);
    for (size_t h = 0; h < idx.size(); ++h) {
        ++offset[std::min(halfedge_from(idx, h), halfedge_to(idx, h)) + 1];
    }
    for (size_t v = 0; v < vertex_count; ++v) offset[v + 1] += offset[v];
    std::vector<uint32_t> bucket(idx.size());
    {
        std::vector<uint32_t> fill(offset.begin(), offset.end() - 1);
        for (size_t h = 0; h < idx.size(); ++h) {
            bucket[fill[std::min(halfedge_from(idx, h), halfedge_to(idx, h))]++] =
                static_cast<uint32_t>(h);
        }
    }
    EdgeTable table;
    table.edge_of_halfedge.assign(idx.size(), none);
    auto larger = [&](uint32_t h) { return std::max(halfedge_from(idx, h), halfedge_to(idx, h)); };
    for (size_t v = 0; v < vertex_count; ++v) {
        auto b = bucket.begin() + offset[v], e = bucket.begin() + offset[v + 1];
        std::sort(b, e, [&](uint32_t x, uint32_t y) {
            uint32_t lx = larger(x), ly = larger(y);
            return lx != ly ? lx < ly : x < y;
        });
        for (auto r = b; r != e;) {
            auto end = r + 1;
            while (end != e && larger(*end) == larger(*r)) ++end;
            auto edge = static_cast<uint32_t>(table.first_halfedge.size());
            table.first_halfedge.push_back(*r);
            table.halfedge_count.push_back(static_cast<uint32_t>(end - r));
            for (auto h = r; h != end; ++h) table.edge_of_halfedge[*h] = edge;
            r = end;
        }
    }
    return table;
}

void check_mesh(const Mesh& mesh) {
    if (mesh.has_uvs() && mesh.uvs.size() != mesh.positions.size()) {
        throw std::invalid_argument(fmt::format(
            "subdivide: {} texture coordinates for {} positions (expected one each or none)",
            mesh.uvs.size(), mesh.positions.size()));
    }
    if (mesh.indices.size() % 3 != 0) {
        throw std::invalid_argument(fmt::format(
            "subdivide: {} indices is not a whole number of triangles", mesh.indices.size()));
    }
    if (mesh.indices.size() >= none) {
        throw std::length_error("subdivide: more than 2^32 - 1 indices");
    }
    for (size_t c = 0; c < mesh.indices.size(); ++c) {
        if (mesh.indices[c] >= mesh.positions.size()) {
            throw std::invalid_argument(
                fmt::format("subdivide: triangle {} uses vertex {}, but the mesh has {}", c / 3,
                            mesh.indices[c], mesh.positions.size()));
        }
    }
}

// The 1-to-4 split shared by both schemes; edge e's new vertex is first_edge_vertex + e.
std::vector<uint32_t> split_triangles(const Mesh& mesh, const EdgeTable& edges,
                                      uint32_t first_edge_vertex) {
    std::vector<uint32_t> out;
    out.reserve(4 * mesh.indices.size());
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
        uint32_t a = mesh.indices[3 * t], b = mesh.indices[3 * t + 1], c = mesh.indices[3 * t + 2];
        uint32_t ab = first_edge_vertex + edges.edge_of_halfedge[3 * t];
        uint32_t bc = first_edge_vertex + edges.edge_of_halfedge[3 * t + 1];
        uint32_t ca = first_edge_vertex + edges.edge_of_halfedge[3 * t + 2];
        out.insert(out.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
    }
    return out;
}

uint32_t checked_vertex_count(size_t vertices, size_t edges) {
    if (vertices + edges >= none) {
        throw std::length_error(
            fmt::format("subdivide: the result would have {} vertices; at most 2^32 - 1 fit "
                        "the 32-bit indices",
                        vertices + edges));
    }
    return static_cast<uint32_t>(vertices);
}

Vec3 unit_or(const Vec3& v, const Vec3& fallback) {
    float len = glm::length(v);
    return std::isfinite(len) && len > 0.0f ? v / len : fallback;
}

Mesh midpoint_once(const Mesh& mesh) {
    const EdgeTable edges = build_edges(mesh.positions.size(), mesh.indices);
    const uint32_t first = checked_vertex_count(mesh.positions.size(), edges.edge_count());
    Mesh out;
    out.positions = mesh.positions;
    out.normals = mesh.normals;
    out.uvs = mesh.uvs;
    out.positions.reserve(first + edges.edge_count());
    out.normals.reserve(first + edges.edge_count());
    for (size_t e = 0; e < edges.edge_count(); ++e) {
        size_t h = edges.first_halfedge[e];
        uint32_t a = halfedge_from(mesh.indices, h), b = halfedge_to(mesh.indices, h);
        out.positions.push_back(0.5f * (mesh.positions[a] + mesh.positions[b]));
        if (mesh.has_uvs()) out.uvs.push_back(0.5f * (mesh.uvs[a] + mesh.uvs[b]));
        // Interpolate then renormalise (file normals need not be unit: normalise them first).
        Vec3 face = mesh.face_normal(h / 3);
        Vec3 na = unit_or(mesh.normals[a], face), nb = unit_or(mesh.normals[b], face);
        out.normals.push_back(unit_or(na + nb, unit_or(face, Vec3(0.0f, 0.0f, 1.0f))));
    }
    out.indices = split_triangles(mesh, edges, first);
    return out;
}

// One level; `weld` (weld_positions of mesh.positions, or the previous level's result) is
// replaced by the welding of the result, known from the topology without comparing positions.
Mesh loop_once(const Mesh& mesh, std::vector<uint32_t>& weld) {
    const size_t n = mesh.positions.size();
    std::vector<uint32_t> welded(mesh.indices.size());
    for (size_t c = 0; c < welded.size(); ++c) welded[c] = weld[mesh.indices[c]];
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
        uint32_t a = welded[3 * t], b = welded[3 * t + 1], c = welded[3 * t + 2];
        if (a == b || b == c || c == a) {
            throw std::invalid_argument(fmt::format(
                "Loop subdivision: triangle {} (vertices {}, {}, {}) has two corners at the same "
                "position; remove degenerate triangles first",
                t, mesh.indices[3 * t], mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]));
        }
    }
    // Topology of the welded surface, where the masks are evaluated.
    const EdgeTable surface = build_edges(n, welded);
    const auto& p = mesh.positions;
    std::vector<uint32_t> valence(n, 0), boundary_valence(n, 0);
    std::vector<Vec3> neighbour_sum(n, Vec3(0.0f)), boundary_sum(n, Vec3(0.0f));
    std::vector<Vec3> edge_point(surface.edge_count());
    for (size_t e = 0; e < surface.edge_count(); ++e) {
        size_t h = surface.first_halfedge[e];
        uint32_t a = halfedge_from(welded, h), b = halfedge_to(welded, h);
        uint32_t faces = surface.halfedge_count[e];
        if (faces > 2) {
            throw std::invalid_argument(fmt::format(
                "Loop subdivision needs a manifold mesh: the edge between vertices {} and {} is "
                "shared by {} triangles (at most 2 allowed)",
                a, b, faces));
        }
        ++valence[a];
        ++valence[b];
        neighbour_sum[a] += p[b];
        neighbour_sum[b] += p[a];
        if (faces == 1) {
            ++boundary_valence[a];
            ++boundary_valence[b];
            boundary_sum[a] += p[b];
            boundary_sum[b] += p[a];
            edge_point[e] = 0.5f * (p[a] + p[b]);
        } else {
            edge_point[e] = 0.375f * (p[a] + p[b]);  // + 1/8 of each opposite vertex, below
        }
    }
    // Opposite vertices: one pass over the half-edges of interior edges.
    for (size_t h = 0; h < welded.size(); ++h) {
        uint32_t e = surface.edge_of_halfedge[h];
        if (surface.halfedge_count[e] == 2) {
            edge_point[e] += 0.125f * p[welded[h - h % 3 + (h % 3 + 2) % 3]];
        }
    }
    std::vector<Vec3> vertex_point(n);
    for (size_t v = 0; v < n; ++v) {
        if (weld[v] != v) continue;
        if (boundary_valence[v] == 0 && valence[v] > 0) {
            float k = static_cast<float>(valence[v]);
            float beta = valence[v] == 3 ? 3.0f / 16.0f : 3.0f / (8.0f * k);
            vertex_point[v] = (1.0f - k * beta) * p[v] + beta * neighbour_sum[v];
        } else if (boundary_valence[v] == 2) {
            vertex_point[v] = 0.75f * p[v] + 0.125f * boundary_sum[v];
        } else {
            vertex_point[v] = p[v];  // isolated, or a non-manifold (bow-tie) boundary vertex
        }
    }
    // Output vertices per original index (seams keep their split), placed from the surface.
    const EdgeTable edges = build_edges(n, mesh.indices);
    const uint32_t first = checked_vertex_count(n, edges.edge_count());
    Mesh out;
    out.positions.resize(first + edges.edge_count());
    for (size_t v = 0; v < n; ++v) out.positions[v] = vertex_point[weld[v]];
    std::vector<uint32_t> out_weld(out.positions.size());
    for (size_t v = 0; v < n; ++v) out_weld[v] = weld[v];
    std::vector<uint32_t> first_copy(surface.edge_count(), none);
    for (size_t e = 0; e < edges.edge_count(); ++e) {
        uint32_t se = surface.edge_of_halfedge[edges.first_halfedge[e]];
        auto v = static_cast<uint32_t>(first + e);
        out.positions[v] = edge_point[se];
        if (first_copy[se] == none) first_copy[se] = v;
        out_weld[v] = first_copy[se];
    }
    out.indices = split_triangles(mesh, edges, first);
    // Texture coordinates are interpolated, not smoothed: edges are split per original index,
    // so a seam's two sides keep their own coordinates (face-varying linear interpolation).
    if (mesh.has_uvs()) {
        out.uvs.resize(out.positions.size());
        std::copy(mesh.uvs.begin(), mesh.uvs.end(), out.uvs.begin());
        for (size_t e = 0; e < edges.edge_count(); ++e) {
            size_t h = edges.first_halfedge[e];
            out.uvs[first + e] = 0.5f * (mesh.uvs[halfedge_from(mesh.indices, h)] +
                                         mesh.uvs[halfedge_to(mesh.indices, h)]);
        }
    }
    weld = std::move(out_weld);
    return out;
}

}  // namespace

Mesh subdivide(const Mesh& mesh, SubdivisionScheme scheme, int levels) {
    if (levels < 0) {
        throw std::invalid_argument(fmt::format("subdivide: {} levels; allowed 0 or more", levels));
    }
    check_mesh(mesh);
    Mesh out = mesh;
    if (levels == 0) return out;
    switch (scheme) {
        case SubdivisionScheme::Midpoint:
            if (out.normals.size() != out.positions.size()) {
                compute_normals(out, NormalWeighting::Average, 180.0f);
            }
            for (int i = 0; i < levels; ++i) out = midpoint_once(out);
            break;
        case SubdivisionScheme::Loop: {
            std::vector<uint32_t> weld = weld_positions(out.positions);
            for (int i = 0; i < levels; ++i) out = loop_once(out, weld);
        }
            compute_normals(out, NormalWeighting::Average, 180.0f);
            break;
    }
    return out;
}

}  // namespace illum::scene
