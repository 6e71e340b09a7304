#include "raster/explain.h"

#include "raster/pipeline.h"

#include <fmt/format.h>

#include <stdexcept>

namespace illum::raster {

namespace {

shading::LightTerm blend(const std::array<const shading::LightTerm*, 3>& t, const Vec3& w) {
    auto mix = [&w](auto a, auto b, auto c) { return w.x * a + w.y * b + w.z * c; };
    shading::LightTerm r;
    r.l = mix(t[0]->l, t[1]->l, t[2]->l);
    r.r_or_h = mix(t[0]->r_or_h, t[1]->r_or_h, t[2]->r_or_h);
    r.n_dot_l = mix(t[0]->n_dot_l, t[1]->n_dot_l, t[2]->n_dot_l);
    r.spec_cos = mix(t[0]->spec_cos, t[1]->spec_cos, t[2]->spec_cos);
    r.distance = mix(t[0]->distance, t[1]->distance, t[2]->distance);
    r.attenuation = mix(t[0]->attenuation, t[1]->attenuation, t[2]->attenuation);
    r.spot = mix(t[0]->spot, t[1]->spot, t[2]->spot);
    r.highlight = t[0]->highlight || t[1]->highlight || t[2]->highlight;
    r.ambient = mix(t[0]->ambient, t[1]->ambient, t[2]->ambient);
    r.diffuse = mix(t[0]->diffuse, t[1]->diffuse, t[2]->diffuse);
    r.specular = mix(t[0]->specular, t[1]->specular, t[2]->specular);
    return r;
}

/// Gouraud: each term of the three vertex breakdowns blended with the barycentric weights.
shading::Breakdown blend(const std::vector<Evaluation>& e, const Vec3& w) {
    const shading::Breakdown &a = e[0].breakdown, &b = e[1].breakdown, &c = e[2].breakdown;
    shading::Breakdown r;
    r.emission = w.x * a.emission + w.y * b.emission + w.z * c.emission;
    r.global_ambient = w.x * a.global_ambient + w.y * b.global_ambient + w.z * c.global_ambient;
    for (size_t i = 0; i < a.lights.size(); ++i) {
        r.lights.push_back(blend({&a.lights[i], &b.lights[i], &c.lights[i]}, w));
    }
    r.unclamped = w.x * a.unclamped + w.y * b.unclamped + w.z * c.unclamped;
    // The rasterizer interpolates the vertex colours, which the opengl model has clamped.
    r.total = w.x * a.total + w.y * b.total + w.z * c.total;
    return r;
}

}  // namespace

namespace {

/// render.shadows: the pixel's colour as the rasterizer computes it with shadow maps (the same
/// helpers, in the same order), and the terms scaled by each light's visibility.
void shadow_pixel(const scene::Scene& scene, detail::LightingContext ctx, ExplainResult& r) {
    ShadowMaps maps = ShadowMaps::plan(scene, ctx.lights);
    maps.draw(scene);
    ctx.shadows = &maps;
    r.shadows = true;
    const bool face_rule =
        r.shading == scene::ShadingMode::Flat && r.flat_rule == scene::FlatRule::Face;
    const Vec3 p = r.pixel.point.position;
    // The normal of the lookup's offset: the face's with the face rule, else the pixel's.
    const Vec3 n = face_rule ? r.evaluations[0].point.normal : r.pixel.point.normal;
    const size_t n_terms = ctx.lights.size() + 1;
    r.visibility.clear();
    for (size_t i = 0; i < ctx.lights.size(); ++i) r.visibility.push_back(maps.visibility(i, p, n));

    shading::SplitColor lit;
    if (r.shading == scene::ShadingMode::Phong) {
        lit = ctx.shade_split(p, n, r.material);
    } else {
        auto apart = [&](const Evaluation& e) {
            std::vector<shading::SplitColor> t(n_terms);
            ctx.shade_apart(e.point.position, e.point.normal, r.material, t);
            return t;
        };
        std::vector<shading::SplitColor> terms;
        if (r.shading == scene::ShadingMode::Gouraud) {
            const auto t0 = apart(r.evaluations[0]), t1 = apart(r.evaluations[1]),
                       t2 = apart(r.evaluations[2]);
            const Vec3& w = r.barycentric;
            for (size_t k = 0; k < n_terms; ++k) {
                terms.push_back(
                    {w.x * t0[k].primary + w.y * t1[k].primary + w.z * t2[k].primary,
                     w.x * t0[k].secondary + w.y * t1[k].secondary + w.z * t2[k].secondary});
            }
        } else {
            terms = apart(r.evaluations[0]);
        }
        lit = ctx.shadowed_sum(terms, p, n);
    }
    r.split = lit;
    r.color = ctx.modulate(lit, r.textured ? r.texel : Color(1.0f));
    // The terms as shown: each light's diffuse and specular part times its visibility.
    shading::Breakdown& b = r.terms;
    b.unclamped = b.emission + b.global_ambient;
    for (size_t i = 0; i < b.lights.size(); ++i) {
        shading::LightTerm& t = b.lights[i];
        if (t.diffuse != Color(0.0f) || t.specular != Color(0.0f)) {
            t.diffuse *= r.visibility[i];
            t.specular *= r.visibility[i];
        }
        b.unclamped += t.sum();
    }
    b.total = r.model == scene::IlluminationModel::OpenGL ? clamp01(b.unclamped) : b.unclamped;
}

}  // namespace

ExplainResult explain_pixel(Rasterizer& rasterizer, const scene::Scene& scene, int x, int y,
                            const RasterOptions& options) {
    if (x < 0 || y < 0 || x >= scene.image.width || y >= scene.image.height) {
        throw std::out_of_range(fmt::format("pixel ({}, {}) is outside the {}x{} image", x, y,
                                            scene.image.width, scene.image.height));
    }
    ExplainResult r;
    r.x = x;
    r.y = y;
    r.shading = scene.render.shading;
    r.model = scene.render.model;
    r.flat_rule = scene.render.flat_rule;
    r.two_sided = scene.render.two_sided;
    r.local_viewer = scene.render.local_viewer;
    r.color = scene.image.background;

    RasterOptions probe_options = options;
    probe_options.aa = 1;
    std::optional<PixelProbe> probe = rasterizer.probe(scene, x, y, probe_options);
    if (!probe) return r;

    const scene::Object& object = scene.objects.at(probe->object);
    r.hit = true;
    r.object = probe->object;
    r.object_name = object.name;
    r.triangle = probe->triangle;
    for (uint32_t k = 0; k < 3; ++k) r.vertices[k] = object.mesh.indices[3 * probe->triangle + k];
    r.barycentric = probe->barycentric;
    r.back_facing = probe->back_facing;
    r.depth = probe->depth;
    r.material_index = object.material;
    // The rasterizer's own helpers, so that the two cannot drift apart.
    const detail::LightingContext ctx = detail::LightingContext::from_scene(scene);
    const bool flip = r.back_facing && ctx.two_sided;  // two-sided: back faces lit with -n
    r.material = ctx.material(scene, object.material, flip);
    r.back_material = flip && scene.materials.at(object.material).back.has_value();
    const detail::ObjectTransform transform(object);
    for (size_t k = 0; k < 3; ++k) {
        uint32_t v = r.vertices[k];
        r.triangle_vertices[k] = {transform.position(object.mesh.positions[v]),
                                  transform.normal(object.mesh.normals[v])};
    }
    auto evaluate = [&](SurfacePoint s) {
        if (flip) s.normal = -s.normal;
        Evaluation e;
        e.point = s;
        e.view = ctx.viewer.view_vector(s.position);
        e.breakdown = shading::shade_explained(ctx.settings, s.position, s.normal, e.view,
                                               r.material, ctx.lights);
        e.split = shading::shade_split(ctx.settings, s.position, s.normal, e.view, r.material,
                                       ctx.lights);
        return e;
    };
    const std::array<WorldVertex, 3>& tri = r.triangle_vertices;
    const Vec3& w = r.barycentric;

    // The point the pixel shows; phong shading evaluates the model here.
    Vec3 p = w.x * tri[0].position + w.y * tri[1].position + w.z * tri[2].position;
    Vec3 n = glm::normalize(w.x * tri[0].normal + w.y * tri[1].normal + w.z * tri[2].normal);
    r.pixel = evaluate({p, n});
    switch (r.shading) {
        case scene::ShadingMode::Flat: {
            SurfacePoint s;
            if (r.flat_rule == scene::FlatRule::Provoking) {
                s = {tri[2].position, tri[2].normal};  // GL_FLAT: the last vertex provokes
            } else {
                detail::FacePoint f =
                    detail::face_point(tri[0].position, tri[1].position, tri[2].position);
                s = {f.centroid, f.normal};
            }
            r.evaluations.push_back(evaluate(s));
            r.terms = r.evaluations[0].breakdown;
            break;
        }
        case scene::ShadingMode::Gouraud:
            for (const WorldVertex& v : tri) {
                r.evaluations.push_back(evaluate({v.position, v.normal}));
            }
            r.terms = blend(r.evaluations, w);
            break;
        case scene::ShadingMode::Phong:
            r.evaluations.push_back(r.pixel);
            r.terms = r.pixel.breakdown;
            break;
    }
    r.color = r.terms.total;
    if (probe->textured) {
        r.textured = true;
        r.texture_name = scene.textures[static_cast<size_t>(r.material.texture.index)].name;
        r.uv = probe->uv;
        r.duv_dx = probe->duv_dx;
        r.duv_dy = probe->duv_dy;
        r.lod = probe->lod;
        r.texel = probe->texel;
        if (r.shading == scene::ShadingMode::Gouraud) {
            const auto& e = r.evaluations;
            r.split.primary =
                w.x * e[0].split.primary + w.y * e[1].split.primary + w.z * e[2].split.primary;
            r.split.secondary = w.x * e[0].split.secondary + w.y * e[1].split.secondary +
                                w.z * e[2].split.secondary;
        } else {
            r.split = r.evaluations[0].split;
        }
        r.color = ctx.modulate(r.split, r.texel);
    }
    if (scene.render.shadows) shadow_pixel(scene, ctx, r);
    return r;
}
ExplainResult explain_pixel(const scene::Scene& scene, int x, int y, const RasterOptions& options) {
    Rasterizer rasterizer;
    return explain_pixel(rasterizer, scene, x, y, options);
}

}  // namespace illum::raster
