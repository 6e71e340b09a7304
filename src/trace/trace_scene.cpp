#include "trace/trace_scene.h"

#include "core/error.h"
#include "trace/embree_rays.h"

#include <embree3/rtcore.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <new>

namespace illum::trace {

namespace {

/// Errors reported by the device callback, collected until the caller checks them. The callback
/// runs inside Embree's C code, so it must not throw; the constructor throws instead.
struct ErrorState {
    std::mutex mutex;
    std::string message;  ///< the first error since the last check; empty = none
};

void on_embree_error(void* user, RTCError code, const char* str) {
    auto* state = static_cast<ErrorState*>(user);
    std::lock_guard lock(state->mutex);
    if (state->message.empty()) {
        state->message = fmt::format("Embree error {}: {}", static_cast<int>(code),
                                     str != nullptr ? str : "(no message)");
    }
}

/// The shadow rule travels in the ray's mask (Embree passes it to the callbacks unchanged), so
/// that the callbacks need no extended context and any rtcOccluded call obeys it.
constexpr unsigned mask_all = 0xFFFFFFFFu;
constexpr unsigned mask_opaque = 0xFFFFFFFEu;  ///< Occluders::Opaque; non-zero in every
                                               ///< geometry's mask (0xFFFFFFFF)

/// Per-sphere data that Embree's callbacks read through the geometry's user pointer.
struct SphereGeometry {
    WorldSphere sphere;
    Mat3 normal_from_object{1.0f};
    glm::dmat3 object_from_world_linear{1.0};  ///< inverse of world_from_object's 3x3 part
    DVec3 center{0.0};                         ///< world_from_object's translation
    /// world_from_object is a pure translation (its and its inverse's 3x3 parts exactly the
    /// identity): object space is world space minus `center`, with no matrix products (the
    /// products with the identity would give the same values).
    bool translation_only = false;
    bool transmissive = false;
    unsigned geom_id = 0;
};

/// Lane i of a user geometry's ray packet (Embree's SOA layout): its origin and direction.
Vec3 lane_origin(RTCRayN* rays, unsigned n, unsigned i) {
    return {RTCRayN_org_x(rays, n, i), RTCRayN_org_y(rays, n, i), RTCRayN_org_z(rays, n, i)};
}
Vec3 lane_direction(RTCRayN* rays, unsigned n, unsigned i) {
    return {RTCRayN_dir_x(rays, n, i), RTCRayN_dir_y(rays, n, i), RTCRayN_dir_z(rays, n, i)};
}

/// Records lane i's hit on an analytic primitive (no barycentrics; the normal is computed in
/// surface_hit, or given).
void record_user_hit(const RTCIntersectFunctionNArguments* args, RTCHitN* hits, unsigned i,
                     unsigned geom_id, const Vec3& normal) {
    const unsigned n = args->N;
    RTCHitN_geomID(hits, n, i) = geom_id;
    RTCHitN_primID(hits, n, i) = args->primID;
    RTCHitN_instID(hits, n, i, 0) = args->context->instID[0];
    RTCHitN_u(hits, n, i) = 0.0f;
    RTCHitN_v(hits, n, i) = 0.0f;
    RTCHitN_Ng_x(hits, n, i) = normal.x;
    RTCHitN_Ng_y(hits, n, i) = normal.y;
    RTCHitN_Ng_z(hits, n, i) = normal.z;
}

void set_bounds(const RTCBoundsFunctionArguments* args, const Vec3& lo, const Vec3& hi) {
    RTCBounds* b = args->bounds_o;
    b->lower_x = lo.x, b->lower_y = lo.y, b->lower_z = lo.z;
    b->upper_x = hi.x, b->upper_y = hi.y, b->upper_z = hi.z;
}

/// Per-plane data that Embree's callbacks read through the geometry's user pointer.
struct PlaneGeometry {
    WorldPlane plane;
    bool transmissive = false;
    unsigned geom_id = 0;
};

/// The t at which o + t d meets the plane (double precision), at any distance; NaN when the
/// ray is parallel to it.
float plane_t(const WorldPlane& p, const Vec3& o, const Vec3& d) {
    const double denom = glm::dot(DVec3(d), DVec3(p.normal));
    if (denom == 0.0) return std::numeric_limits<float>::quiet_NaN();
    return static_cast<float>(glm::dot(DVec3(p.origin) - DVec3(o), DVec3(p.normal)) / denom);
}

/// Half the side of the box Embree is given for an infinite plane. Embree calls the plane's
/// intersection for every ray that enters the box, and the hit may then be at any distance: a
/// ray from within 10^12 units of the plane's origin finds it however close to the horizon.
/// (Larger boxes risk overflowing the builder's surface-area sums.)
constexpr float plane_box_half_size = 1e12f;

void plane_bounds(const RTCBoundsFunctionArguments* args) {
    const auto* g = static_cast<const PlaneGeometry*>(args->geometryUserPtr);
    set_bounds(args, g->plane.origin - Vec3(plane_box_half_size),
               g->plane.origin + Vec3(plane_box_half_size));
}

void plane_intersect(const RTCIntersectFunctionNArguments* args) {
    const auto* g = static_cast<const PlaneGeometry*>(args->geometryUserPtr);
    const unsigned n = args->N;
    RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, n);
    RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, n);
    for (unsigned i = 0; i < n; ++i) {
        if (args->valid[i] == 0) continue;
        const float t = plane_t(g->plane, lane_origin(rays, n, i), lane_direction(rays, n, i));
        float& tfar = RTCRayN_tfar(rays, n, i);
        if (!(t >= RTCRayN_tnear(rays, n, i) && t <= tfar)) continue;
        tfar = t;
        record_user_hit(args, hits, i, g->geom_id, g->plane.normal);
    }
}

