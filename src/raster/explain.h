// `illum explain`'s engine: what the rasterizer evaluates at one pixel, term by term.
//
// It finds the visible triangle with Rasterizer::probe and then redoes, for that pixel only,
// the rasterizer's shading with shading::shade_explained, so every intermediate value can be
// shown. It lives in the raster layer because it must follow the raster's shading rules
// exactly; it uses the same helpers as the rasterizer (raster/pipeline.h), and the rules are:
//
//   - lighting happens in world space;
//   - a vertex normal goes to world space by the inverse transpose of world_from_object and is
//     renormalised (GL_NORMALIZE);
//   - phong shading: the world position and the world normal are interpolated with the
//     perspective-correct barycentrics, the normal renormalised, the model evaluated there;
//   - gouraud shading: the model is evaluated at each of the three vertices and the colours are
//     interpolated with the same barycentrics;
//   - flat, face rule: one evaluation at the centroid of the world-space triangle with its face
//     normal normalize(cross(b - a, c - a)) (counter-clockwise = front);
//   - flat, provoking rule: one evaluation at the triangle's last vertex with its normal (GL_FLAT);
//   - two_sided: a back-facing triangle is lit with -n (every normal above negated);
//   - textured: the lit colour is split (shading::shade_split; gouraud interpolates both parts)
//     and the texel, sampled at the pixel, modulates the primary part (shading::modulate);
//   - v = shading::Viewer{camera.eye, camera.backward(), render.local_viewer}.view_vector(p);
//   - shadows: each light's diffuse and specular terms scaled by its visibility at the pixel,
//     the terms kept apart per light for gouraud and flat (raster/shadow_map.h).
#pragma once

#include "core/color.h"
#include "core/math.h"
#include "raster/rasterizer.h"
#include "scene/scene.h"
#include "shading/illumination.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace illum::raster {

/// One vertex of a triangle in world space, as the rasterizer lights it.
struct WorldVertex {
    Vec3 position{0.0f};
    Vec3 normal{0.0f};  ///< world_from_object's inverse transpose applied, renormalised
};

/// Where the model is evaluated and with which normal.
struct SurfacePoint {
    Vec3 position{0.0f};
    Vec3 normal{0.0f};  ///< unit; already negated for a back face under two-sided lighting
};

// ---- explain -----------------------------------------------------------------------------------

/// One evaluation of the illumination model: its inputs and the term-by-term result.
struct Evaluation {
    SurfacePoint point;  ///< world position and the normal the model saw (after two-sided)
    Vec3 view{0.0f};     ///< unit v from the point towards the eye
    shading::Breakdown breakdown;
    shading::SplitColor split;  ///< the same colour split for texturing (shade_split)
};

/// Everything the rasterizer computes for one pixel, with every intermediate value.
struct ExplainResult {
    int x = 0, y = 0;   ///< the pixel (row 0 at the top)
    bool hit = false;   ///< false: the background shows; only `color` is meaningful then
    Color color{0.0f};  ///< what `render` writes at this pixel (before encoding), aa = 1

    uint32_t object = 0;  ///< index into Scene::objects
    std::string object_name;
    uint32_t triangle = 0;               ///< triangle index in the object's mesh
    std::array<uint32_t, 3> vertices{};  ///< the triangle's vertex indices, in order
    Vec3 barycentric{0.0f};              ///< perspective-correct weights of those vertices
    bool back_facing = false;
    float depth = 0.0f;  ///< window depth in [0, 1]

    scene::ShadingMode shading = scene::ShadingMode::Phong;
    scene::IlluminationModel model = scene::IlluminationModel::Phong;
    scene::FlatRule flat_rule = scene::FlatRule::Face;
    bool two_sided = false;
    bool local_viewer = false;
    uint32_t material_index = 0;
    /// The material as the side shown is lit: the back material's colours (back_material) on a
    /// back face with two_sided on, when the material has them.
    scene::Material material;
    bool back_material = false;

    /// The world-space triangle (normals as transformed, before any two-sided flip).
    std::array<WorldVertex, 3> triangle_vertices{};
    /// The point the pixel shows: interpolated position and (renormalised, two-sided) normal,
    /// and v there. For phong shading this is where the model is evaluated.
    Evaluation pixel;
    /// flat and phong: one evaluation (flat: at the centroid or the provoking vertex; phong:
    /// equal to `pixel`). gouraud: three, one per vertex, weighted by `barycentric`.
    std::vector<Evaluation> evaluations;
    /// The terms that make up `color`: for flat and phong the single evaluation's breakdown;
    /// for gouraud each colour term is the barycentric blend of the vertices' terms (and the
    /// scalars and vectors are blended too, for display), `unclamped` the blend of the vertices'
    /// unclamped sums and `total` the blend of their totals, i.e. `color`. With the opengl model
    /// each vertex is clamped before blending, so `total` may differ from the sum of the terms.
    shading::Breakdown terms;

    /// Textured objects: the texture sample, and the colour split it modulates. Then
    /// color = primary * texel + secondary (GL_MODULATE with the separate specular colour).
    bool textured = false;
    std::string texture_name;
    Vec2 uv{0.0f};  ///< interpolated texture coordinate (before scale and offset)
    Vec2 duv_dx{0.0f}, duv_dy{0.0f};
    float lod = 0.0f;  ///< OpenGL's lambda
    Color texel{1.0f};
    shading::SplitColor split;  ///< for gouraud, the barycentric blend of the vertices' splits

    /// render.shadows: per light, the fraction of it that reaches the pixel's point through its
    /// shadow map (ShadowMaps::visibility at pixel.point, with the face normal under the flat
    /// face rule). Each light's diffuse and specular terms in `terms` (and `split`) are then
    /// scaled by it, and `total` is their sum, clamped at the pixel for opengl; the
    /// evaluations keep the unshadowed terms the rasterizer interpolates.
    bool shadows = false;
    std::vector<float> visibility;
};

/// Explains pixel (x, y) of `scene` rendered with `options` (anti-aliasing is ignored: the
/// explanation is for the sample at the pixel centre). (x, y) must lie inside the image;
/// throws std::out_of_range otherwise.
ExplainResult explain_pixel(Rasterizer& rasterizer, const scene::Scene& scene, int x, int y,
                            const RasterOptions& options = {});
ExplainResult explain_pixel(const scene::Scene& scene, int x, int y,
                            const RasterOptions& options = {});

}  // namespace illum::raster
