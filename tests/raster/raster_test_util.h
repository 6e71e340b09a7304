// Scenes built in code for the rasterizer tests: emissive triangles whose colour encodes an id,
// an orthographic camera that maps world units to pixels exactly, and ray helpers for the
// analytic checks.
#pragma once

#include "core/math.h"
#include "image/image.h"
#include "scene/primitives.h"
#include "scene/scene.h"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace illum::test {

/// No lights, no global ambient, Lambert, flat: every pixel is exactly its material's emission.
inline scene::Scene unlit_scene(int width, int height) {
    scene::Scene s;
    s.image.width = width;
    s.image.height = height;
    s.image.background = Color(0.0f);
    s.render.shading = scene::ShadingMode::Flat;
    s.render.model = scene::IlluminationModel::Lambert;
    s.render.global_ambient = Color(0.0f);
    s.lights.clear();
    s.materials = {scene::Material{}};
    return s;
}

/// The colour that names object `id`: exact in float, distinct for id < 2^24 - 1.
inline Color id_color(uint32_t id) {
    uint32_t v = id + 1;
    return Color(static_cast<float>(v & 0xff) / 256.0f,
                 static_cast<float>((v >> 8) & 0xff) / 256.0f,
                 static_cast<float>(v >> 16) / 256.0f);
}

/// The inverse of id_color: -1 for the background (black).
inline int64_t decode_id(const Color& c) {
    auto channel = [](float x) { return static_cast<int64_t>(std::lround(x * 256.0f)); };
    return channel(c.x) + (channel(c.y) << 8) + (channel(c.z) << 16) - 1;
}

/// Adds an object with one material of its own whose emission is id_color(object index).
inline uint32_t add_object(scene::Scene& s, scene::Mesh mesh, std::string name = "") {
    auto index = static_cast<uint32_t>(s.objects.size());
    scene::Material m;
    m.name = "id" + std::to_string(index);
    m.ambient = m.diffuse = m.specular = Color(0.0f);
    m.emission = id_color(index);
    s.materials.push_back(m);
    scene::Object o;
    o.name = name.empty() ? m.name : name;
    o.shape = scene::ShapeKind::Mesh;
    o.mesh = std::move(mesh);
    o.material = static_cast<uint32_t>(s.materials.size() - 1);
    s.objects.push_back(std::move(o));
    return index;
}

/// One triangle a, b, c with the face normal (counter-clockwise front) at every vertex.
inline scene::Mesh triangle_mesh(const Vec3& a, const Vec3& b, const Vec3& c) {
    scene::Mesh m;
    m.positions = {a, b, c};
    Vec3 n = glm::cross(b - a, c - a);
    float len = glm::length(n);
    m.normals.assign(3, len > 0.0f ? n / len : Vec3(0, 0, 1));
    m.indices = {0, 1, 2};
    return m;
}

/// An orthographic camera on +z looking down -z whose view is exactly width x height world
/// units: world (x, y) is window (x + width/2, height/2 - y) in pixels, with no rounding for
/// coordinates on a 1/256 grid (every factor is a power of two).
inline void pixel_exact_ortho_camera(scene::Scene& s) {
    s.camera.eye = Vec3(0, 0, 5);
    s.camera.target = Vec3(0, 0, 0);
    s.camera.up = Vec3(0, 1, 0);
    s.camera.projection = scene::Projection::Orthographic;
    s.camera.ortho_height = static_cast<float>(s.image.height);
    s.camera.near = 0.5f;
    s.camera.far = 10.0f;
}

/// The world-space ray through the centre of pixel (x, y) of a perspective camera, in double
/// precision, computed from the camera's definition (gluLookAt + gluPerspective), not from the
/// rasterizer's matrices.
struct Ray {
    DVec3 origin, direction;
};

/// The camera's eye-space axes and frustum slope in double precision.
struct CameraBasis {
    DVec3 eye, forward, side, up;
    double tan_half, aspect;

    explicit CameraBasis(const scene::Scene& s) {
        const scene::Camera& c = s.camera;
        eye = DVec3(c.eye);
        forward = glm::normalize(DVec3(c.target) - eye);
        side = glm::normalize(glm::cross(forward, DVec3(c.up)));
        up = glm::cross(side, forward);
        aspect = static_cast<double>(s.image.width) / s.image.height;
        tan_half = std::tan(static_cast<double>(c.fov) * 3.14159265358979323846 / 360.0);
    }
};

inline Ray pixel_ray(const scene::Scene& s, double x, double y) {
    CameraBasis b(s);
    double ndc_x = 2.0 * x / s.image.width - 1.0;  // x, y: window coordinates, y down
    double ndc_y = 1.0 - 2.0 * y / s.image.height;
    return {b.eye, glm::normalize(b.forward + ndc_x * b.tan_half * b.aspect * b.side +
                                  ndc_y * b.tan_half * b.up)};
}

/// Window coordinates (pixels, y down) of world point p, by the same camera definition.
inline glm::dvec2 window_of(const scene::Scene& s, const DVec3& p) {
    CameraBasis b(s);
    DVec3 v = p - b.eye;
    double ndc_x = glm::dot(v, b.side) / (glm::dot(v, b.forward) * b.tan_half * b.aspect);
    double ndc_y = glm::dot(v, b.up) / (glm::dot(v, b.forward) * b.tan_half);
    return {(ndc_x + 1.0) * 0.5 * s.image.width, (1.0 - ndc_y) * 0.5 * s.image.height};
}

/// Möller-Trumbore: the ray parameter of the hit with triangle a, b, c, or a negative number.
inline double intersect(const Ray& r, const DVec3& a, const DVec3& b, const DVec3& c) {
    DVec3 e1 = b - a, e2 = c - a, p = glm::cross(r.direction, e2);
    double det = glm::dot(e1, p);
    if (std::abs(det) < 1e-15) return -1.0;
    DVec3 t = r.origin - a;
    double u = glm::dot(t, p) / det;
    if (u < 0.0 || u > 1.0) return -1.0;
    DVec3 q = glm::cross(t, e1);
    double v = glm::dot(r.direction, q) / det;
    if (v < 0.0 || u + v > 1.0) return -1.0;
    return glm::dot(e2, q) / det;
}

}  // namespace illum::test
