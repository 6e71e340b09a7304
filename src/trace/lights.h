// Light sampling for the path tracer: emissive triangles as area lights, and the scene's
// OpenGL lights as delta lights with radiometric meaning (docs/path-tracing.md).
//
// Area lights: every triangle of a mesh object whose material has emission > 0 emits the
// constant radiance Le = emission from its FRONT side only (counter-clockwise winding seen from
// the front; SurfaceHit::front_face), in every direction of that side. Sampled uniformly by
// area on the triangle (Heitz's area-preserving square-to-triangle map) after choosing the
// triangle by its power pi * area * mean(Le). Emissive analytic spheres are not sampled (their
// emission is found by BSDF sampling only, with full weight).
//
// Delta lights: the scene's OpenGL lights with the radiometric meaning that
// shading/illumination.h gives them (delta_incidence), chosen with probability proportional
// to their power (delta_light_power).
#pragma once

#include "core/color.h"
#include "core/math.h"
#include "core/warp.h"
#include "shading/illumination.h"
#include "trace/trace_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace illum::trace {

/// A sampled point on a light, seen from a shading point.
struct LightSample {
    Vec3 wi{0.0f};          ///< unit direction from the shading point towards the light
    float distance = 0.0f;  ///< to the light point; infinity for directional lights
    /// What arrives along wi: the radiance Le for area lights; for delta lights the irradiance
    /// on a surface facing the light (I / d^2, or E), so contribution = f |cos| Li / pdf.
    Color li{0.0f};
    /// Solid-angle pdf of wi (choice of the light included) for area lights; for delta lights
    /// the discrete probability of choosing the light.
    float pdf = 0.0f;
    bool delta = false;
    Vec3 point{0.0f};   ///< the point on the light (area and point/spot lights)
    Vec3 normal{0.0f};  ///< the light's front normal at `point` (area lights)
};

class LightSampler {
public:
    explicit LightSampler(const TraceScene& scene);

    bool empty() const { return m_cdf.empty(); }
    size_t area_light_count() const { return m_triangles.size(); }
    size_t delta_light_count() const { return m_deltas.size(); }

    /// One light sample for the shading point p: u.x chooses the light (by power) and, stretched
    /// back to [0, 1) within the light's share, u is the point on it (so that one stratified 2D
    /// sample stays stratified over all emitters). Nothing when there are no lights, when p sees
    /// the back of the chosen area light, or when the light gives nothing at p.
    /// The sample goes into `out` (fully set when the result is true; no optional to copy in
    /// the path tracer's inner loop).
    bool sample(const Vec3& p, Vec2 u, LightSample& out) const;

    /// Whether hits on `object` are area lights that sample() can choose (for MIS).
    bool is_sampled_emitter(uint32_t object) const {
        return object < m_first_triangle.size() && m_first_triangle[object] >= 0;
    }
    /// The solid-angle pdf with which sample() from p would produce the point `light_point`
    /// (front normal `light_normal`) on triangle `primitive` of `object`; 0 if not sampled.
    float pdf(uint32_t object, uint32_t primitive, const Vec3& p, const Vec3& light_point,
              const Vec3& light_normal) const;

private:
    struct Triangle {
        Vec3 p0, e1, e2;  ///< p0 and the edges p1 - p0, p2 - p0
        Vec3 normal;      ///< unit, front side
        float area;
        float pdf_area;  ///< choice probability / area: the density per unit area
        Color le;
    };
    struct DeltaLight {
        /// Position or unit direction, spot axis and cut-off, as the rasterizer sees them.
        shading::PreparedLight light;
        Color intensity;  ///< I (point, spot) or E (directional)
    };

    std::vector<Triangle> m_triangles;
    size_t m_triangle_count = 0;  ///< m_triangles.size(), kept for the hot loop
    std::vector<DeltaLight> m_deltas;
    std::vector<int64_t> m_first_triangle;  ///< per object: index of its first triangle, or -1
    /// Cumulative selection probabilities: triangles first, then delta lights; back() = 1.
    std::vector<float> m_cdf;
    std::vector<float> m_probability;      ///< per entry of m_cdf
    std::vector<float> m_inv_probability;  ///< 1 / m_probability (0 where that is 0)
};

// Inline: called once per path vertex, in the path tracer's hot loop.
inline bool LightSampler::sample(const Vec3& p, Vec2 u, LightSample& s) const {
    if (m_cdf.empty()) return false;
    // The light is chosen with u.x, which is then stretched back to [0, 1) inside the chosen
    // entry's interval: one stratified 2D sample stays stratified over all emitters together
    // (a quad's two triangles are not sampled independently). The entry is the number of
    // cumulative probabilities <= u.x: counted without branches for a few lights.
    // (The last entry is 1 > u.x, so it is never counted.)
    const size_t n = m_cdf.size();
    size_t i = 0;
    if (n <= 4) {
        if (n > 1) i += m_cdf[0] <= u.x ? 1 : 0;
        if (n > 2) i += m_cdf[1] <= u.x ? 1 : 0;
        if (n > 3) i += m_cdf[2] <= u.x ? 1 : 0;
    } else {
        i = static_cast<size_t>(std::upper_bound(m_cdf.begin(), m_cdf.end(), u.x) - m_cdf.begin());
        i = std::min(i, n - 1);
    }
    float p_select = m_probability[i];
    if (!(p_select > 0.0f)) return false;
    float lo = i > 0 ? m_cdf[i - 1] : 0.0f;
    u.x = std::clamp((u.x - lo) * m_inv_probability[i], 0.0f, 0x1.fffffep-1f);
    if (i < m_triangle_count) {
        const Triangle& tri = m_triangles[i];
        Vec2 b = square_to_uniform_triangle(u);
        Vec3 point = tri.p0 + b.x * tri.e1 + b.y * tri.e2;
        Vec3 d = point - p;
        float dist2 = glm::dot(d, d);
        if (!(dist2 > 0.0f)) return false;
        float inv_distance = 1.0f / std::sqrt(dist2);
        Vec3 wi = d * inv_distance;
        float cos_light = -glm::dot(wi, tri.normal);
        if (cos_light <= 0.0f) return false;  // the back side emits nothing
        s.wi = wi;
        s.distance = dist2 * inv_distance;
        s.li = tri.le;
        // Area density to solid angle: d^2 / cos.
        s.pdf = tri.pdf_area * dist2 / cos_light;
        s.delta = false;
        s.point = point;
        s.normal = tri.normal;
        return true;
    }
    const DeltaLight& d = m_deltas[i - m_triangle_count];
    shading::DeltaIncidence in;
    if (!shading::delta_incidence(d.light, d.intensity, p, in)) return false;
    s.delta = true;
    s.pdf = p_select;
    s.normal = Vec3(0.0f);
    s.wi = in.wi;
    s.distance = in.distance;
    s.li = in.irradiance;
    s.point = in.point;
    return true;
}

}  // namespace illum::trace