void plane_occluded(const RTCOccludedFunctionNArguments* args) {
    const auto* g = static_cast<const PlaneGeometry*>(args->geometryUserPtr);
    const unsigned n = args->N;
    RTCRayN* rays = args->ray;
    for (unsigned i = 0; i < n; ++i) {
        if (args->valid[i] == 0) continue;
        if (g->transmissive && RTCRayN_mask(rays, n, i) == mask_opaque) continue;
        const float t = plane_t(g->plane, lane_origin(rays, n, i), lane_direction(rays, n, i));
        float& tfar = RTCRayN_tfar(rays, n, i);
        if (t >= RTCRayN_tnear(rays, n, i) && t <= tfar)
            tfar = -std::numeric_limits<float>::infinity();  // Embree's "occluded"
    }
}

/// The two roots of |o + t d|^2 = r^2 in object space (double precision, the numerically stable
/// quadratic form: q = -(b + sign(b) sqrt(disc)) / 2, t0 = q / a, t1 = c / q). False when the
/// ray misses.
bool sphere_roots(const SphereGeometry& g, const Vec3& world_o, const Vec3& world_d, double& t0,
                  double& t1) {
    // Object space: o' = A^-1 (o - c), d' = A^-1 d, in double (A = the linear part).
    DVec3 o = DVec3(world_o) - g.center;
    DVec3 d = DVec3(world_d);
    if (!g.translation_only) {
        o = g.object_from_world_linear * o;
        d = g.object_from_world_linear * d;
    }
    double r = g.sphere.radius;
    double a = glm::dot(d, d);
    if (!(a > 0.0)) return false;
    // disc / 4 written as r^2 a - |o x d|^2 ... via the projection: f = o - (o.d / a) d is the
    // closest point to the centre; r^2 - |f|^2 is accurate even for distant origins (Ray
    // Tracing Gems, ch. 7).
    double b = glm::dot(o, d);  // half of the usual b
    DVec3 f = o - (b / a) * d;
    double disc = a * (r * r - glm::dot(f, f));  // (b^2 - a c), the quarter discriminant
    if (disc < 0.0) return false;
    double c = glm::dot(o, o) - r * r;
    double q = -(b + std::copysign(std::sqrt(disc), b));
    if (q == 0.0) {
        t0 = t1 = 0.0;
        return true;
    }
    t0 = q / a;
    t1 = c / q;
    if (t0 > t1) std::swap(t0, t1);
    return true;
}

void sphere_bounds(const RTCBoundsFunctionArguments* args) {
    const auto* g = static_cast<const SphereGeometry*>(args->geometryUserPtr);
    float r = g->sphere.radius;
    Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (int i = 0; i < 8; ++i) {
        Vec3 corner((i & 1) ? r : -r, (i & 2) ? r : -r, (i & 4) ? r : -r);
        Vec3 w = Vec3(g->sphere.world_from_object * Vec4(corner, 1.0f));
        lo = glm::min(lo, w);
        hi = glm::max(hi, w);
    }
    // Widen by a few ulps: the transformed corners are rounded.
    Vec3 pad = 1e-6f * (glm::abs(lo) + glm::abs(hi)) + 1e-30f;
    set_bounds(args, lo - pad, hi + pad);
}

