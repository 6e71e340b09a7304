#include "trace/whitted.h"

#include "shading/optics.h"

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <stdexcept>

namespace illum::trace {

namespace {

/// Pixel tiles: the unit of parallel work.
constexpr int tile_size = 16;

/// What every ray of one render reads, resolved once.
struct Context {
    const TraceScene& ts;
    const scene::Scene& scene;
    shading::LightingSettings settings;
    std::vector<shading::PreparedLight> lights;
    int max_depth = 10;
    WhittedLimits limits;
    /// What a surface hit from behind is lit with: scene::back_face_materials (the material
    /// itself unless render.two_sided is on and it has a back).
    std::vector<scene::Material> back_materials;
    /// Per material, front and back: ambient, diffuse and specular all zero (and finite
    /// lights), so that every light term of shading::light_term is exactly zero: shading
    /// reduces to the emission.
    std::vector<uint8_t> unlit_front, unlit_back;
    /// Per material, its texture matrix (the back shares the front's texture), worked out once
    /// rather than per hit.
    std::vector<scene::TextureMatrix> texture_matrices;

    Context(const TraceScene& t, const WhittedLimits& l)
        : ts(t),
          scene(t.scene()),
          lights(shading::prepare_lights(t.scene().lights)),
          max_depth(t.scene().render.max_depth),
          limits(l),
          back_materials(scene::back_face_materials(t.scene())) {
        if (!(l.min_weight >= 0.0f && std::isfinite(l.min_weight)) || l.ray_budget < 0) {
            throw std::invalid_argument(
                "Whitted limits: min_weight must be finite and >= 0, ray_budget >= 0");
        }
        settings.model = scene.render.model;
        settings.global_ambient = scene.render.global_ambient;
        auto finite = [](const Color& x) {
            return std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z);
        };
        bool finite_lights = true;
        for (const shading::PreparedLight& l : lights) {
            // att = 1 / (kc + kl d + kq d^2) must be finite at any distance.
            bool finite_attenuation =
                !l.attenuated ||
                (l.attenuation.x > 0.0f && l.attenuation.y >= 0.0f && l.attenuation.z >= 0.0f);
            finite_lights = finite_lights && finite(l.ambient) && finite(l.diffuse) &&
                            finite(l.specular) && finite_attenuation;
        }
        auto unlit = [&](const scene::Material& m) -> uint8_t {
            return finite_lights && !m.pbr && m.ambient == Color(0.0f) &&
                           m.diffuse == Color(0.0f) && m.specular == Color(0.0f)
                       ? 1
                       : 0;
        };
        for (const scene::Material& m : scene.materials) unlit_front.push_back(unlit(m));
        for (const scene::Material& m : back_materials) unlit_back.push_back(unlit(m));
        for (const scene::Material& m : scene.materials)
            texture_matrices.push_back(m.texture.matrix());
    }

    /// The material's texture for this hit, or nullptr (no texture, or no uvs on the object).
    const scene::Texture* texture(const SurfaceHit& h, const scene::Material& m) const {
        const scene::TextureMap& map = m.texture;
        if (!map.loaded() || static_cast<size_t>(map.index) >= scene.textures.size()) {
            return nullptr;
        }
        if (ts.sphere(h.object) == nullptr && ts.mesh(h.object).uvs.empty()) return nullptr;
        return &scene.textures[static_cast<size_t>(map.index)];
    }
};

/// One task's ray counts (rays actually traced) and pruned child rays, and its ray log when the
/// caller asked for one.
struct Counters {
    uint64_t secondary = 0;
    uint64_t shadow = 0;
    uint64_t pruned_weight = 0, pruned_budget = 0;
    int rays_left = 0;  ///< the current sample's budget (radiance(); radiance8 keeps one a lane)
    WhittedRayLog* log = nullptr;

