#include "trace/path.h"

#include "core/frame.h"
#include "core/ray.h"
#include "image/denoise.h"
#include "scene/limits.h"
#include "shading/bsdf.h"
#include "trace/embree_rays.h"
#include "trace/lights.h"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace illum::trace {

namespace {

constexpr int tile_size = 16;
constexpr int block_width = 4, block_height = 2;  ///< pixels whose camera rays form a packet
constexpr int block_size = block_width * block_height;
static_assert(block_size == 8 && tile_size % block_width == 0 && tile_size % block_height == 0);
/// Dimension pairs per path vertex: light choice and point, BSDF direction, (lobe choice,
/// Russian roulette).
constexpr uint32_t pairs_per_vertex = 3;
constexpr uint32_t camera_pairs = 1;  // the film point inside the pixel

struct Counters {
    uint64_t rays = 0;
    uint64_t shadow_rays = 0;
};

struct ObjectTexture {
    const scene::Texture* texture = nullptr;
    const scene::TextureMap* map = nullptr;
    scene::TextureMatrix matrix;  ///< map's, worked out once
};

inline float power_heuristic(float a, float b) {
    float a2 = a * a;
    float b2 = b * b;
    return a2 + b2 > 0.0f ? a2 / (a2 + b2) : 0.0f;
}

inline float max_channel(const Color& c) { return std::max({c.x, c.y, c.z}); }

/// Per triangle, what the lean hit path needs: the unit front normal, and whether the triangle
/// is large enough that Embree's float barycentrics could misplace the hit by more than
/// offset_ray_origin covers (then TraceScene::intersect's double-precision path is used).
struct TriangleInfo {
    Vec3 normal;
    bool large;
};

/// Triangles longer than this (in scene units) take TraceScene::intersect's exact path.
constexpr float large_triangle = 64.0f;

class Integrator {
public:
    Integrator(const TraceScene& ts, const PathOptions& options)
        : m_ts(ts), m_scene(ts.scene()), m_options(options), m_lights(ts) {
        m_rtc = ts.rtc_scene();
        m_mask_all = rtc_ray_mask(Occluders::All);
        m_triangles.resize(ts.object_count());
        m_meshes.resize(ts.object_count());
        m_object_material.resize(ts.object_count());
        for (size_t o = 0; o < ts.object_count(); ++o) {
            const WorldMesh& m = ts.mesh(o);
            m_meshes[o] = &m;
            m_object_material[o] = m_scene.objects[o].material;
            if (ts.sphere(o) != nullptr || ts.plane(o) != nullptr) continue;  // analytic
            std::vector<TriangleInfo>& info = m_triangles[o];
            info.resize(m.triangle_count());
            for (size_t t = 0; t < m.triangle_count(); ++t) {
                Vec3 p0 = m.positions[m.indices[3 * t]], p1 = m.positions[m.indices[3 * t + 1]],
                     p2 = m.positions[m.indices[3 * t + 2]];
                Vec3 c = glm::cross(p1 - p0, p2 - p0);
                float len = glm::length(c);
                float edge =
                    std::max({glm::length(p1 - p0), glm::length(p2 - p1), glm::length(p0 - p2)});
                info[t].normal = len > 0.0f && std::isfinite(len) ? c / len : Vec3(0, 0, 1);
                info[t].large = !(edge <= large_triangle);
            }
        }
        m_background = m_scene.image.background;
        m_bsdfs.reserve(m_scene.materials.size());
        for (const scene::Material& m : m_scene.materials) {
            m_bsdfs.push_back(shading::bsdf_from_material(m, m_scene.render.model));
            m_emissive.push_back(m.emission.x > 0.0f || m.emission.y > 0.0f ||
                                 m.emission.z > 0.0f || !is_finite(m.emission));
        }
        m_back_materials = scene::back_face_materials(m_scene);
        for (const scene::Material& m : m_back_materials) {
            m_back_bsdfs.push_back(shading::bsdf_from_material(m, m_scene.render.model));
        }
        m_textures.resize(m_scene.objects.size());
        for (size_t o = 0; o < m_scene.objects.size(); ++o) {
            const scene::Object& object = m_scene.objects[o];
            const scene::TextureMap& map = m_scene.materials[object.material].texture;
            bool has_uvs = o < ts.object_count() && !ts.mesh(o).uvs.empty();
            bool analytic =
                o < ts.object_count() && (ts.sphere(o) != nullptr || ts.plane(o) != nullptr);
            if (map.loaded() && (has_uvs || analytic) &&
                static_cast<size_t>(map.index) < m_scene.textures.size()) {
                m_textures[o] = {&m_scene.textures[static_cast<size_t>(map.index)], &map,
                                 map.matrix()};
            }
        }
    }

    /// What a camera ray whose closest hit is `hit` sees emitted there (radiance's first
    /// segment, and SampleFeatures::emission): front faces only, the background on a miss.
    Color seen_emission(const std::optional<SurfaceHit>& hit) const {
        if (!hit) return m_background;
        if (!hit->front_face || !m_emissive[hit->material]) return Color(0.0f);
        return m_scene.materials[hit->material].emission;
    }

