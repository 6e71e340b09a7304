// Small scenes built in code for the path tracer's tests.
#pragma once

#include "scene/primitives.h"
#include "scene/scene.h"
#include "trace/film.h"

#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

namespace illum::test {

/// Whether two films hold the same counts and bit-identical sums.
inline bool same_film(const trace::Film& a, const trace::Film& b) {
    if (a.features.has_value() != b.features.has_value()) return false;
    if (a.features) {
        const trace::FeatureFilm &fa = *a.features, &fb = *b.features;
        if (fa.seen_count != fb.seen_count ||
            std::memcmp(fa.seen_emission.data(), fb.seen_emission.data(),
                        fa.seen_emission.size() * sizeof(Vec3)) != 0)
            return false;
    }
    return a.sum.size() == b.sum.size() && a.count == b.count &&
           std::memcmp(a.sum.data(), b.sum.data(), a.sum.size() * sizeof(DVec3)) == 0 &&
           std::memcmp(a.sum_sq.data(), b.sum_sq.data(), a.sum_sq.size() * sizeof(DVec3)) == 0;
}

inline scene::Material lambert_material(const char* name, Color kd, Color emission = Color(0.0f)) {
    scene::Material m;
    m.name = name;
    m.ambient = Color(0.0f);
    m.diffuse = kd;
    m.specular = Color(0.0f);
    m.emission = emission;
    return m;
}

/// A quad (v0, v1, v2, v3) as the triangles (v0, v1, v2), (v0, v2, v3): counter-clockwise =
/// front, no normals (face normals).
inline scene::Object quad_object(const char* name, Vec3 v0, Vec3 v1, Vec3 v2, Vec3 v3,
                                 uint32_t material) {
    scene::Object o;
    o.name = name;
    o.shape = scene::ShapeKind::Mesh;
    o.mesh.positions = {v0, v1, v2, v3};
    o.mesh.indices = {0, 1, 2, 0, 2, 3};
    o.material = material;
    return o;
}

/// A white floor (albedo 0.5, y = 0, [-2, 2]^2) under a small square light (y = 1, side 0.5,
/// radiance 4, emitting downward), seen from above at an angle; background 0. Area light only.
inline scene::Scene floor_and_area_light(int width = 16, int height = 16) {
    scene::Scene s;
    s.image.width = width;
    s.image.height = height;
    s.image.background = Color(0.0f);
    s.camera.eye = {0.0f, 2.5f, 3.0f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    s.camera.fov = 40.0f;
    s.render.model = scene::IlluminationModel::Lambert;
    s.render.max_depth = 8;
    s.materials = {lambert_material("white", Color(0.5f)),
                   lambert_material("light", Color(0.0f), Color(4.0f))};
    s.objects.push_back(quad_object("floor", {-2, 0, -2}, {-2, 0, 2}, {2, 0, 2}, {2, 0, -2}, 0));
    // Counter-clockwise seen from below: the front (emitting) side faces -y.
    s.objects.push_back(quad_object("light", {-0.25f, 1, -0.25f}, {0.25f, 1, -0.25f},
                                    {0.25f, 1, 0.25f}, {-0.25f, 1, 0.25f}, 1));
    return s;
}

/// The Cornell box of ../shared/scenes/cornell/cornell.json built from examples/cornell/*.obj
/// through the scene file.
}  // namespace illum::test
