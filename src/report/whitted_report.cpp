// The text and JSON reports of `illum explain --renderer whitted`.
#include "report/whitted_report.h"

#include "report/json.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace illum::report {

using namespace trace;

namespace {

std::string vec(const Vec3& v) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", v.x, v.y, v.z); }
std::string vec2(const Vec2& v) { return fmt::format("({:.6g}, {:.6g})", v.x, v.y); }

std::string light_name(const scene::Scene& scene, size_t i) {
    const std::string& name = scene.lights[i].name;
    return name.empty() ? fmt::format("light[{}]", i) : name;
}

float max_channel(const Color& c) { return std::max({c.x, c.y, c.z}); }

/// Why a ray was not traced, in words.
std::string prune_reason(WhittedPrune p, const Color& weight, const WhittedLimits& limits) {
    if (p == WhittedPrune::Weight) {
        return fmt::format("pruned: weight {:.6g} (largest channel) below min_weight {:.6g}",
                           max_channel(weight), limits.min_weight);
    }
    return fmt::format(
        "pruned: its camera sample's ray budget ({} reflected and refracted "
        "rays) is spent",
        limits.ray_budget);
}

/// " (ray [k])", " (ray [k], pruned: ...)", " (pruned: ...)" or "" after a child's weight.
std::string child_note(int child, WhittedPrune pruned, const Color& parent_weight,
                       const Color& weight, const WhittedLimits& limits) {
    std::string why =
        pruned == WhittedPrune::None ? "" : prune_reason(pruned, parent_weight * weight, limits);
    if (child >= 0) return fmt::format(" (ray [{}]{}{})", child, why.empty() ? "" : ", ", why);
    return why.empty() ? "" : fmt::format(" ({})", why);
}

const char* prune_json(WhittedPrune p) {
    return p == WhittedPrune::Weight   ? "\"weight\""
           : p == WhittedPrune::Budget ? "\"ray_budget\""
                                       : "null";
}

}  // namespace

