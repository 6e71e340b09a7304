#include "trace/lights.h"

#include "core/warp.h"
#include "shading/bsdf.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace illum::trace {

namespace {

float bounding_radius(const TraceScene& ts) {
    Vec3 lo(std::numeric_limits<float>::infinity());
    Vec3 hi(-std::numeric_limits<float>::infinity());
    for (size_t o = 0; o < ts.object_count(); ++o) {
        if (ts.plane(o) != nullptr) continue;  // infinite: its stand-in square is not the scene
        for (const Vec3& p : ts.mesh(o).positions) {
            if (!is_finite(p)) continue;
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
    }
    if (!(lo.x <= hi.x)) return 1.0f;
    return std::max(1e-3f, 0.5f * glm::length(hi - lo));
}

}  // namespace

LightSampler::LightSampler(const TraceScene& ts) {
    const scene::Scene& scene = ts.scene();
    std::vector<float> power;
    m_first_triangle.assign(ts.object_count(), -1);
    for (size_t o = 0; o < ts.object_count(); ++o) {
        const scene::Object& object = scene.objects[o];
        const scene::Material& m = scene.materials[object.material];
        Color le = glm::max(m.emission, Color(0.0f));
        if (!(shading::channel_mean(le) > 0.0f) || !is_finite(le)) continue;
        // Analytic spheres and infinite planes: found by BSDF sampling only.
        if (ts.sphere(o) != nullptr || ts.plane(o) != nullptr) continue;
        const WorldMesh& mesh = ts.mesh(o);
        if (mesh.triangle_count() == 0) continue;
        m_first_triangle[o] = static_cast<int64_t>(m_triangles.size());
        for (size_t t = 0; t < mesh.triangle_count(); ++t) {
            Vec3 p0 = mesh.positions[mesh.indices[3 * t]];
            Vec3 p1 = mesh.positions[mesh.indices[3 * t + 1]];
            Vec3 p2 = mesh.positions[mesh.indices[3 * t + 2]];
            Triangle tri;
            tri.pdf_area = 0.0f;  // set with the choice probabilities below
            tri.p0 = p0;
            tri.e1 = p1 - p0;
            tri.e2 = p2 - p0;
            Vec3 c = glm::cross(tri.e1, tri.e2);
            float len = glm::length(c);
            tri.area = 0.5f * len;
            bool ok = std::isfinite(len) && len > 0.0f;
            tri.normal = ok ? c / len : Vec3(0.0f, 0.0f, 1.0f);
            if (!ok) tri.area = 0.0f;
            tri.le = le;
            m_triangles.push_back(tri);
            // Power of a one-sided Lambertian emitter: pi * area * Le.
            power.push_back(pi * tri.area * shading::channel_mean(le));
        }
    }
    float radius = bounding_radius(ts);
    for (const scene::Light& light : scene.lights) {
        Color intensity = shading::delta_light_intensity(light);
        if (!(shading::channel_mean(intensity) > 0.0f) || !is_finite(intensity)) continue;
        if (light.is_directional() && !(glm::length(Vec3(light.position)) > 0.0f)) continue;
        DeltaLight d{shading::prepare_light(light), intensity};
        if (!is_finite(d.light.position)) continue;
        m_deltas.push_back(d);
        power.push_back(
            shading::delta_light_power(d.light, shading::channel_mean(intensity), radius));
    }
    double total = 0.0;
    for (float p : power) total += p;
    if (!(total > 0.0)) {
        m_triangles.clear();
        m_deltas.clear();
        m_first_triangle.assign(ts.object_count(), -1);
        return;
    }
    m_cdf.resize(power.size());
    m_probability.resize(power.size());
    m_inv_probability.resize(power.size());
    double running = 0.0;
    for (size_t i = 0; i < power.size(); ++i) {
        m_probability[i] = static_cast<float>(power[i] / total);
        m_inv_probability[i] = m_probability[i] > 0.0f ? 1.0f / m_probability[i] : 0.0f;
        if (i < m_triangles.size()) {
            Triangle& tri = m_triangles[i];
            tri.pdf_area = tri.area > 0.0f ? m_probability[i] / tri.area : 0.0f;
        }
        running += power[i];
        m_cdf[i] = static_cast<float>(running / total);
    }
    m_cdf.back() = 1.0f;
    m_triangle_count = m_triangles.size();
}

float LightSampler::pdf(uint32_t object, uint32_t primitive, const Vec3& p, const Vec3& light_point,
                        const Vec3& light_normal) const {
    if (!is_sampled_emitter(object)) return 0.0f;
    size_t i = static_cast<size_t>(m_first_triangle[object]) + primitive;
    if (i >= m_triangles.size()) return 0.0f;
    const Triangle& tri = m_triangles[i];
    Vec3 d = light_point - p;
    float dist2 = glm::dot(d, d);
    float cos_light = std::abs(glm::dot(d, light_normal)) / std::sqrt(dist2);
    if (!(cos_light > 0.0f) || !(tri.area > 0.0f)) return 0.0f;
    return tri.pdf_area * dist2 / cos_light;
}

}  // namespace illum::trace
