// The render-ready scene of the ray tracers: Embree 3 geometry built once from a scene::Scene
// (Tungsten's Scene -> TraceableScene), and the camera rays.
//
// API stability: the Whitted ray tracer and the path tracer both build on this header.
// Additions are fine; any change to an existing declaration is announced here first.
//
// Geometry:
//   - Every object becomes a world-space triangle mesh (object transforms applied: positions by
//     world_from_object, normals by its inverse transpose and renormalised, uvs copied), except
//   - objects whose shape is Sphere, which are Embree user geometry intersected exactly (the
//     ray-quadric equation solved in object space, so scaled and rotated spheres are exact
//     ellipsoids). The ray tracer's sphere is therefore exact, while the rasterizer draws the
//     tessellated mesh (scene::Object::mesh) of the same object; silhouettes differ by the
//     tessellation error. The world mesh of a sphere object is still built and exposed (for
//     whoever wants triangles, e.g. sampling), but intersect() never reports it.
//   - Embree's geometry ID of an object is its index in scene.objects; objects with no
//     triangles (and no sphere) have no geometry.
//   - Watertightness: Embree's fast triangle test (Moller-Trumbore) alone lets rays aimed at
//     a shared edge slip between the two triangles now and then; Embree's robust mode
//     (Pluecker tests) closes the gaps at 14-16 % of the path tracer's speed. Instead each
//     triangle is handed to Embree enlarged about its centroid by triangle_expansion of its
//     size, so that neighbours overlap by a sliver: no ray slips through an edge
//     (TraceScene.RaysAimedAtEdgesOfAClosedBoxNeverSlipThrough), and silhouettes grow by that
//     fraction (a few millionths: far below a pixel). Embree's barycentrics refer to the
//     enlarged triangle; original_barycentrics maps them back (SurfaceHit's are the original
//     triangle's). Embree's vertex buffer then holds three vertices per triangle.
//
// Thread safety: intersect(), occluded() and their packet forms may be called concurrently from
// any number of threads (rtcIntersect1 / rtcOccluded1 / rtcIntersect8 / rtcOccluded8 on a
// committed scene); construction is not concurrent.
#pragma once

#include "core/math.h"
#include "core/ray.h"
#include "scene/camera.h"
#include "scene/scene.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

// Embree's opaque handle, so that users of this header need not include Embree.
typedef struct RTCSceneTy* RTCScene;

namespace illum::trace {

/// An error reported by Embree (through the device's error callback, or a failed device
/// creation), turned into an exception: the library never aborts.
class EmbreeError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The closest surface a ray hits.
struct SurfaceHit {
    float t = 0.0f;          ///< ray parameter of the hit (a distance for unit directions)
    uint32_t object = 0;     ///< index into Scene::objects
    uint32_t primitive = 0;  ///< triangle index in the object's mesh; 0 for an analytic sphere
    /// Weights of the triangle's three vertices (sum 1) at the hit; (0, 0, 0) for a sphere.
    Vec3 barycentric{0.0f};
    Vec3 position{0.0f};  ///< world space, interpolated from the vertices (not origin + t d)
    /// Unit geometric normal on the FRONT side: counter-clockwise winding as seen from the front
    /// (as GL_CCW) for triangles, outward for spheres. Not flipped towards the ray.
    Vec3 geometric_normal{0.0f, 0.0f, 1.0f};
    /// Unit shading normal: the interpolated (then renormalised) vertex normals, or the
    /// geometric normal where the mesh has none; the analytic normal for spheres. On the front
    /// side as given by the mesh; not flipped towards the ray.
    Vec3 shading_normal{0.0f, 0.0f, 1.0f};
    /// Texture coordinate: interpolated vertex uvs ((0, 0) without uvs); for spheres the
    /// (s, t) of scene::make_sphere: s = longitude / 2 pi from +z towards +x, t = 0 at the -y
    /// pole to 1 at +y (in object space).
    Vec2 uv{0.0f};
    /// The ray arrives on the front side: dot(direction, geometric_normal) < 0.
    bool front_face = true;
    uint32_t material = 0;  ///< index into Scene::materials
};

/// One object's geometry in world space, read-only (for area-light sampling of emissive
/// triangles). normals: one per position (unit), or empty; uvs: one per position, or empty.
struct WorldMesh {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;
    std::vector<Vec2> uvs;
    std::vector<uint32_t> indices;  ///< three per triangle, the scene mesh's order and winding