    /// The radiance arriving along `ray` (one path), whose closest hit `first_hit` is already
    /// known (intersect8); the sample stream's pairs after the camera's are the path's.
    Color radiance(Ray ray, std::optional<SurfaceHit> first_hit, SampleStream& rng,
                   Counters& counters, SampleFeatures* features = nullptr) const {
        const bool use_light = m_options.strategy != PathStrategy::BsdfOnly;
        const bool use_bsdf_emission = m_options.strategy != PathStrategy::LightOnly;
        const bool mis = m_options.strategy == PathStrategy::Mis;
        Color l(0.0f);
        Color beta(1.0f);
        float eta_scale = 1.0f;
        bool prev_delta = true;  // the camera ray counts as a delta "bounce"
        float prev_pdf = 0.0f;
        Vec3 prev_p(0.0f);
        shading::Bsdf textured;  // a textured hit's BSDF (built once per path, not per vertex)
        bool features_pending = features != nullptr;
        for (int segment = 1;; ++segment) {
            ++counters.rays;
            std::optional<SurfaceHit> hit = segment == 1 ? std::move(first_hit) : intersect(ray);
            if (!hit) {
                l += beta * m_background;
                if (segment == 1 && features != nullptr) features->emission = seen_emission(hit);
                break;
            }
            if (segment == 1 && features != nullptr) {
                features->depth = hit->t;
                features->object = hit->object + 1;
            }
            // A back face scatters as the back material (with two-sided lighting; emission is
            // the front's, from the front side only).
            const scene::Material& material = hit->front_face ? m_scene.materials[hit->material]
                                                              : m_back_materials[hit->material];
            // Emission: front faces only.
            if (hit->front_face && m_emissive[hit->material]) {
                bool sampled = use_light && m_lights.is_sampled_emitter(hit->object);
                if (prev_delta || !sampled) {
                    l += beta * material.emission;
                    if (segment == 1 && features != nullptr)
                        features->emission = seen_emission(hit);
                } else if (use_bsdf_emission) {
                    float w = 1.0f;
                    if (mis) {
                        float light_pdf = m_lights.pdf(hit->object, hit->primitive, prev_p,
                                                       hit->position, hit->geometric_normal);
                        w = power_heuristic(prev_pdf, light_pdf);
                    }
                    l += beta * material.emission * w;
                }
            }
            const bool last = segment >= m_options.max_depth;
            if (last && !features_pending) break;

            uint32_t base = camera_pairs + static_cast<uint32_t>(segment - 1) * pairs_per_vertex;
            const shading::Bsdf* bsdf = &(hit->front_face ? m_bsdfs : m_back_bsdfs)[hit->material];
            if (const ObjectTexture& tex = m_textures[hit->object]; tex.texture != nullptr) {
                Color texel =
                    tex.texture->sample(tex.map->sampler, tex.matrix.apply(hit->uv), 0.0f);
                textured = shading::bsdf_from_material(material, m_scene.render.model, texel);
                bsdf = &textured;
            }
            // The feature buffers see through mirrors and glass: the first vertex that is not
            // purely specular (or the last one) is the one they show.
            if (features_pending && (bsdf->has_continuous() || !bsdf->has_delta() || last)) {
                Vec3 n = hit->shading_normal;
                if (glm::dot(n, ray.direction) > 0.0f) n = -n;
                features->albedo = beta * (bsdf->diffuse.albedo + bsdf->glossy_ks());
                features->normal = n;
                features->position = hit->position;
                features_pending = false;
            }
            if (last || bsdf->is_black()) break;

            const Vec3 ng = hit->geometric_normal;
            Vec3 ns = hit->shading_normal;
            if (glm::dot(ns, ng) < 0.0f) ns = -ns;
            const Frame frame = Frame::from_normal(ns);
            const Vec3 wo_world = -ray.direction;
            const Vec3 wo = frame.to_local(wo_world);
            const float wo_ng = glm::dot(wo_world, ng);
            // Rays leaving on wo's side (light samples, reflections) start here.
            const Vec3 origin_wo_side = offset_ray_origin(hit->position, ng, wo_world);

            // Next-event estimation.
            if (use_light && bsdf->has_continuous()) {
                rng.seek(base);
                Vec2 u_light = rng.next_2d();
                LightSample light_sample;
                if (m_lights.sample(hit->position, u_light, light_sample)) {
                    const LightSample* ls = &light_sample;
                    const Vec3 wi = frame.to_local(ls->wi);
                    // Reflection only, on the geometric side wo is on (no light leaks through
                    // shading normals).
                    if (glm::dot(ls->wi, ng) * wo_ng > 0.0f) {
                        Color f = bsdf->eval(wo, wi);
                        if (f.x > 0.0f || f.y > 0.0f || f.z > 0.0f) {
                            float w = 1.0f;
                            if (!ls->delta && mis) w = power_heuristic(ls->pdf, bsdf->pdf(wo, wi));
                            Color contribution = beta * f * (std::abs(wi.z) * w / ls->pdf) * ls->li;
                            if (max_channel(contribution) > 0.0f &&
                                !shadowed(origin_wo_side, *ls, counters)) {
                                l += contribution;
                            }
                        }
                    }
                }
            }

            // BSDF sampling.
            rng.seek(base + 1);
            Vec2 u_dir = rng.next_2d();
            // The (lobe choice, Russian roulette) pair, drawn only where one of them is read: a
            // BSDF with a single lobe ignores u_lobe (but pbr's lobe reads it to choose its
            // part), and roulette starts after rr_depth. (Pair values are a function of their
            // index, so skipping one changes no other.)
            const bool roulette = segment > m_options.rr_depth;
            const bool one_lobe =
                bsdf->p_diffuse == 1.0f || bsdf->p_mirror == 1.0f ||
                (bsdf->p_glossy == 1.0f && bsdf->glossy_model != shading::GlossyModel::Pbr);
            Vec2 u_lobe_rr(0.0f);
            if (roulette || !one_lobe) u_lobe_rr = rng.next_2d();
            float u_lobe = u_lobe_rr.x;
            std::optional<shading::BsdfSample> bs = bsdf->sample(wo, u_lobe, u_dir);
            if (!bs) break;
            const Vec3 wi_world = frame.to_world(bs->wi);
            bool local_reflect = bs->wi.z * wo.z > 0.0f;
            bool geometric_reflect = glm::dot(wi_world, ng) * wo_ng > 0.0f;
            if (local_reflect != geometric_reflect) break;
            beta *= bs->weight;
            eta_scale *= bs->eta * bs->eta;
            prev_delta = bs->delta;
            prev_pdf = bs->pdf;
            prev_p = hit->position;
            ray = Ray{
                geometric_reflect ? origin_wo_side : offset_ray_origin(hit->position, ng, wi_world),
                wi_world, 0.0f, std::numeric_limits<float>::infinity()};

            // Russian roulette, on the throughput without refraction's radiance scaling. The
            // survival probability is the square root of the throughput (as Cycles'), which ends
            // paths later than the throughput itself: on the Cornell box the MSE at equal time
            // is 7-9 % lower (path_bench --quick 64 --seeds 6; exponents 0.25-0.7 are alike).
            if (roulette) {
                float q = std::min(1.0f, std::sqrt(max_channel(beta) * eta_scale));
                if (!(u_lobe_rr.y < q)) break;
                beta /= q;
            }
            if (!(max_channel(beta) > 0.0f)) break;
        }
        return l;
    }