/// Embree calls these with N = 1 (rtcIntersect1 / rtcOccluded1) or the packet width (N = 4, 8,
/// 16: rtcIntersect8 etc.), the rays in SOA layout (an N = 1 "packet" is the RTCRayHit struct);
/// every valid lane is intersected exactly as a single ray.
void sphere_intersect(const RTCIntersectFunctionNArguments* args) {
    const auto* g = static_cast<const SphereGeometry*>(args->geometryUserPtr);
    const unsigned n = args->N;
    RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, n);
    RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, n);
    for (unsigned i = 0; i < n; ++i) {
        if (args->valid[i] == 0) continue;
        double t0 = 0, t1 = 0;
        if (!sphere_roots(*g, lane_origin(rays, n, i), lane_direction(rays, n, i), t0, t1))
            continue;
        const float tnear = RTCRayN_tnear(rays, n, i);
        float& tfar = RTCRayN_tfar(rays, n, i);
        double t = t0;
        if (!(t >= tnear && t <= tfar)) t = t1;
        if (!(t >= tnear && t <= tfar)) continue;
        tfar = static_cast<float>(t);
        record_user_hit(args, hits, i, g->geom_id, Vec3(0.0f));  // the normal: in surface_hit
    }
}

void sphere_occluded(const RTCOccludedFunctionNArguments* args) {
    const auto* g = static_cast<const SphereGeometry*>(args->geometryUserPtr);
    const unsigned n = args->N;
    RTCRayN* rays = args->ray;
    for (unsigned i = 0; i < n; ++i) {
        if (args->valid[i] == 0) continue;
        if (g->transmissive && RTCRayN_mask(rays, n, i) == mask_opaque) continue;
        double t0 = 0, t1 = 0;
        if (!sphere_roots(*g, lane_origin(rays, n, i), lane_direction(rays, n, i), t0, t1))
            continue;
        const float tnear = RTCRayN_tnear(rays, n, i);
        float& tfar = RTCRayN_tfar(rays, n, i);
        bool hit = (t0 >= tnear && t0 <= tfar) || (t1 >= tnear && t1 <= tfar);
        if (hit) tfar = -std::numeric_limits<float>::infinity();  // Embree's "occluded"
    }
}

/// Occlusion filter on transmissive triangle meshes: rejects every hit under Occluders::Opaque.
void transmissive_occlusion_filter(const RTCFilterFunctionNArguments* args) {
    for (unsigned i = 0; i < args->N; ++i) {
        if (RTCRayN_mask(args->ray, args->N, i) == mask_opaque) args->valid[i] = 0;
    }
}

bool is_transmissive(const scene::Material& m) {
    return m.transmission.x > 0.0f || m.transmission.y > 0.0f || m.transmission.z > 0.0f;
}

}  // namespace

struct TraceScene::Impl {
    const scene::Scene* scene = nullptr;
    ErrorState errors;
    RTCDevice device = nullptr;
    RTCScene rtc_scene = nullptr;
    std::vector<WorldMesh> meshes;
    /// One per object; nullptr unless the object is an analytic sphere. unique_ptr: Embree
    /// keeps the address.
    std::vector<std::unique_ptr<SphereGeometry>> spheres;
    std::vector<std::unique_ptr<PlaneGeometry>> planes;  ///< likewise, for infinite planes
    std::vector<uint8_t> transmissive;
    std::vector<uint8_t> textured;  ///< the object's material has a loaded texture map
    /// Per object in Embree as triangles: each triangle's unit geometric normal (empty for
    /// spheres and objects without triangles).
    std::vector<std::vector<Vec3>> triangle_normals;
    std::vector<uint32_t> materials;

    void add_sphere(size_t i, const scene::Object& obj, const Mat4& world_from_object,
                    const Mat3& normal_from_object);
    void add_triangles(size_t i);
    void add_plane(size_t i, const Mat4& world_from_object, const Mat3& normal_from_object);
    /// One analytic primitive (`data`: its geometry, which Embree keeps the address of) as
    /// Embree user geometry with id `id`.
    void add_user_geometry(unsigned id, void* data, RTCBoundsFunction bounds,
                           RTCIntersectFunctionN intersect, RTCOccludedFunctionN occluded,
                           const char* what);