std::string whitted_explain_text(const WhittedExplanation& e, const scene::Scene& scene) {
    std::string s = fmt::format("pixel ({}, {}), Whitted ray tracer, model {}, max_depth {}\n", e.x,
                                e.y, scene::to_string(scene.render.model), scene.render.max_depth);
    s += "  I = local + R L(reflected) + T (F L(reflected) + (1 - F) L(refracted))\n";
    s += fmt::format(
        "  pruning: a child ray is not traced (black) when its weight's largest channel is below "
        "{:.6g}{} or its camera sample has traced {} reflected and refracted rays\n",
        e.limits.min_weight,
        e.limits.min_weight > 0.0f ? fmt::format(" (1/{:.6g})", 1.0f / e.limits.min_weight) : "",
        e.limits.ray_budget);
    for (size_t k = 0; k < e.nodes.size(); ++k) {
        const WhittedNode& n = e.nodes[k];
        std::string indent(static_cast<size_t>(2 * n.segment), ' ');
        s += fmt::format("\n{}[{}] {} ray, segment {}, weight {}\n", indent, k, n.kind, n.segment,
                         vec(n.weight));
        s += fmt::format("{}  origin {} direction {}\n", indent, vec(n.ray.origin),
                         vec(n.ray.direction));
        if (n.beyond_max_depth) {
            s += fmt::format("{}  beyond max_depth {}: black\n", indent, scene.render.max_depth);
            continue;
        }
        if (n.pruned != WhittedPrune::None) {
            s += fmt::format("{}  {}: not traced, black\n", indent,
                             prune_reason(n.pruned, n.weight, e.limits));
            continue;
        }
        if (!n.hit) {
            s += fmt::format("{}  misses everything: background {}\n", indent, vec(n.radiance));
            continue;
        }
        const SurfaceHit& h = *n.hit;
        const scene::Object& obj = scene.objects[h.object];
        const scene::Material& m = scene.materials[h.material];
        const bool back_material = !h.front_face && scene.render.two_sided && m.back;
        s += fmt::format("{}  hits object {} \"{}\" ({}{}) at t = {:.6g}, material \"{}\"{}\n",
                         indent, h.object, obj.name, scene::to_string(obj.shape),
                         obj.shape == scene::ShapeKind::Sphere
                             ? ", analytic"
                             : fmt::format(", triangle {}", h.primitive),
                         h.t, m.name, back_material ? " (its back)" : "");
        s += fmt::format("{}  p = {}  n = {} ({} side)  v = {}\n", indent, vec(h.position),
                         vec(n.normal), h.front_face ? "front" : "back", vec(n.view));
        if (n.textured) {
            s += fmt::format("{}  texture at uv {}: texel {}\n", indent, vec2(h.uv), vec(n.texel));
        }
        s += fmt::format("{}  emission {} + global ambient * ka {}\n", indent, vec(n.emission),
                         vec(n.global_ambient));
        for (const WhittedLight& l : n.lights) {
            std::string shadow = !l.shadow_ray ? "no shadow ray (no diffuse or specular term)"
                                 : l.visible   ? "shadow ray: visible"
                                               : "shadow ray: BLOCKED (ambient only)";
            // A pbr material's two parts: the base colour's (tinted) and the rest (untinted).
            const bool pbr = m.pbr.has_value();
            s += fmt::format("{}  {}: n.l = {:.6g}; {}; ambient {} {} {} {} {}{}\n", indent,
                             light_name(scene, l.index), l.term.n_dot_l, shadow,
                             vec(l.term.ambient), pbr ? "tinted" : "diffuse", vec(l.term.diffuse),
                             pbr ? "untinted" : "specular", vec(l.term.specular),
                             l.shadow_ray && !l.visible
                                 ? (pbr ? " (both dropped)" : " (diffuse and specular dropped)")
                                 : "");
        }
        s += fmt::format("{}  local = {}\n", indent, vec(n.local));
        if (n.transmission != Color(0.0f)) {
            s += fmt::format(
                "{}  dielectric: cos_i = {:.6g}, eta = n_t/n_i = {:.6g}, Fresnel F = {:.6g}{}\n",
                indent, n.cos_i, n.eta, n.fresnel,
                n.total_internal_reflection ? " (total internal reflection)" : "");
        }
        if (n.reflected_weight != Color(0.0f)) {
            s += fmt::format("{}  reflected: weight R + T F = {} x L = {}{}\n", indent,
                             vec(n.reflected_weight), vec(n.reflected),
                             child_note(n.reflected_child, n.reflected_pruned, n.weight,
                                        n.reflected_weight, e.limits));
        }
        if (n.refracted_weight != Color(0.0f)) {
            s += fmt::format("{}  refracted: weight T (1 - F) = {} x L = {}{}\n", indent,
                             vec(n.refracted_weight), vec(n.refracted),
                             child_note(n.refracted_child, n.refracted_pruned, n.weight,
                                        n.refracted_weight, e.limits));
        }
        s += fmt::format("{}  I = {}\n", indent, vec(n.radiance));
    }
    s += fmt::format(
        "\nthe whole tree: {} reflected and refracted rays traced; pruned: {} by weight, {} by "
        "the ray budget\n",
        e.rays, e.pruned_by_weight, e.pruned_by_budget);
    s += fmt::format("colour {} (linear; rays deeper than segment {} are not listed)\n",
                     vec(e.color), max_explained_segments);
    return s;
}