    void traced_secondary(const Ray& r) {
        ++secondary;
        if (log != nullptr) log->rays.push_back(r);
    }
    void traced_shadow(const Ray& r) {
        ++shadow;
        if (log != nullptr) log->shadow_rays.push_back(r);
    }
};

/// The shadow ray from p (geometric normal ng) towards a light, under the Whitted rule; false
/// when p is at the light (no ray: the light counts as visible).
bool shadow_ray(const Vec3& p, const Vec3& ng, const shading::PreparedLight& light, Ray& r) {
    if (light.directional) {
        r.direction = light.position;  // unit, towards the light
        r.origin = offset_ray_origin(p, ng, r.direction);
        return true;
    }
    Vec3 to_light = light.position - p;
    r.origin = offset_ray_origin(p, ng, to_light);
    Vec3 from_origin = light.position - r.origin;
    float dist = glm::length(from_origin);
    if (!(dist > 0.0f)) return false;
    r.direction = from_origin / dist;
    r.tmax = dist;
    return true;
}

bool light_visible(const Context& c, const Vec3& p, const Vec3& ng,
                   const shading::PreparedLight& light, Counters& counters) {
    Ray r;
    if (!shadow_ray(p, ng, light, r)) return true;
    counters.traced_shadow(r);
    return !c.ts.occluded(r, Occluders::Opaque);
}

Color radiance(const Context& c, const Ray& ray, int segment, Counters& counters,
               std::vector<WhittedNode>* record, Color weight, const char* kind);

/// Whether a child ray within max_depth whose weight (its factor in the pixel) is `weight` is
/// traced, by the header's pruning rule; when it is, it spends one of its sample's rays_left.
/// Both children of a hit are decided, reflected first, before either is traced.
WhittedPrune prune(const Context& c, const Color& weight, int& rays_left, Counters& counters) {
    if (!(std::max({weight.x, weight.y, weight.z}) >= c.limits.min_weight)) {
        ++counters.pruned_weight;
        return WhittedPrune::Weight;
    }
    if (rays_left <= 0) {
        ++counters.pruned_budget;
        return WhittedPrune::Budget;
    }
    --rays_left;
    return WhittedPrune::None;
}

/// The radiance of a reflected or refracted ray leaving p in direction dir (black when pruned).
Color trace_child(const Context& c, const Vec3& p, const Vec3& ng, const Vec3& dir, int segment,
                  Counters& counters, std::vector<WhittedNode>* record, Color weight,
                  const char* kind, WhittedPrune pruned, int& child_index) {
    Ray r;
    r.origin = offset_ray_origin(p, ng, dir);
    r.direction = dir;
    bool keep = record != nullptr && segment + 1 <= max_explained_segments;
    if (keep) child_index = static_cast<int>(record->size());
    if (pruned != WhittedPrune::None) {
        if (keep) {
            WhittedNode n;
            n.segment = segment + 1;
            n.kind = kind;
            n.weight = weight;
            n.ray = r;
            n.pruned = pruned;
            record->push_back(std::move(n));
        }
        return Color(0.0f);
    }
    if (segment + 1 <= c.max_depth) counters.traced_secondary(r);  // else black, not traced
    return radiance(c, r, segment + 1, counters, keep ? record : nullptr, weight, kind);
}

/// The side of a hit that the ray sees: its material (the back one, Context::back_materials,
/// on a back face), both normals turned towards the ray (Whitted lights the side the ray
/// arrives on), and the view vector.
struct Frame {
    const scene::Material* m;
    bool unlit;  ///< Context::unlit_front / unlit_back
    Vec3 ng, n, v;
};

Frame frame_of(const Context& c, const Ray& ray, const SurfaceHit& h) {
    const bool front = h.front_face;
    return {front ? &c.scene.materials[h.material] : &c.back_materials[h.material],
            (front ? c.unlit_front : c.unlit_back)[h.material] != 0,
            front ? h.geometric_normal : -h.geometric_normal,
            front ? h.shading_normal : -h.shading_normal, -ray.direction};
}

/// Emission and global ambient: the whole local model of an unlit material (Context).
shading::SplitColor unlit_split(const Context& c, const scene::Material& m) {
    // Every light term is zero, no shadow ray is traced, and the sum is what
    // shade_split_shadowed's would be.
    shading::SplitColor split = shading::unlit_terms(c.settings, m);
    if (c.settings.model == scene::IlluminationModel::OpenGL) {
        split.primary = clamp01(split.primary);
        split.secondary = clamp01(split.secondary);
    }
    return split;
}

/// What a hit gives after its local model's split colour: the textured local colour, and the
/// reflected and refracted rays with their weights R + T F and T (1 - F).
struct Bounce {
    const scene::Texture* tex = nullptr;
    Color texel{1.0f};
    Color local{0.0f};
    Color reflected_weight{0.0f}, refracted_weight{0.0f};
    float cos_i = 0.0f, eta = 1.0f, fresnel = 0.0f;
    bool tir = false;
    bool reflects = false, refracts = false;  ///< a child ray is traced
    Vec3 reflected_dir{0.0f}, refracted_dir{0.0f};
};

Bounce bounce_of(const Context& c, const Ray& ray, const SurfaceHit& h, const Frame& f,
                 const shading::SplitColor& split) {
    const scene::Material& m = *f.m;
    const Vec3 &n = f.n, &v = f.v;
    Bounce b;
    b.tex = c.texture(h, m);
    if (b.tex != nullptr) {
        // Rays have no screen-space derivatives: level of detail 0 (the finest level).
        b.texel =
            b.tex->sample(m.texture.sampler, c.texture_matrices[h.material].apply(h.uv), 0.0f);
    }
    b.local = shading::modulate(c.settings.model, split, b.texel);

    // Reflection and refraction weights: R + T F and T (1 - F).
    b.reflected_weight = m.reflectivity;
    b.cos_i = glm::clamp(glm::dot(v, n), 0.0f, 1.0f);
    bool transmissive = m.transmission != Color(0.0f);
    if (transmissive) {
        b.eta = h.front_face ? m.ior : 1.0f / m.ior;
        shading::FresnelTerms fr = shading::fresnel_dielectric_terms(b.cos_i, b.eta);
        b.fresnel = fr.unpolarised();
        b.tir = fr.total_internal_reflection;
        b.reflected_weight += m.transmission * b.fresnel;
        b.refracted_weight = m.transmission * (1.0f - b.fresnel);
    }
    if (b.reflected_weight != Color(0.0f)) {
        b.reflects = true;
        b.reflected_dir = shading::reflect(ray.direction, n);
    }
    if (b.refracted_weight != Color(0.0f) && !b.tir) {
        if (std::optional<Vec3> dir = shading::refract(ray.direction, n, b.eta)) {
            b.refracts = true;
            b.refracted_dir = *dir;
        }
    }
    return b;
}

/// Everything after the local model's split colour: texture, reflection and refraction, and
/// the explain record (record != nullptr: node is this ray's entry, light_records its lights).
Color finish_hit(const Context& c, const Ray& ray, int segment, const SurfaceHit& h, const Frame& f,
                 const shading::SplitColor& split, Counters& counters,
                 std::vector<WhittedNode>* record, Color weight, size_t node,
                 std::vector<WhittedLight>* light_records) {
    const scene::Material& m = *f.m;
    const Vec3 &ng = f.ng, &n = f.n, &v = f.v;
    const Bounce b = bounce_of(c, ray, h, f, split);
    const Color& local = b.local;
    const Color &reflected_weight = b.reflected_weight, &refracted_weight = b.refracted_weight;
    const scene::Texture* tex = b.tex;
    const Color& texel = b.texel;
    const float cos_i = b.cos_i, eta = b.eta, fresnel = b.fresnel;
    const bool tir = b.tir;
    Color result = local;
    int reflected_child = -1, refracted_child = -1;
    Color reflected(0.0f), refracted(0.0f);
    // Both children decided before either is traced, as radiance8 does.
    const bool within = segment + 1 <= c.max_depth;
    const Color reflected_w = weight * reflected_weight, refracted_w = weight * refracted_weight;
    const WhittedPrune reflected_pruned = b.reflects && within
                                              ? prune(c, reflected_w, counters.rays_left, counters)
                                              : WhittedPrune::None;
    const WhittedPrune refracted_pruned = b.refracts && within
                                              ? prune(c, refracted_w, counters.rays_left, counters)
                                              : WhittedPrune::None;
    if (b.reflects) {
        reflected = trace_child(c, h.position, ng, b.reflected_dir, segment, counters, record,
                                reflected_w, "reflected", reflected_pruned, reflected_child);
        if (reflected_pruned == WhittedPrune::None) result += reflected_weight * reflected;
    }
    if (b.refracts) {
        refracted = trace_child(c, h.position, ng, b.refracted_dir, segment, counters, record,
                                refracted_w, "refracted", refracted_pruned, refracted_child);
        if (refracted_pruned == WhittedPrune::None) result += refracted_weight * refracted;
    }

    if (record != nullptr) {
        WhittedNode& rec = (*record)[node];
        rec.hit = h;
        rec.normal = n;
        rec.view = v;
        rec.textured = tex != nullptr;
        rec.texel = texel;
        rec.emission = m.emission;
        rec.global_ambient = c.settings.global_ambient * m.ambient;
        for (size_t i = 0; i < c.lights.size(); ++i) {
            (*light_records)[i].index = i;
            (*light_records)[i].term =
                shading::light_term(c.settings.model, h.position, n, v, m, c.lights[i]);
        }
        rec.lights = std::move(*light_records);
        rec.local = local;
        rec.reflectivity = m.reflectivity;
        rec.transmission = m.transmission;
        rec.cos_i = cos_i;
        rec.eta = eta;
        rec.fresnel = fresnel;
        rec.total_internal_reflection = tir;
        rec.reflected_weight = reflected_weight;
        rec.refracted_weight = tir ? Color(0.0f) : refracted_weight;
        rec.reflected_child = reflected_child;
        rec.refracted_child = refracted_child;
        rec.reflected_pruned = reflected_pruned;
        rec.refracted_pruned = refracted_pruned;
        rec.reflected = reflected;
        rec.refracted = refracted;
        rec.radiance = result;
    }
    return result;
}

Color radiance(const Context& c, const Ray& ray, int segment, Counters& counters,
               std::vector<WhittedNode>* record, Color weight, const char* kind) {
    size_t node = 0;
    if (record != nullptr) {
        node = record->size();
        WhittedNode n;
        n.segment = segment;
        n.kind = kind;
        n.weight = weight;
        n.ray = ray;
        record->push_back(std::move(n));
    }
    if (segment > c.max_depth) {
        if (record != nullptr) (*record)[node].beyond_max_depth = true;
        return Color(0.0f);
    }
    // A render reads uv only where it samples a texture; explain prints every hit's uv.
    std::optional<SurfaceHit> hit =
        c.ts.intersect(ray, record != nullptr ? HitUv::Always : HitUv::TexturedOnly);
    if (!hit) {
        if (record != nullptr) (*record)[node].radiance = c.scene.image.background;
        return c.scene.image.background;
    }
    const SurfaceHit& h = *hit;
    const Frame f = frame_of(c, ray, h);
    const scene::Material& m = *f.m;

    std::vector<WhittedLight> light_records;
    if (record != nullptr) light_records.resize(c.lights.size());
    auto visible = [&](size_t i, const shading::LightTerm&) {
        bool vis = light_visible(c, h.position, f.ng, c.lights[i], counters);
        if (record != nullptr) {
            light_records[i].shadow_ray = true;
            light_records[i].visible = vis;
        }
        return vis;
    };
    shading::SplitColor split = f.unlit ? unlit_split(c, m)
                                        : shading::shade_split_shadowed(c.settings, h.position, f.n,
                                                                        f.v, m, c.lights, visible);
    return finish_hit(c, ray, segment, h, f, split, counters, record, weight, node, &light_records);
}

/// Per-task scratch of the packet path, one level per segment, kept across packets (no
/// allocation per ray).
struct PacketScratch {
    struct Level {
        std::vector<shading::LightTerm> terms;  ///< [lane * lights + light]
        std::vector<uint8_t> lit;               ///< the light's diffuse or specular term is not 0
    };
    std::vector<Level> levels;  ///< [segment - 1]
};

/// The radiance of up to 8 rays of segment `segment` traced as a packet (camera rays: 4 x 2
/// pixels): one rtcIntersect8 for the rays, one rtcOccluded8 per light for their shadow rays,
/// then the reflected rays of all lanes as one packet and the refracted rays as another, and
/// so on down the tree. Each lane's arithmetic is radiance()'s: the same light terms summed in
/// shade_split_shadowed's order with the same shadow tests, the same bounce, the same pruning;
/// lanes are independent, so only the grouping of the queries differs. A single ray takes the
/// one-ray queries (a packet of one gains nothing). Ray i has weight weights[i] and belongs to
/// camera sample samples[i], whose budget is rays_left[samples[i]] (a packet holds at most one
/// ray of each sample: each ray has at most one reflected and one refracted child).
void radiance8(const Context& c, const Ray* rays, const Color* weights, const int* samples,
               int count, int segment, Color* out, Counters& counters, PacketScratch& scratch,
               int* rays_left) {
    if (count <= 0) return;
    if (segment > c.max_depth) {
        for (int i = 0; i < count; ++i) out[i] = Color(0.0f);
        return;
    }
    if (segment == 1 && counters.log != nullptr) {  // later segments log in phase 3
        counters.log->rays.insert(counters.log->rays.end(), rays, rays + count);
    }
    std::optional<SurfaceHit> hits[8];
    if (count == 1) {
        hits[0] = c.ts.intersect(rays[0], HitUv::TexturedOnly);
    } else {
        c.ts.intersect8(rays, count, hits, HitUv::TexturedOnly);
    }
    const size_t nl = c.lights.size();
    if (scratch.levels.size() < static_cast<size_t>(segment)) {
        scratch.levels.resize(static_cast<size_t>(segment));
    }
    PacketScratch::Level& lv = scratch.levels[static_cast<size_t>(segment) - 1];
    lv.terms.resize(8 * nl);
    lv.lit.assign(8 * nl, 0);
    Frame frames[8];
    // Phase 1: the light terms, and which lights need a shadow ray.
    for (int i = 0; i < count; ++i) {
        if (!hits[i]) continue;
        const SurfaceHit& h = *hits[i];
        frames[i] = frame_of(c, rays[i], h);
        if (frames[i].unlit) continue;
        for (size_t l = 0; l < nl; ++l) {
            shading::LightTerm& t = lv.terms[i * nl + l];
            t = shading::light_term(c.settings.model, h.position, frames[i].n, frames[i].v,
                                    *frames[i].m, c.lights[l]);
            lv.lit[i * nl + l] = t.diffuse != Color(0.0f) || t.specular != Color(0.0f);
        }
    }
    // Phase 2: per light, the lanes' shadow rays as one packet (the first 8 lights; any others
    // are tested one ray at a time in phase 3).
    bool visible[8 * 8];  // [lane * 8 + light]
    for (size_t l = 0; l < std::min<size_t>(nl, 8); ++l) {
        Ray shadow[8];
        int lane_of[8];
        int k = 0;
        for (int i = 0; i < count; ++i) {
            if (!hits[i] || lv.lit[i * nl + l] == 0) continue;
            if (shadow_ray(hits[i]->position, frames[i].ng, c.lights[l], shadow[k])) {
                counters.traced_shadow(shadow[k]);
                lane_of[k++] = i;
            } else {
                visible[i * 8 + l] = true;  // at the light
            }
        }
        if (k == 1) {
            visible[lane_of[0] * 8 + l] = !c.ts.occluded(shadow[0], Occluders::Opaque);
        } else if (k > 1) {
            bool occluded[8];
            c.ts.occluded8(shadow, k, occluded, Occluders::Opaque);
            for (int j = 0; j < k; ++j) visible[lane_of[j] * 8 + l] = !occluded[j];
        }
    }
    // Phase 3: the local model (shade_split_shadowed's sum), texture, and the child rays.
    Color reflected_weight[8], refracted_weight[8];  // per lane (uninitialised: no zeroing)
    Ray reflected_rays[8], refracted_rays[8];
    int reflected_lane[8], refracted_lane[8];
    Color reflected_w[8], refracted_w[8];  // per child: its weight in the pixel
    int reflected_sample[8], refracted_sample[8];
    int n_reflected = 0, n_refracted = 0;
    const bool within = segment + 1 <= c.max_depth;
    for (int i = 0; i < count; ++i) {
        if (!hits[i]) {
            out[i] = c.scene.image.background;
            continue;
        }
        const SurfaceHit& h = *hits[i];
        const Frame& f = frames[i];
        const scene::Material& m = *f.m;
        shading::SplitColor split;
        if (f.unlit) {
            split = unlit_split(c, m);
        } else {
            split = shading::unlit_terms(c.settings, m);
            for (size_t l = 0; l < nl; ++l) {
                const shading::LightTerm& t = lv.terms[i * nl + l];
                split.primary += t.ambient;
                if (lv.lit[i * nl + l] == 0) continue;
                bool vis = l < 8 ? visible[i * 8 + l]
                                 : light_visible(c, h.position, f.ng, c.lights[l], counters);
                if (vis) {
                    split.primary += t.diffuse;
                    split.secondary += t.specular;
                }
            }
            if (c.settings.model == scene::IlluminationModel::OpenGL) {
                split.primary = clamp01(split.primary);
                split.secondary = clamp01(split.secondary);
            }
        }
        const Bounce b = bounce_of(c, rays[i], h, f, split);
        out[i] = b.local;
        reflected_weight[i] = b.reflected_weight;
        refracted_weight[i] = b.refracted_weight;
        // Child rays as finish_hit decides and trace_child makes them: a pruned one adds
        // nothing.
        const Color wr = weights[i] * b.reflected_weight, wt = weights[i] * b.refracted_weight;
        int& left = rays_left[samples[i]];
        const bool reflect =
            b.reflects && (!within || prune(c, wr, left, counters) == WhittedPrune::None);
        const bool refract =
            b.refracts && (!within || prune(c, wt, left, counters) == WhittedPrune::None);
        if (reflect) {
            Ray& r = reflected_rays[n_reflected];
            r = Ray{};
            r.origin = offset_ray_origin(h.position, f.ng, b.reflected_dir);
            r.direction = b.reflected_dir;
            if (within) counters.traced_secondary(r);
            reflected_w[n_reflected] = wr;
            reflected_sample[n_reflected] = samples[i];
            reflected_lane[n_reflected++] = i;
        }
        if (refract) {
            Ray& r = refracted_rays[n_refracted];
            r = Ray{};
            r.origin = offset_ray_origin(h.position, f.ng, b.refracted_dir);
            r.direction = b.refracted_dir;
            if (within) counters.traced_secondary(r);
            refracted_w[n_refracted] = wt;
            refracted_sample[n_refracted] = samples[i];
            refracted_lane[n_refracted++] = i;
        }
    }
    // result = local + (R + T F) L(reflected), then + T (1 - F) L(refracted), per lane.
    Color child[8];
    radiance8(c, reflected_rays, reflected_w, reflected_sample, n_reflected, segment + 1, child,
              counters, scratch, rays_left);
    for (int j = 0; j < n_reflected; ++j) {
        int i = reflected_lane[j];
        out[i] += reflected_weight[i] * child[j];
    }
    radiance8(c, refracted_rays, refracted_w, refracted_sample, n_refracted, segment + 1, child,
              counters, scratch, rays_left);
    for (int j = 0; j < n_refracted; ++j) {
        int i = refracted_lane[j];
        out[i] += refracted_weight[i] * child[j];
    }
}

}  // namespace