    /// The SurfaceHit of Embree's hit (tfar, geomID, primID, u, v) of `ray`.
    SurfaceHit surface_hit(const Ray& ray, float tfar, unsigned geom_id, unsigned prim_id,
                           float hit_u, float hit_v, HitUv uv) const {
        SurfaceHit h;
        h.t = tfar;
        h.object = geom_id;
        h.material = materials[h.object];
        if (const PlaneGeometry* g = planes[h.object].get()) {
            // The hit projected onto the plane (origin + t d alone carries the error of t).
            const WorldPlane& p = g->plane;
            const Vec3 at = ray.at(h.t);
            h.position = at - glm::dot(at - p.origin, p.normal) * p.normal;
            h.geometric_normal = p.normal;
            h.shading_normal = p.normal;
            if (uv == HitUv::TexturedOnly && textured[h.object] == 0) {
                h.front_face = glm::dot(ray.direction, h.geometric_normal) < 0.0f;
                return h;
            }
            // make_plane's mapping, continued: s = (x + 1) / 2, t = (1 - z) / 2.
            const Vec3 q = Vec3(p.object_from_world * Vec4(h.position, 1.0f));
            h.uv = Vec2((q.x + 1.0f) / 2.0f, (1.0f - q.z) / 2.0f);
        } else if (const SphereGeometry* g = spheres[h.object].get()) {
            // Reproject the hit onto the sphere in object space: accurate to a few ulps, as
            // offset_ray_origin needs (origin + t d alone carries the error of t).
            const WorldSphere& s = g->sphere;
            Vec3 p_obj = Vec3(s.object_from_world * Vec4(ray.at(h.t), 1.0f));
            float len = glm::length(p_obj);
            Vec3 n_obj = len > 0.0f ? p_obj / len : Vec3(0.0f, 1.0f, 0.0f);
            h.position = Vec3(s.world_from_object * Vec4(s.radius * n_obj, 1.0f));
            h.geometric_normal = glm::normalize(g->normal_from_object * n_obj);
            h.shading_normal = h.geometric_normal;
            h.front_face = glm::dot(ray.direction, h.geometric_normal) < 0.0f;
            if (uv == HitUv::TexturedOnly && textured[h.object] == 0) return h;
            // make_sphere: n = (sin(theta) sin(phi), cos(theta), sin(theta) cos(phi)), theta
            // from +y, phi from +z towards +x; s = phi / 2 pi, t = 1 - theta / pi.
            float phi = std::atan2(n_obj.x, n_obj.z);
            if (phi < 0.0f) phi += 2.0f * pi;
            float theta = std::acos(glm::clamp(n_obj.y, -1.0f, 1.0f));
            h.uv = Vec2(phi / (2.0f * pi), 1.0f - theta / pi);
        } else {
            const WorldMesh& m = meshes[h.object];
            h.primitive = prim_id;
            uint32_t i0 = m.indices[3 * h.primitive], i1 = m.indices[3 * h.primitive + 1],
                     i2 = m.indices[3 * h.primitive + 2];
            const Vec3 &p0 = m.positions[i0], &p1 = m.positions[i1], &p2 = m.positions[i2];
            // Embree's float barycentrics carry an error relative to the triangle's size (a
            // 10^4 floor triangle: ~10^-3 near the camera), too much for texture edges and for
            // offset_ray_origin. Recompute them for the one hit triangle in double
            // (Moller-Trumbore) and interpolate: the position is then exact to the rounding of
            // the vertices.
            const Vec2 b = original_barycentrics(hit_u, hit_v);
            double u = b.x, v = b.y;
            {
                DVec3 e1 = DVec3(p1) - DVec3(p0), e2 = DVec3(p2) - DVec3(p0);
                DVec3 d = DVec3(ray.direction);
                DVec3 pvec = glm::cross(d, e2);
                double det = glm::dot(e1, pvec);
                if (det != 0.0 && std::isfinite(det)) {
                    DVec3 tvec = DVec3(ray.origin) - DVec3(p0);
                    DVec3 qvec = glm::cross(tvec, e1);
                    double uu = glm::dot(tvec, pvec) / det, vv = glm::dot(d, qvec) / det;
                    if (std::isfinite(uu) && std::isfinite(vv)) {
                        u = glm::clamp(uu, 0.0, 1.0);
                        v = glm::clamp(vv, 0.0, 1.0 - u);
                    }
                }
                DVec3 pd = DVec3(p0) + u * e1 + v * e2;
                h.position = Vec3(pd);
            }
            h.barycentric =
                Vec3(static_cast<float>(1.0 - u - v), static_cast<float>(u), static_cast<float>(v));
            h.geometric_normal = triangle_normals[h.object][h.primitive];
            h.shading_normal = h.geometric_normal;
            if (!m.normals.empty()) {
                Vec3 ns = h.barycentric.x * m.normals[i0] + h.barycentric.y * m.normals[i1] +
                          h.barycentric.z * m.normals[i2];
                float ns_len = glm::length(ns);
                if (ns_len > 0.0f && std::isfinite(ns_len)) h.shading_normal = ns / ns_len;
            }
            if (!m.uvs.empty()) {
                h.uv = h.barycentric.x * m.uvs[i0] + h.barycentric.y * m.uvs[i1] +
                       h.barycentric.z * m.uvs[i2];
            }
        }
        h.front_face = glm::dot(ray.direction, h.geometric_normal) < 0.0f;
        return h;
    }

