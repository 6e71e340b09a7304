// Shadow maps for the rasterizer and the viewer (`render.shadows`): per light, the depth of the
// nearest opaque surface seen from the light, and the lookup that says how much of the light a
// point receives. The viewer's GLSL (apps/illum-view/shaders/lighting.glsl) draws the same views
// (ShadowMaps::plan) and mirrors `visibility` line by line.
//
// Views. A directional light has one orthographic view along its direction, fitted to the
// bounding box of the scene's finite objects; a spot light with a cut-off of at most 60 degrees
// one perspective view along its axis, wide enough for its cone; a point light (and a wider
// spot) six perspective views, a cube's faces, chosen by the major axis of p - light. Each view
// stores per texel the depth along its axis (world units) of the nearest surface of an opaque
// material (transmission 0, as the Whitted tracer's shadow rays see it), both faces drawn.
//
// Lookup and the bias rule. With tau the world size of one texel at p's depth and r the filter
// radius (`render.shadow_filter`), the point compared is q = p + (r + 1.5) tau n (normal offset:
// a plane tilted by any angle then stays in front of the stored depths its filter reads), at
// depth d(q) - tau. Percentage-closer filtering: the fraction of (2r + 1)^2 taps, one texel
// apart around q, whose bilinearly weighted 2 x 2 depth comparisons find q lit. Outside a map
// (beyond a directional light's box) and behind a perspective view's near plane a point is lit.
#pragma once

#include "core/math.h"
#include "scene/scene.h"
#include "shading/illumination.h"

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace illum::raster {

/// One view of a light: a projection of world space onto a size x size grid of depths.
struct ShadowView {
    /// World -> (x, y, d, w): (x / w, y / w) in [-1, 1] spans the map; d is the depth along the
    /// view's axis in world units; w = d (perspective) or 1 (orthographic).
    Mat4 map_from_world{1.0f};
    bool perspective = false;
    float near = 0.0f;         ///< perspective: nothing nearer is drawn or shadowed
    float texel_scale = 0.0f;  ///< a texel's world size: texel_scale * d (perspective), or it
};

/// Which views a light has: none (a light without diffuse or specular colour casts nothing),
/// one, or six cube faces (+x, -x, +y, -y, +z, -z, by the major axis of p - position).
struct LightShadow {
    int first_view = 0;
    int view_count = 0;
    bool directional = false;
    Vec3 position{0.0f};  ///< the light's position, or its unit direction (directional)
};

/// The face of a cube map that direction d falls in: 2 * axis + (component < 0), the axis
/// being d's largest component (x before y before z on ties).
inline int cube_face(const Vec3& d) {
    Vec3 a = glm::abs(d);
    if (a.x >= a.y && a.x >= a.z) return d.x < 0.0f ? 1 : 0;
    if (a.y >= a.z) return d.y < 0.0f ? 3 : 2;
    return d.z < 0.0f ? 5 : 4;
}

/// Spot lights up to this cut-off get one perspective view; wider ones a cube.
inline constexpr float max_single_view_cutoff = 60.0f;
/// The most bytes all of a frame's shadow maps may take (4 bytes a texel).
inline constexpr int64_t max_shadow_map_bytes = int64_t{2} << 30;

class ShadowMaps {
public:
    /// The views of every light of the scene (prepared as `lights`), without drawing them.
    /// Throws std::invalid_argument when they would take more than max_shadow_map_bytes.
    static ShadowMaps plan(const scene::Scene& scene,
                           std::span<const shading::PreparedLight> lights);

    /// Draws every view's depths from the scene's opaque objects (in parallel on oneTBB).
    void draw(const scene::Scene& scene);
    /// Takes `old`'s depth storage, to draw into it when it is large enough: repeated frames
    /// then reuse their memory (as an OpenGL texture is reused).
    void reuse_storage(ShadowMaps&& old) {
        m_depth = std::move(old.m_depth);
        m_capacity = old.m_capacity;
        old.m_capacity = 0;
    }

    /// The fraction of light `light` that reaches point p with unit normal n (the normal offset
    /// goes along whichever of n and -n faces the light): 1 lit, 0 in shadow, between at a
    /// filtered edge.
    float visibility(size_t light, const Vec3& p, const Vec3& n) const;

    /// The view of light `light` that point p falls in (an index into views()), or -1.
    int view_of(size_t light, const Vec3& p) const {
        const LightShadow& s = m_lights[light];
        if (s.view_count == 0) return -1;
        return s.first_view + (s.view_count == 6 ? cube_face(p - s.position) : 0);
    }

    int size() const { return m_size; }
    int filter() const { return m_filter; }
    std::span<const ShadowView> views() const { return m_views; }
    std::span<const LightShadow> lights() const { return m_lights; }
    /// View v's depths, row 0 at y = -1, size * size floats (+infinity where nothing is).
    std::span<const float> depths(size_t v) const {
        size_t n = static_cast<size_t>(m_size) * static_cast<size_t>(m_size);
        return {m_depth.get() + v * n, n};
    }

private:
    int m_size = 0;
    int m_filter = 0;
    std::vector<ShadowView> m_views;
    std::vector<LightShadow> m_lights;
    std::unique_ptr<float[]> m_depth;  ///< views * size * size, filled by `draw`
    size_t m_capacity = 0;
};

/// The bias rule's constants (above), in texels.
inline constexpr float shadow_depth_bias_texels = 1.0f;
inline float shadow_normal_offset_texels(int filter) { return static_cast<float>(filter) + 1.5f; }

}  // namespace illum::raster