    /// The closest hits of rays[0..count) (count <= 8), traced together by rtcIntersect8 as a
    /// coherent packet (camera rays of neighbouring pixels: about twice Embree's single-ray
    /// rate).
    void intersect8(const Ray* rays, int count, std::optional<SurfaceHit>* hits) const {
        alignas(32) RTCRayHit8 rh;
        rtc_intersect8(m_rtc, rays, count, rh);
        for (int i = 0; i < count; ++i) {
            if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
                hits[i].reset();
            } else {
                hits[i] = surface_hit(rays[i], rh.ray.tfar[i], rh.hit.geomID[i], rh.hit.primID[i],
                                      rh.hit.u[i], rh.hit.v[i]);
            }
        }
    }

private:
    /// The closest hit, as TraceScene::intersect reports it, from one rtcIntersect1.
    std::optional<SurfaceHit> intersect(const Ray& ray) const {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh = to_rtc_hit(ray);
        rtcIntersect1(m_rtc, &ctx, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
        return surface_hit(ray, rh.ray.tfar, rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v);
    }

    /// The SurfaceHit of Embree's hit record: for ordinary triangles the hit point comes from
    /// Embree's barycentrics (a few ulps off, which offset_ray_origin covers) and the normal
    /// from a table; spheres and very large triangles go through TraceScene::intersect (exact
    /// reprojection, double-precision barycentrics).
    std::optional<SurfaceHit> surface_hit(const Ray& ray, float t, uint32_t object,
                                          uint32_t primitive, float hit_u, float hit_v) const {
        const std::vector<TriangleInfo>& info = m_triangles[object];
        if (info.empty() || info[primitive].large) return m_ts.intersect(ray);
        const TriangleInfo& tri = info[primitive];
        const WorldMesh& m = *m_meshes[object];
        const uint32_t* idx = &m.indices[3 * static_cast<size_t>(primitive)];
        const Vec2 b = original_barycentrics(hit_u, hit_v);
        const float u = b.x, v = b.y, w = 1.0f - u - v;
        SurfaceHit h;
        h.t = t;
        h.object = object;
        h.primitive = primitive;
        h.material = m_object_material[object];
        h.barycentric = Vec3(w, u, v);
        const Vec3& p0 = m.positions[idx[0]];
        h.position = p0 + u * (m.positions[idx[1]] - p0) + v * (m.positions[idx[2]] - p0);
        h.geometric_normal = tri.normal;
        h.shading_normal = tri.normal;
        if (!m.normals.empty()) {
            Vec3 n = w * m.normals[idx[0]] + u * m.normals[idx[1]] + v * m.normals[idx[2]];
            float len = glm::length(n);
            if (len > 0.0f && std::isfinite(len)) h.shading_normal = n / len;
        }
        if (!m.uvs.empty()) h.uv = w * m.uvs[idx[0]] + u * m.uvs[idx[1]] + v * m.uvs[idx[2]];
        h.front_face = glm::dot(ray.direction, tri.normal) < 0.0f;
        return h;
    }

    /// Whether the light sample is blocked, seen from `origin` (the offset shading point).
    bool shadowed(const Vec3& origin, const LightSample& ls, Counters& counters) const {
        ++counters.rays;
        ++counters.shadow_rays;
        Ray shadow;
        if (!std::isfinite(ls.distance)) {
            shadow = Ray{origin, ls.wi, 0.0f, std::numeric_limits<float>::infinity()};
        } else {
            Vec3 target = ls.delta ? ls.point : offset_ray_origin(ls.point, ls.normal, -ls.wi);
            Vec3 d = target - origin;
            float dist = glm::length(d);
            if (!(dist > 0.0f)) return false;
            shadow = Ray{origin, d / dist, 0.0f, dist};
        }
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRay r = to_rtc(shadow, m_mask_all);  // as TraceScene::occluded(ray, Occluders::All)
        rtcOccluded1(m_rtc, &ctx, &r);
        return rtc_occluded(r.tfar);
    }

    const TraceScene& m_ts;
    RTCScene m_rtc = nullptr;
    unsigned m_mask_all = 0;
    std::vector<std::vector<TriangleInfo>> m_triangles;  ///< per object; empty for spheres
    const scene::Scene& m_scene;
    const PathOptions& m_options;
    LightSampler m_lights;
    Color m_background{0.0f};
    std::vector<shading::Bsdf> m_bsdfs;
    /// scene::back_face_materials and their BSDFs: what a back face scatters with.
    std::vector<scene::Material> m_back_materials;
    std::vector<shading::Bsdf> m_back_bsdfs;
    std::vector<uint8_t> m_emissive;          ///< per material: emission > 0 (or not finite)
    std::vector<const WorldMesh*> m_meshes;   ///< per object
    std::vector<uint32_t> m_object_material;  ///< per object
    std::vector<ObjectTexture> m_textures;
};

}  // namespace