    ~Impl() {
        if (rtc_scene != nullptr) rtcReleaseScene(rtc_scene);
        if (device != nullptr) rtcReleaseDevice(device);
    }

    /// Throws the first error the callback recorded, if any.
    void check(const char* what) {
        std::string message;
        {
            std::lock_guard lock(errors.mutex);
            message.swap(errors.message);
        }
        if (message.empty() && device != nullptr) {
            RTCError code = rtcGetDeviceError(device);
            if (code != RTC_ERROR_NONE) {
                message = fmt::format("Embree error {}", static_cast<int>(code));
            }
        }
        if (!message.empty()) throw EmbreeError(fmt::format("{}: {}", what, message));
    }
};

namespace {

/// Refuses an object that would make Embree read out of bounds.
void check_object(const scene::Scene& scene, size_t i) {
    const scene::Object& obj = scene.objects[i];
    const scene::Mesh& mesh = obj.mesh;
    if (obj.material >= scene.materials.size()) {
        throw std::invalid_argument(
            fmt::format("object {} (\"{}\"): material index {} out of range ({} materials)", i,
                        obj.name, obj.material, scene.materials.size()));
    }
    if (mesh.indices.size() % 3 != 0) {
        throw std::invalid_argument(
            fmt::format("object {} (\"{}\"): {} indices, not a multiple of 3", i, obj.name,
                        mesh.indices.size()));
    }
    for (uint32_t idx : mesh.indices) {
        if (idx >= mesh.positions.size()) {
            throw std::invalid_argument(
                fmt::format("object {} (\"{}\"): vertex index {} out of range ({} vertices)", i,
                            obj.name, idx, mesh.positions.size()));
        }
    }
}

/// World-space mesh: positions by M, normals by M^-T and renormalised, as the rasterizer.
WorldMesh world_mesh(const scene::Mesh& mesh, const Mat4& world_from_object,
                     const Mat3& normal_from_object) {
    WorldMesh wm;
    wm.positions.reserve(mesh.positions.size());
    for (const Vec3& p : mesh.positions) {
        wm.positions.push_back(Vec3(world_from_object * Vec4(p, 1.0f)));
    }
    if (mesh.normals.size() == mesh.positions.size()) {
        wm.normals.reserve(mesh.normals.size());
        for (const Vec3& nn : mesh.normals) {
            Vec3 w = normal_from_object * nn;
            float len = glm::length(w);
            wm.normals.push_back(len > 0.0f ? w / len : Vec3(0.0f));
        }
    }
    if (mesh.uvs.size() == mesh.positions.size()) wm.uvs = mesh.uvs;
    wm.indices = mesh.indices;
    return wm;
}

/// Unit geometric normal of each triangle (the winding's front side).
std::vector<Vec3> triangle_normals(const WorldMesh& wm) {
    std::vector<Vec3> normals;
    normals.reserve(wm.triangle_count());
    for (size_t t = 0; t < wm.triangle_count(); ++t) {
        const Vec3& p0 = wm.positions[wm.indices[3 * t]];
        const Vec3& p1 = wm.positions[wm.indices[3 * t + 1]];
        const Vec3& p2 = wm.positions[wm.indices[3 * t + 2]];
        Vec3 ng = glm::cross(p1 - p0, p2 - p0);
        float ng_len = glm::length(ng);
        normals.push_back(ng_len > 0.0f ? ng / ng_len : Vec3(0.0f, 0.0f, 1.0f));
    }
    return normals;
}

}  // namespace

