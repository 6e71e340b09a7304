// The Whitted ray tracer (Whitted 1980): the scene's local illumination model with shadow rays,
// perfect mirror reflection and refraction with Fresnel, on Embree (trace_scene.h).
//
// Radiance along a ray with segment number k (the camera ray is segment 1):
//   - k > render.max_depth: black (the path has at most max_depth segments).
//   - the ray misses: image.background.
//   - it hits a surface with material m at p:
//       n = the shading normal turned to face the incoming ray (by the geometric side: a
//           surface hit from behind is lit as its back side with -n, whatever
//           render.two_sided says; Whitted has no culling). m is the back material
//           (scene::back_face_materials) on a surface hit from behind with two_sided on;
//       v = -d (the viewer is the ray's origin: render.local_viewer is not read);
//       local = shading::modulate(model, shading::shade_split_shadowed(...), texel): emission,
//           global ambient and every light's ambient term always; each light's diffuse and
//           specular term only when a shadow ray from p to the light (to infinity for w = 0
//           lights) is unblocked. Shadow rule (TraceScene Occluders::Opaque): only surfaces
//           whose material transmission is zero block shadow rays, so glass casts no shadow
//           (as POV-Ray with filter 1, ../shared/scenes/whitted/whitted.json). The texture is
//           the material's, sampled with its sampler at level of detail 0 (lambda = 0).
//       I = local + R * L(reflected) + T * (F L(reflected) + (1 - F) L(refracted))
//           R = material.reflectivity (a mirror, not tinted by the surface colour);
//           T = material.transmission, F = shading::fresnel_dielectric(cos_i, eta), with
//           eta = ior when the ray enters through the front side and 1 / ior when it leaves
//           (the outside is air, index 1; no nested media, no absorption); under total
//           internal reflection F = 1 and no refracted ray is traced.
//     Reflected and refracted rays start at offset_ray_origin(p, geometric normal, dir) and
//     are segment k + 1; a term whose weight is zero traces no ray.
// Pruning (the cost of a pixel is bounded for every valid scene): each child ray has a weight,
// its factor in the pixel, the product of the R + T F and T (1 - F) factors from the camera
// down to it (WhittedNode::weight). A child within max_depth is not traced, and adds nothing
// (black), when
//   - its weight's largest channel is below WhittedLimits::min_weight (default 1/8192; the
//     rule of POV-Ray's adc_bailout, whose default 1/255 changes the sRGB PNG of
//     examples/whitted by up to 12 steps): what it would add is under 1/8192 of its
//     radiance, for radiance up to 1 under half a step of an 8-bit sRGB PNG even next to black
//     (the sRGB curve's slope there is 12.92: 12.92 x 255 / 8192 = 0.40 of a step); or
//   - its camera sample has already traced WhittedLimits::ray_budget (default 1024) reflected
//     and refracted rays. Weights alone bound nothing: reflectivity and transmission may both
//     be 1, so a hit's two weights can sum to 2 (R + T F + T (1 - F) = R + T), and mirrors
//     facing each other or total internal reflection keep a weight of 1 for max_depth rays.
//     With the budget a camera sample costs at most 1 + ray_budget intersection queries and
//     (1 + ray_budget) x lights shadow queries, whatever max_depth is (64 allowed: the tree
//     could have 2^63 rays). 1024 is 30 times what the costliest sample of examples/whitted
//     traces (33) and 3 times that of three nested glass cubes (reflectivity 0.05,
//     transmission 0.95) at max_depth 64 (343).
//   A hit decides both of its children (reflected first, then refracted) before either is
//   traced, and the tree is walked depth first, reflected subtree first: the budget goes to
//   the same rays in a render (packets) and in `illum explain` (one ray at a time), at any
//   thread count.
// Anti-aliasing: aa x aa samples per pixel on a regular (stratified, unjittered) grid, box
// filtered. Tiles of 16 x 16 pixels run in parallel on oneTBB; every pixel is computed the same
// way whatever the thread count, so the image is identical at any thread count.
// Rays go to Embree as packets of up to 8 (TraceScene::intersect8 / occluded8): the camera rays
// of 4 x 2 pixels (at aa = 1), their shadow rays (one packet per light), the reflected rays of
// those lanes that reflect, the refracted rays, and so on down the tree. Each lane is computed
// as one ray at a time would be, except that Embree's packet kernel may resolve a ray that
// meets an edge shared by two triangles exactly (a tie) to the other triangle: the hit point
// then differs by the rounding of the double-precision barycentrics (in the Whitted scene 78
// pixels along the floor's diagonal differ by at most 1.1e-5 in linear float from one ray at a
// time; the 8-bit PNG is identical). `illum explain` traces one ray at a time.
#pragma once

#include "core/color.h"
#include "core/ray.h"
#include "image/image.h"
#include "scene/scene.h"
#include "shading/illumination.h"
#include "trace/trace_scene.h"

#include <csignal>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace illum::trace {

/// Every ray one render traces, for benchmarks that replay them through Embree directly (the
/// same ray mix). Each task's rays in the order it traced them, tasks in completion order.
struct WhittedRayLog {
    std::vector<Ray> rays;         ///< intersection queries: camera, reflected, refracted rays
    std::vector<Ray> shadow_rays;  ///< occlusion queries, under Occluders::Opaque
};

/// The pruning rule of the header comment.
struct WhittedLimits {
    /// A child ray whose weight's largest channel is below this is not traced; >= 0 (0: only
    /// the budget prunes).
    float min_weight = 1.0f / 8192.0f;
    /// Reflected and refracted rays per camera sample; >= 0.
    int ray_budget = 1024;
};

