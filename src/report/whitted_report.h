// The report of `illum explain --renderer whitted`: the ray tree of one pixel as text or JSON.
#pragma once

#include "scene/scene.h"
#include "trace/whitted.h"

#include <string>

namespace illum::report {

using trace::WhittedExplanation;

/// The report of `illum explain --renderer whitted`: text, and one JSON object (both end in a
/// newline). JSON: {"renderer": "whitted", "pixel": [x, y], "color": [...], "max_depth": N,
/// "model", "min_weight", "ray_budget", "rays", "pruned_by_weight", "pruned_by_budget",
/// "nodes": [{segment, kind, weight, origin, direction, beyond_max_depth, pruned (null,
/// "weight" or "ray_budget"), hit, (when hit:) object {index, name,
/// shape}, material, t, position, normal, front_face, textured, texel, emission,
/// global_ambient, lights [{index, name, n_dot_l, ambient, diffuse, specular, shadow_ray,
/// visible}], local, reflectivity, transmission, cos_i, eta, fresnel,
/// total_internal_reflection, reflected_weight, refracted_weight, reflected_child,
/// refracted_child, reflected_pruned, refracted_pruned, reflected, refracted, radiance}]}.
std::string whitted_explain_text(const WhittedExplanation& e, const scene::Scene& scene);
std::string whitted_explain_json(const WhittedExplanation& e, const scene::Scene& scene);

}  // namespace illum::report