/// Object i, an analytic sphere, as an Embree user geometry with its own intersection.
void TraceScene::Impl::add_sphere(size_t i, const scene::Object& obj, const Mat4& world_from_object,
                                  const Mat3& normal_from_object) {
    if (!(obj.radius > 0.0f) || !std::isfinite(obj.radius)) {
        throw std::invalid_argument(fmt::format(
            "object {} (\"{}\"): sphere radius {} is not positive", i, obj.name, obj.radius));
    }
    auto id = static_cast<unsigned>(i);
    auto g = std::make_unique<SphereGeometry>();
    g->sphere.world_from_object = world_from_object;
    g->sphere.object_from_world = glm::inverse(world_from_object);
    g->sphere.radius = obj.radius;
    g->normal_from_object = normal_from_object;
    g->object_from_world_linear = glm::inverse(glm::dmat3(Mat3(world_from_object)));
    g->center = DVec3(Vec3(world_from_object[3]));
    g->translation_only = Mat3(world_from_object) == Mat3(1.0f) &&
                          Mat3(g->sphere.object_from_world) == Mat3(1.0f) &&
                          g->object_from_world_linear == glm::dmat3(1.0) &&
                          Vec3(g->sphere.object_from_world[3]) == -Vec3(world_from_object[3]);
    g->transmissive = transmissive[i] != 0;
    g->geom_id = id;
    add_user_geometry(id, g.get(), sphere_bounds, sphere_intersect, sphere_occluded,
                      "sphere geometry");
    spheres[i] = std::move(g);
}

void TraceScene::Impl::add_plane(size_t i, const Mat4& world_from_object,
                                 const Mat3& normal_from_object) {
    const unsigned id = static_cast<unsigned>(i);
    auto g = std::make_unique<PlaneGeometry>();
    g->plane.origin = Vec3(world_from_object[3]);
    g->plane.normal = glm::normalize(normal_from_object * Vec3(0.0f, 1.0f, 0.0f));
    g->plane.object_from_world = glm::inverse(world_from_object);
    g->transmissive = transmissive[i] != 0;
    g->geom_id = id;
    add_user_geometry(id, g.get(), plane_bounds, plane_intersect, plane_occluded, "plane geometry");
    planes[i] = std::move(g);
}

void TraceScene::Impl::add_user_geometry(unsigned id, void* data, RTCBoundsFunction bounds,
                                         RTCIntersectFunctionN intersect,
                                         RTCOccludedFunctionN occluded, const char* what) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    check("rtcNewGeometry(user)");
    rtcSetGeometryUserPrimitiveCount(geom, 1);
    rtcSetGeometryUserData(geom, data);
    rtcSetGeometryBoundsFunction(geom, bounds, nullptr);
    rtcSetGeometryIntersectFunction(geom, intersect);
    rtcSetGeometryOccludedFunction(geom, occluded);
    rtcSetGeometryMask(geom, mask_all);
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(rtc_scene, geom, id);
    rtcReleaseGeometry(geom);
    check(what);
}

/// Object i's world mesh as an Embree triangle geometry, three vertices per triangle: each
/// triangle enlarged about its own centroid (the header's watertightness).
void TraceScene::Impl::add_triangles(size_t i) {
    const WorldMesh& wm = meshes[i];
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    check("rtcNewGeometry(triangle)");
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                           RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                           3 * wm.triangle_count()));
    auto* ib = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), wm.triangle_count()));
    if (vb == nullptr || ib == nullptr) {
        rtcReleaseGeometry(geom);
        check("rtcSetNewGeometryBuffer");
        throw EmbreeError("rtcSetNewGeometryBuffer: no buffer");
    }
    for (size_t t = 0; t < wm.triangle_count(); ++t) {
        const Vec3 p[3] = {wm.positions[wm.indices[3 * t]], wm.positions[wm.indices[3 * t + 1]],
                           wm.positions[wm.indices[3 * t + 2]]};
        const Vec3 centroid = (p[0] + p[1] + p[2]) * (1.0f / 3.0f);
        for (size_t k = 0; k < 3; ++k) {
            Vec3 q = centroid + (1.0f + triangle_expansion) * (p[k] - centroid);
            vb[9 * t + 3 * k] = q.x;
            vb[9 * t + 3 * k + 1] = q.y;
            vb[9 * t + 3 * k + 2] = q.z;
            ib[3 * t + k] = static_cast<unsigned>(3 * t + k);
        }
    }
    if (transmissive[i] != 0) {
        rtcSetGeometryOccludedFilterFunction(geom, transmissive_occlusion_filter);
    }
    rtcSetGeometryMask(geom, mask_all);
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(rtc_scene, geom, static_cast<unsigned>(i));
    rtcReleaseGeometry(geom);
    check("triangle geometry");
}