std::string whitted_explain_json(const WhittedExplanation& e, const scene::Scene& scene) {
    std::string s = fmt::format(
        "{{\"renderer\": \"whitted\", \"pixel\": [{}, {}], \"color\": {}, \"max_depth\": {}, "
        "\"model\": {}, \"min_weight\": {}, \"ray_budget\": {}, \"rays\": {}, "
        "\"pruned_by_weight\": {}, \"pruned_by_budget\": {}, \"nodes\": [",
        e.x, e.y, json_vec(e.color), scene.render.max_depth,
        json_string(scene::to_string(scene.render.model)), json_number(e.limits.min_weight),
        e.limits.ray_budget, e.rays, e.pruned_by_weight, e.pruned_by_budget);
    for (size_t k = 0; k < e.nodes.size(); ++k) {
        const WhittedNode& n = e.nodes[k];
        if (k > 0) s += ", ";
        s += fmt::format(
            "{{\"segment\": {}, \"kind\": {}, \"weight\": {}, \"origin\": {}, \"direction\": {}, "
            "\"beyond_max_depth\": {}, \"pruned\": {}, \"hit\": {}",
            n.segment, json_string(n.kind), json_vec(n.weight), json_vec(n.ray.origin),
            json_vec(n.ray.direction), n.beyond_max_depth, prune_json(n.pruned), n.hit.has_value());
        if (n.hit) {
            const SurfaceHit& h = *n.hit;
            const scene::Object& obj = scene.objects[h.object];
            const scene::Material& m = scene.materials[h.material];
            s += fmt::format(
                ", \"object\": {{\"index\": {}, \"name\": {}, \"shape\": {}}}, \"triangle\": {}, "
                "\"material\": {{\"index\": {}, \"name\": {}}}, \"t\": {}, \"position\": {}, "
                "\"normal\": {}, \"view\": {}, \"front_face\": {}, \"uv\": {}, \"textured\": {}, "
                "\"texel\": {}, \"emission\": {}, \"global_ambient\": {}, \"lights\": [",
                h.object, json_string(obj.name), json_string(scene::to_string(obj.shape)),
                h.primitive, h.material, json_string(m.name), json_number(h.t),
                json_vec(h.position), json_vec(n.normal), json_vec(n.view), h.front_face,
                json_vec(h.uv), n.textured, json_vec(n.texel), json_vec(n.emission),
                json_vec(n.global_ambient));
            for (size_t i = 0; i < n.lights.size(); ++i) {
                const WhittedLight& l = n.lights[i];
                if (i > 0) s += ", ";
                s += fmt::format(
                    "{{\"index\": {}, \"name\": {}, \"l\": {}, \"n_dot_l\": {}, \"ambient\": {}, "
                    "\"diffuse\": {}, \"specular\": {}, \"shadow_ray\": {}, \"visible\": {}}}",
                    l.index, json_string(light_name(scene, l.index)), json_vec(l.term.l),
                    json_number(l.term.n_dot_l), json_vec(l.term.ambient), json_vec(l.term.diffuse),
                    json_vec(l.term.specular), l.shadow_ray, l.visible);
            }
            s += fmt::format(
                "], \"local\": {}, \"reflectivity\": {}, \"transmission\": {}, \"cos_i\": {}, "
                "\"eta\": {}, \"fresnel\": {}, \"total_internal_reflection\": {}, "
                "\"reflected_weight\": {}, \"refracted_weight\": {}, \"reflected_child\": {}, "
                "\"refracted_child\": {}, \"reflected_pruned\": {}, \"refracted_pruned\": {}, "
                "\"reflected\": {}, \"refracted\": {}",
                json_vec(n.local), json_vec(n.reflectivity), json_vec(n.transmission),
                json_number(n.cos_i), json_number(n.eta), json_number(n.fresnel),
                n.total_internal_reflection, json_vec(n.reflected_weight),
                json_vec(n.refracted_weight), n.reflected_child, n.refracted_child,
                prune_json(n.reflected_pruned), prune_json(n.refracted_pruned),
                json_vec(n.reflected), json_vec(n.refracted));
        }
        s += fmt::format(", \"radiance\": {}}}", json_vec(n.radiance));
    }
    s += "]}\n";
    return s;
}

}  // namespace illum::report
