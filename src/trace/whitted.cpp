#include "trace/whitted.h"

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <stdexcept>

#include "shading/optics.h"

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

    explicit Context(const TraceScene& t)
        : ts(t), scene(t.scene()), lights(shading::prepare_lights(t.scene().lights)),
          max_depth(t.scene().render.max_depth) {
        settings.model = scene.render.model;
        settings.global_ambient = scene.render.global_ambient;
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

struct Counters {
    uint64_t secondary = 0;
    uint64_t shadow = 0;
};

/// The shadow ray from p (geometric normal ng) towards a light, under the Whitted rule.
bool light_visible(const Context& c, const Vec3& p, const Vec3& ng,
                   const shading::PreparedLight& light, Counters& counters) {
    ++counters.shadow;
    Ray r;
    if (light.directional) {
        r.direction = light.position;  // unit, towards the light
        r.origin = offset_ray_origin(p, ng, r.direction);
    } else {
        Vec3 to_light = light.position - p;
        r.origin = offset_ray_origin(p, ng, to_light);
        Vec3 from_origin = light.position - r.origin;
        float dist = glm::length(from_origin);
        if (!(dist > 0.0f)) return true;
        r.direction = from_origin / dist;
        r.tmax = dist;
    }
    return !c.ts.occluded(r, Occluders::Opaque);
}

Color radiance(const Context& c, const Ray& ray, int segment, Counters& counters,
               std::vector<WhittedNode>* record, Color weight, const char* kind);

/// The radiance of a reflected or refracted ray leaving p in direction dir.
Color trace_child(const Context& c, const Vec3& p, const Vec3& ng, const Vec3& dir, int segment,
                  Counters& counters, std::vector<WhittedNode>* record, Color weight,
                  const char* kind, int& child_index) {
    ++counters.secondary;
    Ray r;
    r.origin = offset_ray_origin(p, ng, dir);
    r.direction = dir;
    bool keep = record != nullptr && segment + 1 <= max_explained_segments;
    if (keep) child_index = static_cast<int>(record->size());
    return radiance(c, r, segment + 1, counters, keep ? record : nullptr, weight, kind);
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
    std::optional<SurfaceHit> hit = c.ts.intersect(ray);
    if (!hit) {
        if (record != nullptr) (*record)[node].radiance = c.scene.image.background;
        return c.scene.image.background;
    }
    const SurfaceHit& h = *hit;
    const scene::Material& m = c.scene.materials[h.material];
    // Whitted lights the side the ray arrives on: both normals turned towards the ray.
    Vec3 ng = h.front_face ? h.geometric_normal : -h.geometric_normal;
    Vec3 n = h.front_face ? h.shading_normal : -h.shading_normal;
    Vec3 v = -ray.direction;

    bool record_lights = record != nullptr;
    std::vector<WhittedLight> light_records;
    if (record_lights) light_records.resize(c.lights.size());
    auto visible = [&](size_t i, const shading::LightTerm&) {
        bool vis = light_visible(c, h.position, ng, c.lights[i], counters);
        if (record_lights) {
            light_records[i].shadow_ray = true;
            light_records[i].visible = vis;
        }
        return vis;
    };
    shading::SplitColor split =
        shading::shade_split_shadowed(c.settings, h.position, n, v, m, c.lights, visible);
    Color texel(1.0f);
    const scene::Texture* tex = c.texture(h, m);
    if (tex != nullptr) {
        // Rays have no screen-space derivatives: level of detail 0 (the finest level).
        texel = tex->sample(m.texture.sampler, h.uv * m.texture.scale + m.texture.offset, 0.0f);
    }
    Color local = shading::modulate(c.settings.model, split, texel);
    Color result = local;

    // Reflection and refraction weights: R + T F and T (1 - F).
    Color reflected_weight = m.reflectivity;
    Color refracted_weight(0.0f);
    float cos_i = glm::clamp(glm::dot(v, n), 0.0f, 1.0f);
    float eta = 1.0f, fresnel = 0.0f;
    bool tir = false;
    bool transmissive = m.transmission != Color(0.0f);
    if (transmissive) {
        eta = h.front_face ? m.ior : 1.0f / m.ior;
        shading::FresnelTerms f = shading::fresnel_dielectric_terms(cos_i, eta);
        fresnel = f.unpolarised();
        tir = f.total_internal_reflection;
        reflected_weight += m.transmission * fresnel;
        refracted_weight = m.transmission * (1.0f - fresnel);
    }
    int reflected_child = -1, refracted_child = -1;
    Color reflected(0.0f), refracted(0.0f);
    if (reflected_weight != Color(0.0f)) {
        Vec3 dir = shading::reflect(ray.direction, n);
        reflected = trace_child(c, h.position, ng, dir, segment, counters, record,
                                weight * reflected_weight, "reflected", reflected_child);
        result += reflected_weight * reflected;
    }
    if (refracted_weight != Color(0.0f) && !tir) {
        if (std::optional<Vec3> dir = shading::refract(ray.direction, n, eta)) {
            refracted = trace_child(c, h.position, ng, *dir, segment, counters, record,
                                    weight * refracted_weight, "refracted", refracted_child);
            result += refracted_weight * refracted;
        }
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
            light_records[i].index = i;
            light_records[i].term =
                shading::light_term(c.settings.model, h.position, n, v, m, c.lights[i]);
        }
        rec.lights = std::move(light_records);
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
        rec.reflected = reflected;
        rec.refracted = refracted;
        rec.radiance = result;
    }
    return result;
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
    image::Image img(width, height);
    Context c(ts);
    const int aa = options.aa;
    const float inv_aa = 1.0f / static_cast<float>(aa);
    const float inv_samples = inv_aa * inv_aa;
    std::atomic<uint64_t> secondary{0}, shadow{0};
    const CameraRays camera(scene.camera, width, height);

    auto render_tiles = [&] {
        tbb::parallel_for(
            tbb::blocked_range2d<int>(0, height, tile_size, 0, width, tile_size),
            [&](const tbb::blocked_range2d<int>& r) {
                Counters counters;
                for (int y = r.rows().begin(); y < r.rows().end(); ++y) {
                    for (int x = r.cols().begin(); x < r.cols().end(); ++x) {
                        Color sum(0.0f);
                        for (int sy = 0; sy < aa; ++sy) {
                            for (int sx = 0; sx < aa; ++sx) {
                                // Sample (sx, sy) at the centre of its stratum.
                                Vec2 film(static_cast<float>(x) +
                                              (static_cast<float>(sx) + 0.5f) * inv_aa,
                                          static_cast<float>(y) +
                                              (static_cast<float>(sy) + 0.5f) * inv_aa);
                                Ray ray = camera.ray(film);
                                sum += radiance(c, ray, 1, counters, nullptr, Color(1.0f),
                                                "camera");
                            }
                        }
                        img.at(x, y) = aa == 1 ? sum : sum * inv_samples;
                    }
                }
                secondary += counters.secondary;
                shadow += counters.shadow;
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
        stats->camera_rays = static_cast<uint64_t>(width) * static_cast<uint64_t>(height) *
                             static_cast<uint64_t>(aa * aa);
        stats->secondary_rays = secondary.load();
        stats->shadow_rays = shadow.load();
    }
    return img;
}

WhittedExplanation explain_whitted(const scene::Scene& scene, int x, int y) {
    TraceScene ts(scene);
    Context c(ts);
    WhittedExplanation e;
    e.x = x;
    e.y = y;
    Ray ray = primary_ray(scene.camera, scene.image.width, scene.image.height,
                          Vec2(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f));
    Counters counters;
    e.color = radiance(c, ray, 1, counters, &e.nodes, Color(1.0f), "camera");
    return e;
}

}  // namespace illum::trace