TraceScene::TraceScene(const scene::Scene& scene, const TraceSceneOptions& options) try
    : m_impl(std::make_unique<Impl>()) {
    Impl& im = *m_impl;
    im.scene = &scene;
    im.device =
        rtcNewDevice(options.device_config.empty() ? nullptr : options.device_config.c_str());
    if (im.device == nullptr) {
        RTCError code = rtcGetDeviceError(nullptr);
        throw EmbreeError(fmt::format("cannot create the Embree device (config \"{}\"): error {}",
                                      options.device_config, static_cast<int>(code)));
    }
    // First thing after creation (Embree's minimal.cpp): every later error reaches us.
    rtcSetDeviceErrorFunction(im.device, on_embree_error, &im.errors);
    im.rtc_scene = rtcNewScene(im.device);
    im.check("rtcNewScene");
    rtcSetSceneBuildQuality(im.rtc_scene, RTC_BUILD_QUALITY_HIGH);
    // No RTC_SCENE_FLAG_ROBUST: the triangles are enlarged instead (header, watertightness).

    const size_t n = scene.objects.size();
    im.meshes.resize(n);
    im.spheres.resize(n);
    im.planes.resize(n);
    im.transmissive.assign(n, 0);
    im.textured.assign(n, 0);
    im.triangle_normals.resize(n);
    im.materials.assign(n, 0);
    for (size_t i = 0; i < n; ++i) {
        const scene::Object& obj = scene.objects[i];
        check_object(scene, i);
        im.materials[i] = obj.material;
        im.transmissive[i] = is_transmissive(scene.materials[obj.material]) ? 1 : 0;
        im.textured[i] = scene.materials[obj.material].texture.loaded() ? 1 : 0;
        Mat4 world_from_object = obj.world_from_object();
        Mat3 normal_from_object = glm::transpose(glm::inverse(Mat3(world_from_object)));
        im.meshes[i] = world_mesh(obj.mesh, world_from_object, normal_from_object);
        if (obj.shape == scene::ShapeKind::Sphere) {
            im.add_sphere(i, obj, world_from_object, normal_from_object);
        } else if (obj.shape == scene::ShapeKind::Plane && obj.infinite) {
            im.add_plane(i, world_from_object, normal_from_object);
        } else if (!im.meshes[i].indices.empty()) {
            im.triangle_normals[i] = triangle_normals(im.meshes[i]);
            im.add_triangles(i);
        }
    }
    rtcCommitScene(im.rtc_scene);
    im.check("rtcCommitScene");
} catch (const std::bad_alloc&) {
    // Say what was being built; Impl's destructor has released the Embree scene already.
    size_t triangles = 0;
    for (const scene::Object& o : scene.objects) triangles += o.mesh.triangle_count();
    throw OutOfMemory(
        fmt::format("out of memory while building the Embree scene ({} objects, {} "
                    "triangles)",
                    scene.objects.size(), triangles));
}

TraceScene::~TraceScene() = default;
TraceScene::TraceScene(TraceScene&&) noexcept = default;
TraceScene& TraceScene::operator=(TraceScene&&) noexcept = default;

const scene::Scene& TraceScene::scene() const { return *m_impl->scene; }
size_t TraceScene::object_count() const { return m_impl->meshes.size(); }
const WorldMesh& TraceScene::mesh(size_t object) const { return m_impl->meshes.at(object); }
const WorldPlane* TraceScene::plane(size_t object) const {
    const auto& g = m_impl->planes.at(object);
    return g ? &g->plane : nullptr;
}

const WorldSphere* TraceScene::sphere(size_t object) const {
    const auto& g = m_impl->spheres.at(object);
    return g ? &g->sphere : nullptr;
}
bool TraceScene::transmissive(size_t object) const { return m_impl->transmissive.at(object) != 0; }
RTCScene TraceScene::rtc_scene() const { return m_impl->rtc_scene; }

namespace {}  // namespace

std::optional<SurfaceHit> TraceScene::intersect(const Ray& ray) const {
    return intersect(ray, HitUv::Always);
}

std::optional<SurfaceHit> TraceScene::intersect(const Ray& ray, HitUv uv) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh = to_rtc_hit(ray);
    rtcIntersect1(m_impl->rtc_scene, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    return m_impl->surface_hit(ray, rh.ray.tfar, rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v,
                               uv);
}

