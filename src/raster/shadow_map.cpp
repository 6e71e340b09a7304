#include "raster/shadow_map.h"

#include "raster/pipeline.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace illum::raster {

namespace {

constexpr float infinity = std::numeric_limits<float>::infinity();

/// The most triangle draws (views x shadow-casting triangles) one frame's maps may take:
/// about a minute on two cores; beyond, the render is refused before any is drawn.
constexpr int64_t max_shadow_triangle_draws = int64_t{1} << 31;

/// Rows of the map one task draws.
constexpr int band_rows = 16;

/// Texels a perspective view reaches past its cone (or cube face) on every side, so that the
/// filter's taps about any point inside stay inside the map.
int view_margin(int filter) { return filter + 3; }

/// World -> view space with `forward` as +z (depth), `right` and `up` completing the frame.
Mat4 view_matrix(const Vec3& origin, const Vec3& forward) {
    Vec3 f = glm::normalize(forward);
    Vec3 helper = std::abs(f.y) < 0.9f ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
    Vec3 right = glm::normalize(glm::cross(helper, f));
    Vec3 up = glm::cross(f, right);
    Mat4 m(1.0f);
    for (int c = 0; c < 3; ++c) {
        m[c][0] = right[c];
        m[c][1] = up[c];
        m[c][2] = f[c];
    }
    m[3][0] = -glm::dot(right, origin);
    m[3][1] = -glm::dot(up, origin);
    m[3][2] = -glm::dot(f, origin);
    return m;
}

/// A perspective view from `origin` along `forward` covering |x / z|, |y / z| <= tan_half.
ShadowView perspective_view(const Vec3& origin, const Vec3& forward, float tan_half, float near,
                            int size) {
    Mat4 projection(0.0f);  // (x / t, y / t, z, z)
    projection[0][0] = 1.0f / tan_half;
    projection[1][1] = 1.0f / tan_half;
    projection[2][2] = 1.0f;
    projection[2][3] = 1.0f;
    ShadowView v;
    v.map_from_world = projection * view_matrix(origin, forward);
    v.perspective = true;
    v.near = near;
    v.texel_scale = 2.0f * tan_half / static_cast<float>(size);
    return v;
}

/// The world-space box of the scene's finite objects (every object when all are infinite
/// planes), and of the opaque ones that cast shadows.
struct Bounds {
    Vec3 lo{infinity}, hi{-infinity};
    void add(const Vec3& p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    bool empty() const { return !(lo.x <= hi.x); }
};

Bounds scene_bounds(const scene::Scene& scene, bool include_infinite) {
    Bounds b;
    for (const scene::Object& o : scene.objects) {
        if (o.infinite && !include_infinite) continue;
        Mat4 m = o.world_from_object();
        Vec3 lo{infinity}, hi{-infinity};
        for (const Vec3& p : o.mesh.positions) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        if (!(lo.x <= hi.x)) continue;
        for (int k = 0; k < 8; ++k) {
            Vec3 c((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z);
            Vec3 w(m * Vec4(c, 1.0f));
            if (is_finite(w)) b.add(w);
        }
    }
    return b;
}

bool casts_shadow(const scene::Scene& scene, const scene::Object& o) {
    return scene.materials[o.material].transmission == Color(0.0f);
}

/// One triangle (or a piece of a clipped one) in map coordinates, ready to draw.
struct DepthTriangle {
    float x[3], y[3];  ///< texel units, (0, 0) the corner of texel (0, 0)
    float inv_w[3];    ///< 1 / w, linear in the map
    float d_w[3];      ///< d / w, linear in the map
    int y0, y1;        ///< rows whose centres the triangle's box holds (clamped)
};

/// The clip planes as dot(plane, (x, y, d, w)) >= 0: the sides at twice the map's extent (so
/// that window coordinates stay small) and, for perspective views, w >= near.
struct ClipPlanes {
    std::array<Vec4, 5> plane;
    int count;
};

ClipPlanes clip_planes(const ShadowView& v) {
    return {{{{1, 0, 0, 2}, {-1, 0, 0, 2}, {0, 1, 0, 2}, {0, -1, 0, 2}, {0, 0, 0, 1}}},
            v.perspective ? 5 : 4};
}

void emit_triangle(const Vec4* c, int size, std::vector<DepthTriangle>& out) {
    DepthTriangle t;
    float min_y = infinity, max_y = -infinity;
    for (int k = 0; k < 3; ++k) {
        float inv_w = 1.0f / c[k].w;
        t.x[k] = (c[k].x * inv_w * 0.5f + 0.5f) * static_cast<float>(size);
        t.y[k] = (c[k].y * inv_w * 0.5f + 0.5f) * static_cast<float>(size);
        t.inv_w[k] = inv_w;
        t.d_w[k] = c[k].z * inv_w;
        min_y = std::min(min_y, t.y[k]);
        max_y = std::max(max_y, t.y[k]);
    }
    float area = (t.x[1] - t.x[0]) * (t.y[2] - t.y[0]) - (t.y[1] - t.y[0]) * (t.x[2] - t.x[0]);
    if (!(area != 0.0f) || !std::isfinite(area)) return;
    t.y0 = std::max(0, static_cast<int>(std::ceil(min_y - 0.5f)));
    t.y1 = std::min(size - 1, static_cast<int>(std::floor(max_y - 0.5f)));
    if (t.y0 > t.y1) return;
    out.push_back(t);
}

/// Clips triangle (a, b, c) in (x, y, d, w) space and emits its pieces.
void clip_and_emit(const Vec4& a, const Vec4& b, const Vec4& c, const ClipPlanes& planes,
                   float near, int size, std::vector<DepthTriangle>& out) {
    unsigned all = ~0u, any = 0;
    const Vec4 tri[3] = {a, b, c};
    for (const Vec4& v : tri) {
        if (!is_finite(v)) return;
        unsigned code = 0;
        for (int p = 0; p < planes.count; ++p) {
            float offset = p == 4 ? -near : 0.0f;
            code |= (glm::dot(planes.plane[static_cast<size_t>(p)], v) + offset < 0.0f ? 1u : 0u)
                    << p;
        }
        all &= code;
        any |= code;
    }
    if (all != 0) return;  // wholly outside one plane
    if (any == 0) {
        emit_triangle(tri, size, out);
        return;
    }
    // Sutherland-Hodgman: a triangle clipped by five planes has at most eight corners.
    std::array<Vec4, 9> buf_a{}, buf_b{};
    Vec4 *in = buf_a.data(), *next = buf_b.data();
    int count = 3;
    std::copy(tri, tri + 3, in);
    for (int p = 0; p < planes.count && count > 0; ++p) {
        if (!(any & (1u << p))) continue;
        const Vec4& plane = planes.plane[static_cast<size_t>(p)];
        float offset = p == 4 ? -near : 0.0f;
        int n = 0;
        for (int i = 0; i < count; ++i) {
            const Vec4& va = in[i];
            const Vec4& vb = in[(i + 1) % count];
            float da = glm::dot(plane, va) + offset, db = glm::dot(plane, vb) + offset;
            if (da >= 0.0f) next[n++] = va;
            if ((da >= 0.0f) != (db >= 0.0f)) next[n++] = va + (da / (da - db)) * (vb - va);
        }
        std::swap(in, next);
        count = n;
    }
    for (int i = 1; i + 1 < count; ++i) {
        const Vec4 piece[3] = {in[0], in[i], in[i + 1]};
        emit_triangle(piece, size, out);
    }
}

/// Draws rows [row0, row1] of triangle t into `depth` (size x size): the nearest depth at each
/// texel centre the triangle covers (its edges included).
void draw_rows(const DepthTriangle& t, int row0, int row1, int size, float* depth) {
    float min_x = std::min({t.x[0], t.x[1], t.x[2]}), max_x = std::max({t.x[0], t.x[1], t.x[2]});
    int x0 = std::max(0, static_cast<int>(std::ceil(min_x - 0.5f)));
    int x1 = std::min(size - 1, static_cast<int>(std::floor(max_x - 0.5f)));
    if (x0 > x1) return;
    int y0 = std::max(row0, t.y0), y1 = std::min(row1, t.y1);
    // Edge k opposite vertex k, as a function a x + b y + c, positive inside after orienting.
    float area = (t.x[1] - t.x[0]) * (t.y[2] - t.y[0]) - (t.y[1] - t.y[0]) * (t.x[2] - t.x[0]);
    float sign = area > 0.0f ? 1.0f : -1.0f;
    float inv_area = 1.0f / std::abs(area);
    float ea[3], eb[3], ec[3];
    for (int k = 0; k < 3; ++k) {
        int i = (k + 1) % 3, j = (k + 2) % 3;
        ea[k] = sign * (t.y[i] - t.y[j]);
        eb[k] = sign * (t.x[j] - t.x[i]);
        ec[k] = sign * (t.x[i] * t.y[j] - t.x[j] * t.y[i]);
    }
    // 1 / w and d / w are linear in the map: their planes, from the weights e_k / |area|.
    float iw_a = 0.0f, iw_b = 0.0f, iw_c = 0.0f, dw_a = 0.0f, dw_b = 0.0f, dw_c = 0.0f;
    for (int k = 0; k < 3; ++k) {
        float iw = t.inv_w[k] * inv_area, dw = t.d_w[k] * inv_area;
        iw_a += ea[k] * iw;
        iw_b += eb[k] * iw;
        iw_c += ec[k] * iw;
        dw_a += ea[k] * dw;
        dw_b += eb[k] * dw;
        dw_c += ec[k] * dw;
    }
    const float px0 = static_cast<float>(x0) + 0.5f;
    for (int y = y0; y <= y1; ++y) {
        float py = static_cast<float>(y) + 0.5f;
        float* row = depth + static_cast<size_t>(y) * static_cast<size_t>(size);
        float e0 = ea[0] * px0 + eb[0] * py + ec[0];
        float e1 = ea[1] * px0 + eb[1] * py + ec[1];
        float e2 = ea[2] * px0 + eb[2] * py + ec[2];
        float iw = iw_a * px0 + iw_b * py + iw_c;
        float dw = dw_a * px0 + dw_b * py + dw_c;
        for (int x = x0; x <= x1; ++x) {
            if (e0 >= 0.0f && e1 >= 0.0f && e2 >= 0.0f) {
                float d = dw / iw;
                if (d < row[x]) row[x] = d;
            }
            e0 += ea[0];
            e1 += ea[1];
            e2 += ea[2];
            iw += iw_a;
            dw += dw_a;
        }
    }
}

}  // namespace

ShadowMaps ShadowMaps::plan(const scene::Scene& scene,
                            std::span<const shading::PreparedLight> lights) {
    ShadowMaps maps;
    maps.m_size = scene.render.shadow_map_size;
    maps.m_filter = scene.render.shadow_filter;
    const int size = maps.m_size;
    const float margin =
        2.0f * static_cast<float>(view_margin(maps.m_filter)) / static_cast<float>(size);
    // A cube face's half-angle tangent with the margin: 1 / (1 - margin) >= 1.
    const float cube_tan = 1.0f / std::max(0.25f, 1.0f - margin);
    Bounds fit = scene_bounds(scene, false);
    if (fit.empty()) fit = scene_bounds(scene, true);
    const Vec3 centre = fit.empty() ? Vec3(0.0f) : 0.5f * (fit.lo + fit.hi);
    const float radius = fit.empty() ? 1.0f : std::max(1e-6f, 0.5f * glm::length(fit.hi - fit.lo));

    int64_t view_count = 0;
    for (const shading::PreparedLight& light : lights) {
        LightShadow s;
        s.first_view = static_cast<int>(maps.m_views.size());
        s.directional = light.directional;
        s.position = light.position;
        const bool casts = light.diffuse != Color(0.0f) || light.specular != Color(0.0f);
        if (!casts) {
            maps.m_lights.push_back(s);
            continue;
        }
        // Nothing nearer than this to a point or spot light casts a shadow.
        const float near = 1e-4f * std::max(radius, glm::length(light.position - centre));
        if (light.directional) {
            // Orthographic along -l over the box's bounding sphere (any light direction).
            Vec3 forward = -light.position;
            ShadowView v;
            Mat4 projection(1.0f);  // (x / R, y / R, z, 1)
            projection[0][0] = 1.0f / radius;
            projection[1][1] = 1.0f / radius;
            v.map_from_world =
                projection * view_matrix(centre - forward * (2.0f * radius), forward);
            v.perspective = false;
            v.texel_scale = 2.0f * radius / static_cast<float>(size);
            maps.m_views.push_back(v);
        } else if (light.spot && std::acos(std::clamp(light.cos_cutoff, -1.0f, 1.0f)) <=
                                     radians(max_single_view_cutoff) + 1e-6f) {
            float tan_cone = std::tan(std::acos(std::clamp(light.cos_cutoff, -1.0f, 1.0f)));
            float tan_half = std::max(tan_cone, 1e-3f) / std::max(0.25f, 1.0f - margin);
            maps.m_views.push_back(
                perspective_view(light.position, light.spot_direction, tan_half, near, size));
        } else {
            static const Vec3 axes[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                         {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
            for (const Vec3& axis : axes) {
                maps.m_views.push_back(
                    perspective_view(light.position, axis, cube_tan, near, size));
            }
        }
        s.view_count = static_cast<int>(maps.m_views.size()) - s.first_view;
        view_count += s.view_count;
        maps.m_lights.push_back(s);
    }
    // Every view draws every caster: bounded before any is drawn, as the memory is.
    int64_t casters = 0;
    for (const scene::Object& o : scene.objects) {
        if (casts_shadow(scene, o)) casters += static_cast<int64_t>(o.mesh.triangle_count());
    }
    if (view_count > 0 && casters > max_shadow_triangle_draws / view_count) {
        throw std::invalid_argument(
            "render.shadows: " + std::to_string(view_count) + " shadow views of " +
            std::to_string(casters) + " shadow-casting triangles are " +
            std::to_string(view_count * casters) + " triangle draws a frame; at most " +
            std::to_string(max_shadow_triangle_draws) +
            " (2^31) are allowed (a point light has 6 views): fewer lights or triangles, or "
            "render.shadows off");
    }
    const int64_t bytes = view_count * int64_t{size} * int64_t{size} * 4;
    if (bytes > max_shadow_map_bytes) {
        throw std::invalid_argument(
            "render.shadow_map_size: " + std::to_string(view_count) + " shadow views of " +
            std::to_string(size) + " x " + std::to_string(size) + " texels take " +
            std::to_string(bytes >> 20) + " MiB; at most " +
            std::to_string(max_shadow_map_bytes >> 20) +
            " MiB are allowed (a point light has 6 views, a directional light or a spot up to " +
            "60 degrees one): lower render.shadow_map_size or turn render.shadows off");
    }
    return maps;
}

void ShadowMaps::draw(const scene::Scene& scene) {
    const size_t texels = static_cast<size_t>(m_size) * static_cast<size_t>(m_size);
    if (m_views.empty()) return;
    // Not initialised here: each band clears its own rows, in parallel (first touch included).
    if (m_capacity < m_views.size() * texels) {
        m_capacity = m_views.size() * texels;
        m_depth.reset(new float[m_capacity]);
    }
    // World-space positions of the casters, once for every view.
    std::vector<Vec3> world;
    struct Caster {
        const scene::Object* object;
        size_t first;  ///< into `world`
    };
    std::vector<Caster> casters;
    for (const scene::Object& o : scene.objects) {
        if (!casts_shadow(scene, o) || o.mesh.triangle_count() == 0) continue;
        casters.push_back({&o, world.size()});
        world.resize(world.size() + o.mesh.vertex_count());
    }
    for (const Caster& c : casters) {
        detail::ObjectTransform transform(*c.object);
        const auto& positions = c.object->mesh.positions;
        tbb::parallel_for(tbb::blocked_range<size_t>(0, positions.size(), 4096),
                          [&](const tbb::blocked_range<size_t>& r) {
                              for (size_t i = r.begin(); i != r.end(); ++i) {
                                  world[c.first + i] = transform.position(positions[i]);
                              }
                          });
    }
    size_t total = 0;
    for (const Caster& c : casters) total += c.object->mesh.triangle_count();
    const size_t n_tasks = std::clamp<size_t>(total / 4096, 1, 64);
    const int n_bands = (m_size + band_rows - 1) / band_rows;

    for (size_t v = 0; v < m_views.size(); ++v) {
        const ShadowView& view = m_views[v];
        const ClipPlanes planes = clip_planes(view);
        // Set-up in tasks over the triangles, each keeping per band the triangles touching it.
        std::vector<std::vector<DepthTriangle>> triangles(n_tasks);
        std::vector<std::vector<std::vector<uint32_t>>> bands(n_tasks);
        tbb::parallel_for(size_t(0), n_tasks, [&](size_t task) {
            std::vector<DepthTriangle>& out = triangles[task];
            auto& binned = bands[task];
            binned.assign(static_cast<size_t>(n_bands), {});
            size_t first = total * task / n_tasks, end = total * (task + 1) / n_tasks;
            size_t base = 0;
            for (const Caster& c : casters) {
                const scene::Mesh& mesh = c.object->mesh;
                size_t count = mesh.triangle_count();
                size_t lo = std::max(first, base), hi = std::min(end, base + count);
                for (size_t t = lo; t < hi; ++t) {
                    const uint32_t* idx = &mesh.indices[3 * (t - base)];
                    Vec4 a = view.map_from_world * Vec4(world[c.first + idx[0]], 1.0f);
                    Vec4 b = view.map_from_world * Vec4(world[c.first + idx[1]], 1.0f);
                    Vec4 d = view.map_from_world * Vec4(world[c.first + idx[2]], 1.0f);
                    size_t before = out.size();
                    clip_and_emit(a, b, d, planes, view.near, m_size, out);
                    for (size_t k = before; k < out.size(); ++k) {
                        for (int band = out[k].y0 / band_rows; band <= out[k].y1 / band_rows;
                             ++band) {
                            binned[static_cast<size_t>(band)].push_back(static_cast<uint32_t>(k));
                        }
                    }
                }
                base += count;
            }
        });
        float* depth = m_depth.get() + v * texels;
        tbb::parallel_for(0, n_bands, [&](int band) {
            int row0 = band * band_rows, row1 = std::min(m_size, row0 + band_rows) - 1;
            std::fill(depth + static_cast<size_t>(row0) * static_cast<size_t>(m_size),
                      depth + static_cast<size_t>(row1 + 1) * static_cast<size_t>(m_size),
                      infinity);
            for (size_t task = 0; task < n_tasks; ++task) {
                for (uint32_t k : bands[task][static_cast<size_t>(band)]) {
                    draw_rows(triangles[task][k], row0, row1, m_size, depth);
                }
            }
        });
    }
}

float ShadowMaps::visibility(size_t light, const Vec3& p, const Vec3& n) const {
    const int v = view_of(light, p);
    if (v < 0) return 1.0f;
    const ShadowView& view = m_views[static_cast<size_t>(v)];
    const Vec4 cp = view.map_from_world * Vec4(p, 1.0f);
    if (view.perspective && !(cp.w > view.near)) return 1.0f;
    const float tau = view.texel_scale * cp.w;  // w = 1 for orthographic views
    const LightShadow& s = m_lights[light];
    const Vec3 to_light = s.directional ? s.position : s.position - p;
    const float offset = shadow_normal_offset_texels(m_filter) * tau;
    const Vec3 q = p + (glm::dot(n, to_light) < 0.0f ? -offset : offset) * n;
    const Vec4 c = view.map_from_world * Vec4(q, 1.0f);
    if (view.perspective && !(c.w > view.near)) return 1.0f;
    const float depth = c.z - shadow_depth_bias_texels * tau;
    const float size = static_cast<float>(m_size);
    // Texel-centre coordinates: texel (i, j) has its centre at (i, j).
    const float sx = (c.x / c.w * 0.5f + 0.5f) * size - 0.5f;
    const float sy = (c.y / c.w * 0.5f + 0.5f) * size - 0.5f;
    if (!std::isfinite(sx) || !std::isfinite(sy)) return 1.0f;
    const float* map = m_depth.get() + static_cast<size_t>(v) * m_size * m_size;
    auto lit = [&](int i, int j) -> float {
        if (i < 0 || j < 0 || i >= m_size || j >= m_size) return 1.0f;
        return depth <= map[static_cast<size_t>(j) * m_size + i] ? 1.0f : 0.0f;
    };
    const float fx0 = std::floor(sx), fy0 = std::floor(sy);
    if (fx0 < -2.0f * size || fx0 > 3.0f * size || fy0 < -2.0f * size || fy0 > 3.0f * size) {
        return 1.0f;  // far outside the map: nothing drawn there
    }
    // The (2r + 1)^2 bilinear taps at i0 - r .. i0 + r (and j) weight the (2r + 2)^2 texels
    // they read separably: 1 - f for the first column (row), f for the last, 1 between.
    const int i0 = static_cast<int>(fx0) - m_filter, j0 = static_cast<int>(fy0) - m_filter;
    const float fx = sx - fx0, fy = sy - fy0;
    const int last = 2 * m_filter + 1;
    float sum = 0.0f;
    for (int r = 0; r <= last; ++r) {
        float row = 0.0f;
        for (int k = 0; k <= last; ++k) {
            float w = k == 0 ? 1.0f - fx : k == last ? fx : 1.0f;
            row += w * lit(i0 + k, j0 + r);
        }
        sum += (r == 0 ? 1.0f - fy : r == last ? fy : 1.0f) * row;
    }
    return sum / static_cast<float>(last * last);
}

}  // namespace illum::raster
