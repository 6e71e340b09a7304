// Internal to the rasterizer: the per-frame data every stage shares, and the shading rules that
// `illum explain` must mirror. Not part of the public API.
#pragma once

#include "core/color.h"
#include "core/math.h"
#include "raster/shadow_map.h"
#include "scene/scene.h"
#include "shading/illumination.h"

#include <cstdint>
#include <span>
#include <vector>

namespace illum::raster::detail {

/// Fixed-point precision of window coordinates: 1/256 pixel, as Mesa's llvmpipe.
inline constexpr int subpixel_bits = 8;
inline constexpr int32_t subpixel_one = 1 << subpixel_bits;
/// Screen tiles: the unit of parallel work and of binning.
inline constexpr int tile_size = 32;

/// How every renderer stage lights a point: the scene's settings resolved once per frame.
struct LightingContext {
    shading::LightingSettings settings;
    shading::Viewer viewer;
    std::vector<shading::PreparedLight> lights;
    bool two_sided = false;
    /// scene::back_face_materials: what a back face is lit with (with two_sided on).
    std::vector<scene::Material> back_materials;
    /// render.shadows: the drawn shadow maps, which scale each light's diffuse and specular
    /// terms per pixel; null without shadows.
    const ShadowMaps* shadows = nullptr;

    static LightingContext from_scene(const scene::Scene& scene);

    /// The material of a triangle of material `index`, as its side `flip` (two-sided and back
    /// facing) is lit.
    const scene::Material& material(const scene::Scene& scene, uint32_t index, bool flip) const {
        return flip ? back_materials[index] : scene.materials[index];
    }

    /// The colour at p, in shadow where the shadow maps say so.
    Color shade(const Vec3& p, const Vec3& n, const scene::Material& m) const {
        if (shadows) return modulate(shade_split(p, n, m), Color(1.0f));
        return shading::shade(settings, p, n, viewer.view_vector(p), m, lights);
    }
    /// For textured surfaces: the part the texture modulates and the specular part.
    shading::SplitColor shade_split(const Vec3& p, const Vec3& n, const scene::Material& m) const {
        if (shadows) {
            return shading::shade_split_shadowed(
                settings, p, n, viewer.view_vector(p), m, lights,
                [&](size_t i, const shading::LightTerm&) { return shadows->visibility(i, p, n); });
        }
        return shading::shade_split(settings, p, n, viewer.view_vector(p), m, lights);
    }
    /// Vertex lighting with shadows: the terms apart (shading::shade_split_apart), without
    /// visibility; `shadowed_sum` applies a fragment's.
    void shade_apart(const Vec3& p, const Vec3& n, const scene::Material& m,
                     std::span<shading::SplitColor> out) const {
        shading::shade_split_apart(settings, p, n, viewer.view_vector(p), m, lights, out);
    }
    /// The split colour of terms apart at a fragment at p with normal n.
    shading::SplitColor shadowed_sum(std::span<const shading::SplitColor> terms, const Vec3& p,
                                     const Vec3& n) const {
        return shading::sum_apart(settings.model, terms,
                                  [&](size_t i) { return shadows->visibility(i, p, n); });
    }
    Color modulate(const shading::SplitColor& c, const Color& texel) const {
        return shading::modulate(settings.model, c, texel);
    }
};

/// The texture an object is drawn with, or none: its material's decoded texture, when the
/// mesh has texture coordinates.
struct ObjectTexture {
    const scene::Texture* texture = nullptr;
    const scene::TextureMap* map = nullptr;
    scene::TextureMatrix matrix;  ///< map's, worked out once (not per pixel)

    static ObjectTexture of(const scene::Scene& scene, const scene::Object& object) {
        const scene::TextureMap& map = scene.materials[object.material].texture;
        if (!map.loaded() || !object.mesh.has_uvs() ||
            static_cast<size_t>(map.index) >= scene.textures.size()) {
            return {};
        }
        return {&scene.textures[static_cast<size_t>(map.index)], &map, map.matrix()};
    }
    explicit operator bool() const { return texture != nullptr; }
    /// The texture colour at texture coordinate uv, with uv's derivatives per pixel (for the
    /// mipmap level); the material's texture matrix applied first.
    Color sample(Vec2 uv, Vec2 duv_dx, Vec2 duv_dy) const {
        return texture->sample(map->sampler, matrix.apply(uv), matrix.apply_derivative(duv_dx),
                               matrix.apply_derivative(duv_dy));
    }
};

/// Object -> world transform for positions and (inverse transpose) for normals.
struct ObjectTransform {
    Mat4 world_from_object;
    Mat3 normal_from_object;  ///< inverse transpose of the upper 3x3; normals renormalised after

    explicit ObjectTransform(const scene::Object& object);
    Vec3 position(const Vec3& p) const { return Vec3(world_from_object * Vec4(p, 1.0f)); }
    /// GL_NORMALIZE: the transformed normal renormalised.
    Vec3 normal(const Vec3& n) const { return glm::normalize(normal_from_object * n); }
};

/// The flat shading rule `face`: the face normal (counter-clockwise front) at the centroid of
/// the world-space triangle. Returns the centroid and the unit normal.
struct FacePoint {
    Vec3 centroid;
    Vec3 normal;
};
FacePoint face_point(const Vec3& p0, const Vec3& p1, const Vec3& p2);

}  // namespace illum::raster::detail