void TraceScene::intersect8(const Ray* rays, int count, std::optional<SurfaceHit>* hits,
                            HitUv uv) const {
    if (count <= 0) return;
    if (count > 8) throw std::invalid_argument("TraceScene::intersect8: more than 8 rays");
    alignas(32) RTCRayHit8 rh;
    rtc_intersect8(m_impl->rtc_scene, rays, count, rh);
    for (int i = 0; i < count; ++i) {
        if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
            hits[i].reset();
        } else {
            hits[i] = m_impl->surface_hit(rays[i], rh.ray.tfar[i], rh.hit.geomID[i],
                                          rh.hit.primID[i], rh.hit.u[i], rh.hit.v[i], uv);
        }
    }
}

void TraceScene::occluded8(const Ray* rays, int count, bool* occluded, Occluders occluders) const {
    if (count <= 0) return;
    if (count > 8) throw std::invalid_argument("TraceScene::occluded8: more than 8 rays");
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    const unsigned mask = rtc_ray_mask(occluders);
    alignas(32) int valid[8];
    alignas(32) RTCRay8 r8;
    to_rtc8(rays, count, mask, valid, r8);
    rtcOccluded8(valid, m_impl->rtc_scene, &ctx, &r8);
    for (int i = 0; i < count; ++i) occluded[i] = rtc_occluded(r8.tfar[i]);
}

unsigned rtc_ray_mask(Occluders occluders) {
    return occluders == Occluders::Opaque ? mask_opaque : mask_all;
}

bool TraceScene::occluded(const Ray& ray, Occluders occluders) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r = to_rtc(ray, rtc_ray_mask(occluders));
    rtcOccluded1(m_impl->rtc_scene, &ctx, &r);
    return rtc_occluded(r.tfar);
}

CameraRays::CameraRays(const scene::Camera& camera, int width, int height) {
    float aspect = static_cast<float>(width) / static_cast<float>(height);
    Mat4 clip_from_view = camera.clip_from_view(aspect);
    m_world_from_view = glm::inverse(camera.view_from_world());
    m_inv_width = 1.0f / static_cast<float>(width);
    m_inv_height = 1.0f / static_cast<float>(height);
    m_m00 = clip_from_view[0][0];
    m_m11 = clip_from_view[1][1];
    m_m30 = clip_from_view[3][0];
    m_m31 = clip_from_view[3][1];
    m_near = camera.near;
    m_far = camera.far;
    m_orthographic = camera.projection == scene::Projection::Orthographic;
    m_ortho_direction = glm::normalize(Vec3(m_world_from_view * Vec4(0.0f, 0.0f, -1.0f, 0.0f)));
    m_eye = camera.eye;
}

Ray CameraRays::ray(Vec2 film_point) const {
    // The rasterizer's viewport mapping inverted: fx = (ndc.x / 2 + 1/2) W, fy = (1/2 - ndc.y / 2)
    // H.
    float ndc_x = 2.0f * film_point.x * m_inv_width - 1.0f;
    float ndc_y = 1.0f - 2.0f * film_point.y * m_inv_height;
    Ray ray;
    if (m_orthographic) {
        // glOrtho: ndc = m00 x + m30 (m30 = 0 for the symmetric volume).
        Vec3 pv((ndc_x - m_m30) / m_m00, (ndc_y - m_m31) / m_m11, 0.0f);
        ray.origin = Vec3(m_world_from_view * Vec4(pv, 1.0f));
        ray.direction = m_ortho_direction;
        ray.tmin = m_near;
        ray.tmax = m_far;
        return ray;
    }
    // gluPerspective: ndc.x = m00 x / -z, ndc.y = m11 y / -z; the point at z = -1.
    Vec3 dv(ndc_x / m_m00, ndc_y / m_m11, -1.0f);
    float len_v = glm::length(dv);
    ray.origin = m_eye;
    ray.direction = glm::normalize(Vec3(m_world_from_view * Vec4(dv, 0.0f)));
    // Along the unit direction, the near and far planes (z = -near, -far) lie at near |dv|, far
    // |dv|.
    ray.tmin = m_near * len_v;
    ray.tmax = m_far * len_v;
    return ray;
}

Ray primary_ray(const scene::Camera& camera, int width, int height, Vec2 film_point) {
    return CameraRays(camera, width, height).ray(film_point);
}

}  // namespace illum::trace