namespace {

/// The samples per pixel that `film`, a film to continue, holds: it must be the image's size,
/// with the same count in every pixel, and at most `spp` (0: no target).
int samples_of_start_film(const Film& film, int width, int height, int spp) {
    if (film.width != width || film.height != height ||
        film.pixel_count() != static_cast<size_t>(width) * static_cast<size_t>(height) ||
        film.sum_sq.size() != film.pixel_count() || film.count.size() != film.pixel_count())
        throw std::invalid_argument("the film to continue is not the scene's image size");
    const uint32_t start_count = film.count.empty() ? 0 : film.count[0];
    for (uint32_t c : film.count) {
        if (c != start_count)
            throw std::invalid_argument("the film to continue has unequal sample counts");
    }
    if (start_count > static_cast<uint32_t>(std::numeric_limits<int>::max()) ||
        (spp > 0 && static_cast<int>(start_count) > spp))
        throw std::invalid_argument("the film to continue has more samples than spp");
    return static_cast<int>(start_count);
}

/// Pixels [x0, x1) x [y0, y1) of one 4 x 2 block (smaller at the image's edge).
struct Block {
    int x0, y0, x1, y1;
};

/// One pass's work: samples [first, first + count) of each pixel, stored in `pending` from the
/// pixel's offset on. Uniform: the same samples for every pixel (pixel-major, then sample).
struct PassPlan {
    bool uniform = true;
    uint32_t first = 0, count = 0;         ///< uniform passes
    std::vector<uint32_t> firsts, counts;  ///< per pixel (adaptive passes)
    std::vector<size_t> offsets;           ///< per pixel, and the total at the end

