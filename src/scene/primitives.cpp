#include "scene/primitives.h"

#include <cmath>

namespace illum::scene {

Mesh make_sphere(float radius, int stacks, int slices) {
    Mesh mesh;
    // (stacks + 1) rings of (slices + 1) vertices: the seam and the poles are duplicated so that
    // every vertex can later carry its own texture coordinate.
    for (int i = 0; i <= stacks; ++i) {
        float theta = pi * static_cast<float>(i) / static_cast<float>(stacks);  // from +y
        float y = std::cos(theta);
        float ring = std::sin(theta);
        for (int j = 0; j <= slices; ++j) {
            float phi = 2.0f * pi * static_cast<float>(j) / static_cast<float>(slices);
            // phi = 0 on +z, increasing towards +x: counter-clockwise seen from outside.
            Vec3 n(ring * std::sin(phi), y, ring * std::cos(phi));
            if (i == 0 || i == stacks) n = Vec3(0.0f, y, 0.0f);
            mesh.positions.push_back(radius * n);
            mesh.normals.push_back(n);
            // s around from the seam, t from the south pole (0) to the north pole (1).
            mesh.uvs.emplace_back(static_cast<float>(j) / static_cast<float>(slices),
                                  1.0f - static_cast<float>(i) / static_cast<float>(stacks));
        }
    }
    auto vertex = [slices](int i, int j) { return static_cast<uint32_t>(i * (slices + 1) + j); };
    for (int i = 0; i < stacks; ++i) {
        for (int j = 0; j < slices; ++j) {
            uint32_t a = vertex(i, j), b = vertex(i + 1, j);
            uint32_t c = vertex(i + 1, j + 1), d = vertex(i, j + 1);
            if (i != 0) mesh.indices.insert(mesh.indices.end(), {a, b, d});
            if (i != stacks - 1) mesh.indices.insert(mesh.indices.end(), {b, c, d});
        }
    }
    return mesh;
}

Mesh make_plane() {
    Mesh mesh;
    mesh.positions = {{-1, 0, 1}, {1, 0, 1}, {1, 0, -1}, {-1, 0, -1}};
    mesh.normals.assign(4, Vec3(0, 1, 0));
    mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};  // (0, 0) at x = -1, z = +1; t grows towards -z
    mesh.indices = {0, 1, 2, 0, 2, 3};
    return mesh;
}

Mesh make_plane_grid(float cx, float cz, float r, float h) {
    std::vector<float> offsets = {0.0f};
    for (float d = r; d < h; d *= 2.0f) offsets.push_back(d);
    offsets.push_back(h);
    std::vector<float> xs, zs;
    for (auto it = offsets.rbegin(); it != offsets.rend(); ++it) xs.push_back(cx - *it);
    for (size_t k = 1; k < offsets.size(); ++k) xs.push_back(cx + offsets[k]);
    for (float x : xs) zs.push_back(x - cx + cz);
    Mesh mesh;
    const auto n = static_cast<uint32_t>(xs.size());
    for (float z : zs)
        for (float x : xs) {
            mesh.positions.push_back({x, 0.0f, z});
            mesh.normals.push_back({0.0f, 1.0f, 0.0f});
            mesh.uvs.push_back({(x + 1.0f) / 2.0f, (1.0f - z) / 2.0f});
        }
    // Counter-clockwise seen from +y: (x, z), (x, z + 1), (x + 1, z + 1), (x + 1, z) in grid
    // steps, as make_plane's (-1, 1), (1, 1), (1, -1), (-1, -1) runs.
    for (uint32_t j = 0; j + 1 < n; ++j)
        for (uint32_t i = 0; i + 1 < n; ++i) {
            const uint32_t a = j * n + i, b = (j + 1) * n + i, c = (j + 1) * n + i + 1,
                           d = j * n + i + 1;
            mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
        }
    return mesh;
}

Mesh make_cube() {
    Mesh mesh;
    // For each face: its normal and two in-plane axes u, v with u x v = normal.
    const Vec3 faces[6][3] = {
        {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
        {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
    };
    for (const auto& f : faces) {
        const Vec3 &n = f[0], &u = f[1], &v = f[2];
        auto base = static_cast<uint32_t>(mesh.positions.size());
        for (Vec2 c : {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)}) {
            mesh.positions.push_back(n + c.x * u + c.y * v);
            mesh.normals.push_back(n);
            mesh.uvs.push_back(0.5f * (c + 1.0f));  // the whole texture on each face, s along u
        }
        mesh.indices.insert(mesh.indices.end(),
                            {base, base + 1, base + 2, base, base + 2, base + 3});
    }
    return mesh;
}

}  // namespace illum::scene