    size_t triangle_count() const { return indices.size() / 3; }
};

/// An infinite plane: object space's y = 0 placed by world_from_object, intersected exactly
/// (Embree user geometry), at any distance.
struct WorldPlane {
    Vec3 origin{0.0f};              ///< world_from_object's translation: a point of the plane
    Vec3 normal{0.0f, 1.0f, 0.0f};  ///< unit, world space: the +y side is the front
    Mat4 object_from_world{1.0f};   ///< for the texture coordinates
};

/// An analytic sphere: the object's sphere of `radius` about its object-space origin, placed by
/// world_from_object (which may scale it into an ellipsoid).
struct WorldSphere {
    Mat4 world_from_object{1.0f};
    Mat4 object_from_world{1.0f};
    float radius = 1.0f;
};

/// How much each triangle is enlarged about its centroid in Embree's copy (see the header).
inline constexpr float triangle_expansion = 0x1p-18f;

/// Embree's barycentric (u, v) of a hit on an enlarged triangle as the original triangle's:
/// with the corners c + (1 + s)(p_k - c), a point's weights are b_k = (1 + s) b'_k - s / 3.
inline Vec2 original_barycentrics(float u, float v) {
    constexpr float scale = 1.0f + triangle_expansion;
    constexpr float shift = triangle_expansion / 3.0f;
    return {scale * u - shift, scale * v - shift};
}

/// Which surfaces block an occlusion (shadow) ray.
enum class Occluders {
    All,  ///< every surface
    /// Only surfaces whose material's transmission is zero in every channel: transmissive
    /// (glass) surfaces let shadow rays pass unchanged. This is the Whitted ray tracer's shadow
    /// rule, as POV-Ray's for a filter colour of (1, 1, 1) (../shared/scenes/whitted.json).
    Opaque,
};

/// Which texture coordinates intersect() computes (an addition for the ray tracers' hot path).
enum class HitUv {
    Always,  ///< SurfaceHit::uv as documented, for every hit
    /// Only where the object's material has a loaded texture map (Material::texture); (0, 0)
    /// elsewhere. Saves a sphere hit's atan2 and acos where nothing reads its uv.
    TexturedOnly,
};

/// The Embree ray mask (RTCRay::mask) that selects `occluders` in an occlusion query: the
/// shadow rule travels in the ray, so rtcOccluded1/8 called directly on rtc_scene() (as
/// benchmarks do) obeys it too. Intersection queries use Occluders::All's mask (0xFFFFFFFF).
unsigned rtc_ray_mask(Occluders occluders);

struct TraceSceneOptions {
    /// Embree device configuration string (rtcNewDevice), e.g. "threads=2"; empty = defaults.
    std::string device_config;
};

/// Embree's device and scene for one scene::Scene, with the world-space geometry.
///
/// Lifetime: keeps `scene` by reference. The Scene must outlive the TraceScene and must not be
/// changed while it exists (materials, textures and lights are read from it while rendering).
/// Non-copyable, movable (moving keeps every pointer that Embree holds valid).
class TraceScene {
public:
    /// Builds the geometry and commits the Embree scene. Throws EmbreeError for an Embree
    /// failure (device creation, a bad device_config, out of memory) and std::invalid_argument
    /// for invalid geometry (an index out of range, an index count that is not a multiple of 3,
    /// a material index out of range, a non-positive sphere radius).
    explicit TraceScene(const scene::Scene& scene, const TraceSceneOptions& options = {});
    ~TraceScene();
    TraceScene(TraceScene&&) noexcept;
    TraceScene& operator=(TraceScene&&) noexcept;
    TraceScene(const TraceScene&) = delete;
    TraceScene& operator=(const TraceScene&) = delete;

    const scene::Scene& scene() const;

    /// The closest hit with t in [ray.tmin, ray.tmax], or nothing.
    std::optional<SurfaceHit> intersect(const Ray& ray) const;
    /// The same, computing uv as `uv` says (intersect(ray) is intersect(ray, HitUv::Always)).
    std::optional<SurfaceHit> intersect(const Ray& ray, HitUv uv) const;
    /// True when some surface (of the given kind) lies on the ray with t in [tmin, tmax].
    bool occluded(const Ray& ray, Occluders occluders = Occluders::All) const;

    /// Packets (additions, for coherent rays such as camera rays and their shadow rays):
    /// rays[0..count) (count <= 8, else std::invalid_argument) traced together by Embree's
    /// rtcIntersect8 / rtcOccluded8 with the coherent-ray hint. hits[i] and occluded[i] are
    /// what intersect(rays[i], uv) and occluded(rays[i], occluders) give: the same
    /// intersection tests, vectorised over the rays, and the same SurfaceHit post-processing.
    void intersect8(const Ray* rays, int count, std::optional<SurfaceHit>* hits,
                    HitUv uv = HitUv::Always) const;
    void occluded8(const Ray* rays, int count, bool* occluded,
                   Occluders occluders = Occluders::All) const;

    size_t object_count() const;
    /// Object `object`'s world-space triangles (for sphere objects: the tessellated mesh, which
    /// intersect() does not use).
    const WorldMesh& mesh(size_t object) const;
    /// The analytic sphere of a Sphere object, or nullptr for other objects.
    const WorldSphere* sphere(size_t object) const;
    /// The infinite plane of a Plane object with `infinite`, or nullptr for other objects.
    const WorldPlane* plane(size_t object) const;
    /// Whether the object's material is transmissive (transmission > 0 in some channel).
    bool transmissive(size_t object) const;

    /// The committed Embree scene, for benchmarks that call Embree directly.
    RTCScene rtc_scene() const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

/// The camera's rays for one image size, with everything per-frame computed once (the same
/// rays as primary_ray, which builds one of these per call).
class CameraRays {
public:
    CameraRays(const scene::Camera& camera, int width, int height);
    /// The ray through film_point (pixels, (x + 0.5, y + 0.5) = centre of pixel (x, y)).
    Ray ray(Vec2 film_point) const;

private:
    Mat4 m_world_from_view{1.0f};
    float m_inv_width = 1.0f, m_inv_height = 1.0f;
    float m_m00 = 1.0f, m_m11 = 1.0f, m_m30 = 0.0f, m_m31 = 0.0f;  ///< clip_from_view entries
    float m_near = 0.1f, m_far = 100.0f;
    bool m_orthographic = false;
    Vec3 m_ortho_direction{0.0f, 0.0f, -1.0f};
    Vec3 m_eye{0.0f};
};

/// The camera ray through `film_point` (in pixels: (x + 0.5, y + 0.5) is the centre of pixel
/// (x, y), row 0 at the top) of a width x height image, exactly the inverse of the rasterizer's
/// projection (gluLookAt, gluPerspective / glOrtho, OpenGL's viewport mapping): perspective
/// rays start at the eye, orthographic ones on the view plane through the eye. Unit direction;
/// tmin and tmax are the near and far planes along the ray, so the ray sees what the
/// rasterizer's clipped view volume holds.
Ray primary_ray(const scene::Camera& camera, int width, int height, Vec2 film_point);

}  // namespace illum::trace