image::Image render_whitted(const scene::Scene& scene, const WhittedOptions& options,
                            WhittedStats* stats) {
    TraceScene ts(scene);
    return render_whitted(ts, options, stats);
}

image::Image render_whitted(const TraceScene& ts, const WhittedOptions& options,
                            WhittedStats* stats) {
    if (options.aa < 1) throw std::invalid_argument("render_whitted: aa must be >= 1");
    const scene::Scene& scene = ts.scene();
    const int width = scene.image.width, height = scene.image.height;
    Context c(ts, options.limits);
    image::Image img(width, height);
    const int aa = options.aa;
    const float inv_aa = 1.0f / static_cast<float>(aa);
    const float inv_samples = inv_aa * inv_aa;
    std::atomic<uint64_t> secondary{0}, shadow{0}, pruned_weight{0}, pruned_budget{0};
    uint64_t max_sample_rays = 0;
    std::atomic<bool> stopped{false};
    auto stop_requested = [&] {
        if (options.stop == nullptr || *options.stop == 0) return false;
        stopped = true;
        return true;
    };
    std::mutex log_mutex;  // also guards max_sample_rays
    if (options.ray_log != nullptr) *options.ray_log = {};
    const CameraRays camera(scene.camera, width, height);

    auto render_tiles = [&] {
        tbb::parallel_for(
            tbb::blocked_range2d<int>(0, height, tile_size, 0, width, tile_size),
            [&](const tbb::blocked_range2d<int>& r) {
                if (stop_requested()) return;
                Counters counters;
                WhittedRayLog task_log;
                if (options.ray_log != nullptr) counters.log = &task_log;
                PacketScratch scratch;
                // The tile's samples in blocks of 4 x 2 pixels (8 coherent camera rays at
                // aa = 1), each pixel's aa x aa samples consecutive in (sy, sx) order, so that
                // every pixel sums its samples in the same order as one ray at a time.
                Ray rays[8];
                Color colors[8];
                int pixel_x[8], pixel_y[8];
                const Color ones[8] = {Color(1.0f), Color(1.0f), Color(1.0f), Color(1.0f),
                                       Color(1.0f), Color(1.0f), Color(1.0f), Color(1.0f)};
                const int samples[8] = {0, 1, 2, 3, 4, 5, 6, 7};
                int rays_left[8];
                uint64_t most_rays = 0;
                int k = 0;
                auto flush = [&] {
                    if (stop_requested()) {
                        k = 0;
                        return;
                    }
                    std::fill_n(rays_left, k, c.limits.ray_budget);
                    radiance8(c, rays, ones, samples, k, 1, colors, counters, scratch, rays_left);
                    for (int j = 0; j < k; ++j) {
                        most_rays = std::max(
                            most_rays, static_cast<uint64_t>(c.limits.ray_budget - rays_left[j]));
                        Color& px = img.at(pixel_x[j], pixel_y[j]);
                        // The first sample of a pixel starts its sum (the image is zeroed).
                        px += colors[j];
                    }
                    k = 0;
                };
                for (int by = r.rows().begin(); by < r.rows().end(); by += 2) {
                    for (int bx = r.cols().begin(); bx < r.cols().end(); bx += 4) {
                        for (int y = by; y < std::min(by + 2, r.rows().end()); ++y) {
                            for (int x = bx; x < std::min(bx + 4, r.cols().end()); ++x) {
                                for (int sy = 0; sy < aa; ++sy) {
                                    for (int sx = 0; sx < aa; ++sx) {
                                        // Sample (sx, sy) at the centre of its stratum.
                                        Vec2 film(static_cast<float>(x) +
                                                      (static_cast<float>(sx) + 0.5f) * inv_aa,
                                                  static_cast<float>(y) +
                                                      (static_cast<float>(sy) + 0.5f) * inv_aa);
                                        rays[k] = camera.ray(film);
                                        pixel_x[k] = x;
                                        pixel_y[k] = y;
                                        if (++k == 8) flush();
                                    }
                                }
                            }
                        }
                    }
                }
                if (k > 0) flush();
                if (aa > 1) {
                    for (int y = r.rows().begin(); y < r.rows().end(); ++y) {
                        for (int x = r.cols().begin(); x < r.cols().end(); ++x) {
                            img.at(x, y) *= inv_samples;
                        }
                    }
                }
                secondary += counters.secondary;
                shadow += counters.shadow;
                pruned_weight += counters.pruned_weight;
                pruned_budget += counters.pruned_budget;
                std::lock_guard lock(log_mutex);
                max_sample_rays = std::max(max_sample_rays, most_rays);
                if (options.ray_log != nullptr) {
                    WhittedRayLog& log = *options.ray_log;
                    log.rays.insert(log.rays.end(), task_log.rays.begin(), task_log.rays.end());
                    log.shadow_rays.insert(log.shadow_rays.end(), task_log.shadow_rays.begin(),
                                           task_log.shadow_rays.end());
                }
            },
            tbb::simple_partitioner());
    };
    if (options.threads > 0) {
        tbb::task_arena arena(options.threads);
        arena.execute(render_tiles);
    } else {
        render_tiles();
    }
    if (stats != nullptr) {
        stats->camera_rays = c.max_depth < 1
                                 ? 0
                                 : static_cast<uint64_t>(width) * static_cast<uint64_t>(height) *
                                       static_cast<uint64_t>(aa * aa);
        stats->secondary_rays = secondary.load();
        stats->shadow_rays = shadow.load();
        stats->pruned_by_weight = pruned_weight.load();
        stats->pruned_by_budget = pruned_budget.load();
        stats->max_sample_rays = max_sample_rays;
        stats->stopped = stopped.load();
    }
    return img;
}

WhittedExplanation explain_whitted(const scene::Scene& scene, int x, int y,
                                   const WhittedLimits& limits) {
    TraceScene ts(scene);
    Context c(ts, limits);
    WhittedExplanation e;
    e.x = x;
    e.y = y;
    Ray ray = primary_ray(scene.camera, scene.image.width, scene.image.height,
                          Vec2(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f));
    Counters counters;
    counters.rays_left = limits.ray_budget;
    e.color = radiance(c, ray, 1, counters, &e.nodes, Color(1.0f), "camera");
    e.limits = limits;
    e.rays = counters.secondary;
    e.pruned_by_weight = counters.pruned_weight;
    e.pruned_by_budget = counters.pruned_budget;
    return e;
}

}  // namespace illum::trace
