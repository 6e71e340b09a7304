// How `illum explain` shows a raster::ExplainResult: the lecture's equation filled in with
// numbers (text), or one JSON object for scripts and tests.
#pragma once

#include "raster/explain.h"
#include "scene/scene.h"

#include <string>

namespace illum::report {

struct ReportContext {
    std::string scene_file;  ///< as the user named it
    int aa = 1;              ///< the --aa the render would use (explain shows the centre sample)
};

/// The human report: several aligned sections, ending in a newline.
std::string explain_text(const raster::ExplainResult& r, const scene::Scene& scene,
                         const ReportContext& ctx);

/// One JSON object, ending in a newline. Fields (vectors and colours are [x, y, z] arrays):
///   pixel [x, y], hit; when hit is false only background and total (= color) follow.
///   object {index, name, shape}, triangle, vertices [3], barycentric, back_facing, depth,
///   shading, model, flat_rule, local_viewer, two_sided, material {...},
///   position, normal, view: where the model was evaluated for flat and phong shading; for
///     gouraud the interpolated point of the pixel (the model ran at the vertices instead);
///   lights[]: {index, name, kind, l, r (phong) or h (blinn-phong, opengl), n_dot_l,
///     r_dot_v or n_dot_h, distance, attenuation, spot, highlight, ambient, diffuse, specular,
///     sum} -- for gouraud the barycentric blend of the vertices' values;
///   emission, global_ambient, unclamped, total (= color, what the pixel gets), color;
///   evaluations[]: each evaluation of the model {weight, position, normal, view, lights,
///     emission, global_ambient, unclamped, total}: one for flat and phong, three for gouraud.
std::string explain_json(const raster::ExplainResult& r, const scene::Scene& scene);

}  // namespace illum::report