struct WhittedOptions {
    int threads = 0;  ///< worker threads; 0 = all cores
    int aa = 1;       ///< aa x aa samples per pixel, box-filtered; >= 1
    /// When set, replaced by the render's rays (costs memory: 32 bytes a ray).
    WhittedRayLog* ray_log = nullptr;
    WhittedLimits limits = {};
    /// Polled before every 8 camera samples: once non-zero (a signal handler's flag), the
    /// render returns at once with an incomplete image (WhittedStats::stopped), to be dropped.
    const volatile std::sig_atomic_t* stop = nullptr;
};

/// Ray counts of one render (for rays per second): the rays traced, so a reflected or refracted
/// ray beyond max_depth (black, no query) and a light at the hit point (no shadow query) are
/// not counted.
struct WhittedStats {
    uint64_t camera_rays = 0;     ///< 0 when max_depth < 1
    uint64_t secondary_rays = 0;  ///< reflected and refracted
    uint64_t shadow_rays = 0;
    uint64_t pruned_by_weight = 0;  ///< child rays not traced: weight below min_weight
    uint64_t pruned_by_budget = 0;  ///< child rays not traced: the sample's ray budget spent
    uint64_t max_sample_rays = 0;   ///< the most reflected and refracted rays of one sample
    bool stopped = false;           ///< by WhittedOptions::stop: the image is incomplete

    uint64_t total() const { return camera_rays + secondary_rays + shadow_rays; }
};

/// Renders scene.image.width x height. Builds a TraceScene; throws what its constructor throws
/// and std::invalid_argument for aa < 1 or limits out of range.
image::Image render_whitted(const scene::Scene& scene, const WhittedOptions& options = {},
                            WhittedStats* stats = nullptr);
/// The same on an already built TraceScene (for repeated renders and benchmarks).
image::Image render_whitted(const TraceScene& scene, const WhittedOptions& options = {},
                            WhittedStats* stats = nullptr);

/// One light's part in a Whitted hit.
struct WhittedLight {
    size_t index = 0;
    shading::LightTerm term;  ///< the local model's values before the shadow test
    bool shadow_ray = false;  ///< a shadow ray was traced (the light could contribute)
    bool visible = false;     ///< it was unblocked (false when no ray was needed)
};

/// Why a child ray within max_depth was not traced (the header comment's pruning rule).
enum class WhittedPrune : uint8_t {
    None,
    Weight,  ///< its weight's largest channel is below WhittedLimits::min_weight
    Budget,  ///< its camera sample already traced WhittedLimits::ray_budget child rays
};

/// One ray of the tree that makes a pixel, with everything its colour is made of.
struct WhittedNode {
    int segment = 1;     ///< 1 = camera ray
    std::string kind;    ///< "camera", "reflected" or "refracted"
    Color weight{1.0f};  ///< its factor in the pixel colour (product along the tree)
    Ray ray;
    bool beyond_max_depth = false;             ///< black: the path is longer than render.max_depth
    WhittedPrune pruned = WhittedPrune::None;  ///< not traced (black), and why
    std::optional<SurfaceHit> hit;             ///< nothing: the background
    Vec3 normal{0.0f};                         ///< n, facing the ray
    Vec3 view{0.0f};                           ///< v = -d
    bool textured = false;
    Color texel{1.0f};
    Color emission{0.0f}, global_ambient{0.0f};
    std::vector<WhittedLight> lights;
    Color local{0.0f};  ///< the local model's colour (modulated and, for opengl, clamped)
    Color reflectivity{0.0f}, transmission{0.0f};
    float cos_i = 0.0f;
    float eta = 1.0f;      ///< n_t / n_i of the refraction (transmissive materials)
    float fresnel = 0.0f;  ///< F (1 under total internal reflection)
    bool total_internal_reflection = false;
    Color reflected_weight{0.0f};  ///< R + T F
    Color refracted_weight{0.0f};  ///< T (1 - F)
    int reflected_child = -1;      ///< index into WhittedExplanation::nodes, or -1
    int refracted_child = -1;
    WhittedPrune reflected_pruned = WhittedPrune::None;  ///< the child was not traced: why
    WhittedPrune refracted_pruned = WhittedPrune::None;
    Color reflected{0.0f}, refracted{0.0f};  ///< the children's radiance
    Color radiance{0.0f};                    ///< local + weighted children
};

struct WhittedExplanation {
    int x = 0, y = 0;
    /// The ray tree in depth-first order, nodes[0] the camera ray through the pixel centre;
    /// nodes deeper than `max_explained_segments` are computed but not recorded.
    std::vector<WhittedNode> nodes;
    Color color{0.0f};  ///< nodes[0].radiance: the pixel at aa = 1
    WhittedLimits limits = {};
    /// The whole tree's counts, listed nodes or not: reflected and refracted rays traced, and
    /// child rays pruned by weight and by the budget.
    uint64_t rays = 0, pruned_by_weight = 0, pruned_by_budget = 0;
};

inline constexpr int max_explained_segments = 4;

/// The ray tree of the camera ray through the centre of pixel (x, y) (with aa > 1 a render
/// averages several; this explains the centre one).
WhittedExplanation explain_whitted(const scene::Scene& scene, int x, int y,
                                   const WhittedLimits& limits = {});

/// Its text and JSON reports: report/whitted_report.h.

}  // namespace illum::trace