    uint32_t first_of(size_t i) const { return uniform ? first : firsts[i]; }
    uint32_t count_of(size_t i) const { return uniform ? count : counts[i]; }
    size_t offset_of(size_t i) const { return uniform ? i * count : offsets[i]; }
    size_t total(size_t pixels) const { return uniform ? pixels * count : offsets[pixels]; }
};

/// The samples `plan` gives every pixel of `block`, into `pending` (and `features`, when kept).
/// The camera rays of one sample step in a block are one packet (of the pixels that take a
/// sample at that step). A block's pixels, and so each packet's rays, are fixed by the image
/// and the plan, whatever the thread count.
void render_block(const Integrator& integrator, const CameraRays& camera,
                  const PathOptions& options, const Block& block, int width, const PassPlan& plan,
                  std::vector<Color>& pending, SampleFeatures* features, Counters& counters) {
    size_t pixels[block_size];
    Vec2 corners[block_size];
    uint32_t first[block_size], count[block_size];
    size_t offset[block_size];
    uint32_t most = 0;
    int lanes = 0;
    for (int y = block.y0; y < block.y1; ++y) {
        for (int x = block.x0; x < block.x1; ++x) {
            size_t i = static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
            pixels[lanes] = i;
            corners[lanes] = Vec2(static_cast<float>(x), static_cast<float>(y));
            first[lanes] = plan.first_of(i);
            count[lanes] = plan.count_of(i);
            offset[lanes] = plan.offset_of(i);
            most = std::max(most, count[lanes]);
            ++lanes;
        }
    }
    // Each pixel's pair seeds, shared by its samples in this pass.
    std::optional<PixelSeeds> seeds[block_size];
    for (int k = 0; k < lanes; ++k)
        seeds[k].emplace(options.seed, static_cast<uint32_t>(pixels[k]));
    for (uint32_t s = 0; s < most; ++s) {
        int active[block_size];
        int m = 0;
        for (int k = 0; k < lanes; ++k)
            if (s < count[k]) active[m++] = k;
        Ray camera_rays[block_size];
        for (int j = 0; j < m; ++j) {
            const int k = active[j];
            SampleStream rng(options.sequence, *seeds[k], first[k] + s);
            Vec2 offset_in_pixel = sample_pixel_filter(options.filter, rng.next_2d());
            camera_rays[j] = camera.ray(corners[k] + Vec2(0.5f) + offset_in_pixel);
        }
        std::optional<SurfaceHit> hits[block_size];
        integrator.intersect8(camera_rays, m, hits);
        for (int j = 0; j < m; ++j) {
            const int k = active[j];
            SampleStream rng(options.sequence, *seeds[k], first[k] + s);
            rng.seek(camera_pairs);
            const size_t slot = offset[k] + s;
            SampleFeatures* f = nullptr;
            if (features != nullptr) {
                f = &features[slot];
                *f = SampleFeatures{};
            }
            pending[slot] =
                integrator.radiance(camera_rays[j], std::move(hits[j]), rng, counters, f);
        }
    }
}

/// Each pixel's largest value over its 3 x 3 neighbourhood: a pixel next to a noisy one keeps
/// sampling, since a few samples can miss the feature that makes its neighbour noisy (Cycles
/// dilates its active pixels for the same reason).
std::vector<float> dilate3(const std::vector<float>& v, int width, int height) {
    std::vector<float> out(v.size());
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            float m = 0.0f;
            for (int dy = -1; dy <= 1; ++dy) {
                int yy = std::clamp(y + dy, 0, height - 1);
                for (int dx = -1; dx <= 1; ++dx) {
                    int xx = std::clamp(x + dx, 0, width - 1);
                    float e = v[static_cast<size_t>(yy) * static_cast<size_t>(width) +
                                static_cast<size_t>(xx)];
                    if (e > m) m = e;  // NaN never wins
                }
            }
            out[static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)] = m;
        }
    }
    return out;
}

/// The pixels whose directly seen emission should be sampled apart (PathOptions::emission_spp)
/// and has not been yet: where the paths' camera rays saw it vary, in the pixel or against a
/// neighbour (so that a pixel whose few rays all missed a light's thin edge is found too).
std::vector<size_t> emission_edges(const Film& film, int width, int height) {
    const FeatureFilm& f = *film.features;
    const image::Image mean = film.path_emission();
    const image::Image variance = film.feature_emission_variance();
    std::vector<size_t> out;
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const size_t i =
                static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
            if (f.seen_count[i] > 0 || film.count[i] == 0) continue;
            const Color& v = variance.pixels[i];
            bool edge = v.x > 0.0f || v.y > 0.0f || v.z > 0.0f;
            for (int dy = -1; dy <= 1 && !edge; ++dy) {
                for (int dx = -1; dx <= 1 && !edge; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    if (xx < 0 || yy < 0 || xx >= width || yy >= height) continue;
                    const size_t j = static_cast<size_t>(yy) * static_cast<size_t>(width) +
                                     static_cast<size_t>(xx);
                    edge = film.count[j] > 0 && mean.pixels[j] != mean.pixels[i];
                }
            }
            if (edge) out.push_back(i);
        }
    }
    return out;
}

/// Traces `per_pixel` emission-only camera rays for each of `pixels` into the film's
/// FeatureFilm::seen_emission. Their sample indices start at 2^31, far above any path's
/// (scene::max_spp), on an aligned block of the pixel's sequence. Returns the rays traced.
uint64_t sample_seen_emission(const Integrator& integrator, const CameraRays& camera,
                              const PathOptions& options, const std::vector<size_t>& pixels,
                              uint32_t per_pixel, int width, Film& film) {
    constexpr uint32_t first_index = 1u << 31;
    static_assert(scene::max_spp < (1 << 30));
    FeatureFilm& f = *film.features;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, pixels.size(), 16), [&](const auto& range) {
        for (size_t p = range.begin(); p != range.end(); ++p) {
            const size_t i = pixels[p];
            const Vec2 corner(static_cast<float>(i % static_cast<size_t>(width)),
                              static_cast<float>(i / static_cast<size_t>(width)));
            PixelSeeds seeds(options.seed, static_cast<uint32_t>(i));
            for (uint32_t s = 0; s < per_pixel; s += block_size) {
                const int m = static_cast<int>(std::min<uint32_t>(block_size, per_pixel - s));
                Ray rays[block_size];
                for (int k = 0; k < m; ++k) {
                    SampleStream rng(options.sequence, seeds, first_index + s + k);
                    rays[k] = camera.ray(corner + Vec2(0.5f) +
                                         sample_pixel_filter(options.filter, rng.next_2d()));
                }
                std::optional<SurfaceHit> hits[block_size];
                integrator.intersect8(rays, m, hits);
                for (int k = 0; k < m; ++k)
                    f.add_seen_emission(i, integrator.seen_emission(hits[k]));
            }
        }
    });
    return static_cast<uint64_t>(pixels.size()) * per_pixel;
}

}  // namespace

std::vector<float> relative_error(const Film& film) {
    std::vector<float> out(film.pixel_count(), 0.0f);
    for (size_t i = 0; i < out.size(); ++i) {
        double n = film.count[i];
        if (n < 2) {
            out[i] = std::numeric_limits<float>::infinity();
            continue;
        }
        DVec3 mean = film.sum[i] / n;
        DVec3 var = glm::max((film.sum_sq[i] - n * mean * mean) / (n - 1.0), DVec3(0.0)) / n;
        out[i] = static_cast<float>(
            std::sqrt((var.x + var.y + var.z) / 3.0 / image::error_scale(Color(mean))));
    }
    return out;
}

PathResult render_path(const TraceScene& ts, const PathOptions& options) {
    const scene::Scene& scene = ts.scene();
    return render_path(ts, options, Film(scene.image.width, scene.image.height));
}

PathResult render_path(const TraceScene& ts, const PathOptions& options, Film start_film) {
    using clock = std::chrono::steady_clock;
    if (options.spp < 0) throw std::invalid_argument("spp must be >= 0");
    if (options.spp == 0 && !(options.time_limit > 0.0))
        throw std::invalid_argument("spp = 0 needs a time limit");
    if (options.max_depth < 1) throw std::invalid_argument("max_depth must be >= 1");
    const AdaptiveSampling& adaptive = options.adaptive;
    const bool is_adaptive = adaptive.target_error > 0.0f;
    if (adaptive.target_error < 0.0f || !std::isfinite(adaptive.target_error))
        throw std::invalid_argument("target_error must be finite and >= 0");
    const scene::Scene& scene = ts.scene();
    const int width = scene.image.width;
    const int height = scene.image.height;
    const auto start = clock::now();

    const int start_spp = samples_of_start_film(start_film, width, height, options.spp);
    if (is_adaptive && start_spp > 0)
        throw std::invalid_argument("an adaptive render starts from an empty film");
    const bool halves = options.keep_halves || is_adaptive;
    if (start_spp > 0 && ((halves && start_film.sum_even.empty()) ||
                          (options.keep_features && !start_film.features)))
        throw std::invalid_argument(
            "the film to continue has no half-buffers or feature buffers to continue");

    Integrator integrator(ts, options);
    const CameraRays camera(scene.camera, width, height);
    PathResult result;
    result.film = std::move(start_film);
    Film& film = result.film;
    if (halves) film.keep_halves();
    if (options.keep_features) film.keep_features();
    const size_t n_pixels = film.pixel_count();

    const int tiles_x = (width + tile_size - 1) / tile_size;
    const int tiles_y = (height + tile_size - 1) / tile_size;
    const int tile_count = tiles_x * tiles_y;
    std::atomic<uint64_t> rays{0}, shadow_rays{0}, nonfinite{0};

    // A pass renders the plan's samples of every pixel into `pending`, tile by tile, each tile
    // checking `stop` before it starts; only a whole pass is added to the film, in sample order
    // (commit). A stopped pass is dropped: the film keeps whole passes, each pixel's sum is
    // still taken in sample order, so the image is the same as an uninterrupted render of that
    // many samples.
    std::vector<Color> pending;
    std::vector<SampleFeatures> pending_features;
    // An atomic load (a plain one in effect) so that the thread sanitizer accepts a flag raised
    // by another thread, as the tests do; a signal handler raises it in the command-line tool.
    auto stopped = [&] {
        return options.stop != nullptr && __atomic_load_n(options.stop, __ATOMIC_RELAXED) != 0;
    };
    auto run_pass = [&](const PassPlan& plan) {
        pending.resize(plan.total(n_pixels));
        if (film.features) pending_features.resize(pending.size());
        SampleFeatures* features = film.features ? pending_features.data() : nullptr;
        tbb::parallel_for(tbb::blocked_range<int>(0, tile_count, 1), [&](const auto& range) {
            Counters counters;
            for (int tile = range.begin(); tile != range.end(); ++tile) {
                if (stopped()) break;
                int x0 = (tile % tiles_x) * tile_size;
                int y0 = (tile / tiles_x) * tile_size;
                int x1 = std::min(x0 + tile_size, width);
                int y1 = std::min(y0 + tile_size, height);
                // Blocks of 4 x 2 pixels (tiles are multiples of the block).
                for (int by = y0; by < y1; by += block_height) {
                    for (int bx = x0; bx < x1; bx += block_width) {
                        Block block{bx, by, std::min(bx + block_width, x1),
                                    std::min(by + block_height, y1)};
                        render_block(integrator, camera, options, block, width, plan, pending,
                                     features, counters);
                    }
                }
            }
            rays.fetch_add(counters.rays, std::memory_order_relaxed);
            shadow_rays.fetch_add(counters.shadow_rays, std::memory_order_relaxed);
        });
    };
    auto commit_pass = [&](const PassPlan& plan) {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n_pixels, 4096), [&](const auto& range) {
            uint64_t bad = 0;
            for (size_t i = range.begin(); i != range.end(); ++i) {
                const size_t offset = plan.offset_of(i);
                const uint32_t count = plan.count_of(i);
                for (uint32_t k = 0; k < count; ++k) {
                    if (film.features)
                        film.features->add(i, pending_features[offset + k], pending[offset + k],
                                           film.count[i] == 0);
                    if (!film.add(i, pending[offset + k])) ++bad;
                }
            }
            nonfinite.fetch_add(bad, std::memory_order_relaxed);
        });
    };

    const int threads =
        options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
    tbb::task_arena arena(threads);
    const double pixels = static_cast<double>(width) * height;
    // Automatic passes hold at most max(1 spp, 4 M samples) in `pending` (12 bytes each; 1 M
    // with the feature buffers, 52 bytes more each).
    const double max_pass_samples = film.features ? double(1 << 20) : double(1 << 22);
    const int max_auto_pass =
        std::clamp(static_cast<int>(max_pass_samples / std::max(1.0, pixels)), 1, 256);
    const int target = options.spp;
    // Adaptive: the most samples a pixel may take, and the samples each pixel still has to
    // take in this round. Round 0 gives every pixel min_spp; each later round gives the pixels
    // whose estimated error (dilated) is above the target what the error's fall as 1 / n says
    // they need, between a quarter more and twice what they have.
    const uint32_t cap = static_cast<uint32_t>(target > 0 ? target : scene::max_spp);
    std::vector<uint32_t> todo;
    int rounds = 0;
    bool converged = false;
    if (is_adaptive) {
        uint32_t n0 = adaptive.min_spp > 0 ? static_cast<uint32_t>(adaptive.min_spp)
                                           : std::clamp(cap / 16u, 4u, 16u);
        todo.assign(n_pixels, std::min(n0, cap));
        rounds = 1;
    }
    // A pixel found below the target stays done (as Cycles' converged pixels): a denoiser's
    // estimate depends on the neighbours too, and could otherwise wake a pixel again and again.
    std::vector<uint8_t> done_pixel;
    double estimate_seconds = 0.0;
    auto plan_round = [&]() {
        if (done_pixel.empty()) done_pixel.assign(n_pixels, 0);
        std::vector<uint8_t> active(n_pixels);
        for (size_t i = 0; i < n_pixels; ++i) active[i] = !done_pixel[i] && film.count[i] < cap;
        const auto estimate_start = clock::now();
        std::vector<float> error =
            adaptive.estimate_error ? adaptive.estimate_error(film, active) : relative_error(film);
        estimate_seconds += std::chrono::duration<double>(clock::now() - estimate_start).count();
        if (error.size() != n_pixels) throw std::logic_error("estimate_error: wrong size");
        error = dilate3(error, width, height);
        bool any = false;
        const double e_target = adaptive.target_error;
        for (size_t i = 0; i < n_pixels; ++i) {
            const uint32_t n = film.count[i];
            todo[i] = 0;
            const double e = error[i];
            if (done_pixel[i] || n >= cap || !(e > e_target)) {  // a NaN estimate ends it too
                done_pixel[i] = 1;
                continue;
            }
            double need = std::isfinite(e) ? std::ceil(n * ((e / e_target) * (e / e_target) - 1.0))
                                           : static_cast<double>(n);
            double add = std::clamp(need, static_cast<double>(std::max(n, 1u)),
                                    3.0 * static_cast<double>(std::max(n, 1u)));
            todo[i] = static_cast<uint32_t>(std::min<double>(add, cap - n));
            any = any || todo[i] > 0;
        }
        return any;
    };

    int done = start_spp;  // uniform: every pixel's count
    uint64_t samples_done = 0;
    uint64_t emission_rays = 0;
    size_t emission_pixels = 0;
    // The emission-only camera rays of the pixels newly found at an emission edge; in all, at
    // most as many as the paths traced.
    auto sample_emission_edges = [&] {
        if (options.emission_spp <= 0 || !film.features) return;
        const std::vector<size_t> edges = emission_edges(film, width, height);
        if (edges.empty() || emission_rays >= samples_done) return;
        const uint64_t per_pixel =
            std::min<uint64_t>(static_cast<uint64_t>(options.emission_spp),
                               (samples_done - emission_rays) / edges.size());
        if (per_pixel == 0) return;
        arena.execute([&] {
            emission_rays += sample_seen_emission(integrator, camera, options, edges,
                                                  static_cast<uint32_t>(per_pixel), width, film);
        });
        emission_pixels += edges.size();
    };
    int pass = options.pass_spp > 0 ? options.pass_spp : 1;
    PathStats& stats = result.stats;
    auto seconds_since_start = [&] {
        return std::chrono::duration<double>(clock::now() - start).count();
    };
    PassPlan plan;
    while (true) {
        size_t active = n_pixels;
        if (!is_adaptive) {
            if (target > 0 && done >= target) break;
            plan.first = static_cast<uint32_t>(done);
            plan.count = static_cast<uint32_t>(target > 0 ? std::min(pass, target - done) : pass);
        } else {
            if (std::all_of(todo.begin(), todo.end(), [](uint32_t t) { return t == 0; })) {
                sample_emission_edges();
                if (!plan_round()) {
                    converged = true;
                    break;
                }
                ++rounds;
            }
            plan.uniform = false;
            plan.firsts = film.count;
            plan.counts.resize(n_pixels);
            plan.offsets.resize(n_pixels + 1);
            size_t total = 0;
            active = 0;
            for (size_t i = 0; i < n_pixels; ++i) {
                plan.offsets[i] = total;
                plan.counts[i] = std::min(todo[i], static_cast<uint32_t>(pass));
                total += plan.counts[i];
                active += todo[i] > 0;
            }
            plan.offsets[n_pixels] = total;
        }
        auto pass_start = clock::now();
        arena.execute([&] { run_pass(plan); });
        // Checked after the pass: a pass that saw the flag may have skipped tiles.
        if (stopped()) {
            stats.stopped = true;
            break;
        }
        arena.execute([&] { commit_pass(plan); });
        double pass_seconds = std::chrono::duration<double>(clock::now() - pass_start).count();
        const size_t pass_samples = plan.total(n_pixels);
        samples_done += pass_samples;
        if (!is_adaptive) {
            done += static_cast<int>(plan.count);
        } else {
            for (size_t i = 0; i < n_pixels; ++i) todo[i] -= plan.counts[i];
        }
        double elapsed = seconds_since_start();
        // Seconds per sample of every active pixel (one "spp" of this pass's pixels).
        const double active_fraction = static_cast<double>(active) / std::max(1.0, pixels);
        double per_spp = std::max(pass_seconds / std::max(1.0, static_cast<double>(pass_samples)) *
                                      static_cast<double>(active),
                                  1e-6);

        PathProgress progress;
        progress.spp_done =
            is_adaptive ? static_cast<int>(samples_done / std::max<size_t>(1, n_pixels)) : done;
        progress.spp_target = target;
        progress.elapsed = elapsed;
        progress.samples_per_second = static_cast<double>(samples_done) / std::max(elapsed, 1e-9);
        if (is_adaptive) {
            progress.remaining = -1.0;
            progress.adaptive_round = rounds;
            progress.active_pixels = active;
        } else if (target > 0) {
            progress.remaining = per_spp * (target - done);
            if (options.time_limit > 0.0)
                progress.remaining = std::min(progress.remaining, options.time_limit - elapsed);
        } else {
            progress.remaining = std::max(0.0, options.time_limit - elapsed);
        }
        progress.nonfinite_samples = nonfinite.load();
        if (options.on_pass) options.on_pass(progress, film);

        if (!is_adaptive && target > 0 && done >= target) break;
        if (stopped()) {
            stats.stopped = true;
            break;
        }
        if (options.time_limit > 0.0 && elapsed + per_spp > options.time_limit) {
            stats.timed_out = true;
            break;
        }
        // Passes of about a quarter second: often enough for progress, long enough that the
        // per-pass overhead does not matter. (A stop is seen per tile, within a pass.)
        const int pass_limit =
            is_adaptive
                ? std::clamp(
                      static_cast<int>(max_pass_samples / std::max(1.0, active_fraction * pixels)),
                      1, 1 << 16)
                : max_auto_pass;
        pass = options.pass_spp > 0 ? options.pass_spp
                                    : std::clamp(static_cast<int>(0.25 / per_spp), 1, pass_limit);
        if (options.time_limit > 0.0) {
            int left = static_cast<int>((options.time_limit - elapsed) / per_spp);
            pass = std::clamp(left, 1, pass);
        }
    }
    if (!stats.stopped) sample_emission_edges();
    uint32_t least = film.count.empty() ? 0 : film.count[0], most = least;
    for (uint32_t c : film.count) {
        least = std::min(least, c);
        most = std::max(most, c);
    }
    stats.spp = is_adaptive ? static_cast<int>(most) : done;
    stats.min_spp = static_cast<int>(least);
    stats.mean_spp = pixels > 0 ? static_cast<double>(samples_done) / pixels + start_spp : 0.0;
    stats.adaptive_rounds = rounds;
    stats.estimate_seconds = estimate_seconds;
    stats.converged = converged;
    stats.paths = samples_done;
    stats.rays = rays.load() + emission_rays;
    stats.shadow_rays = shadow_rays.load();
    stats.emission_rays = emission_rays;
    stats.emission_pixels = emission_pixels;
    stats.nonfinite_samples = nonfinite.load();
    stats.seconds = seconds_since_start();
    return result;
}

}  // namespace illum::trace
