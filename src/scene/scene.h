// The scene: a plain value that loaders fill in and renderers read (ARCHITECTURE.md).
#pragma once

#include "core/color.h"
#include "core/enum_names.h"
#include "core/math.h"
#include "core/sampler.h"
#include "core/source_loc.h"
#include "scene/camera.h"
#include "scene/light.h"
#include "scene/material.h"
#include "scene/mesh.h"
#include "scene/normals.h"
#include "scene/subdivision.h"
#include "scene/texture.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace illum::scene {

using illum::Encoding;  // core/color.h: how an image stores its colours
using illum::to_string;
enum class ShadingMode { Flat, Gouraud, Phong };
enum class IlluminationModel { Phong, BlinnPhong, Lambert, OpenGL };
enum class FlatRule { Face, Provoking };
enum class ShapeKind { Sphere, Plane, Cube, Mesh };

// The scene-file spellings.
inline constexpr EnumName<ShadingMode> shading_mode_names[] = {
    {"flat", ShadingMode::Flat},
    {"gouraud", ShadingMode::Gouraud},
    {"phong", ShadingMode::Phong},
};
constexpr EnumTable<ShadingMode> names_of(ShadingMode) { return shading_mode_names; }
inline std::string to_string(ShadingMode value) { return std::string(enum_name(value)); }
inline constexpr EnumName<IlluminationModel> illumination_model_names[] = {
    {"phong", IlluminationModel::Phong},
    {"blinn-phong", IlluminationModel::BlinnPhong},
    {"lambert", IlluminationModel::Lambert},
    {"opengl", IlluminationModel::OpenGL},
};
constexpr EnumTable<IlluminationModel> names_of(IlluminationModel) {
    return illumination_model_names;
}
inline std::string to_string(IlluminationModel value) { return std::string(enum_name(value)); }
inline constexpr EnumName<FlatRule> flat_rule_names[] = {
    {"face", FlatRule::Face},
    {"provoking", FlatRule::Provoking},
};
constexpr EnumTable<FlatRule> names_of(FlatRule) { return flat_rule_names; }
inline std::string to_string(FlatRule value) { return std::string(enum_name(value)); }
inline constexpr EnumName<ShapeKind> shape_kind_names[] = {
    {"sphere", ShapeKind::Sphere},
    {"plane", ShapeKind::Plane},
    {"cube", ShapeKind::Cube},
    {"mesh", ShapeKind::Mesh},
};
constexpr EnumTable<ShapeKind> names_of(ShapeKind) { return shape_kind_names; }
inline std::string to_string(ShapeKind value) { return std::string(enum_name(value)); }

struct ImageSettings {
    int width = 640;   ///< pixels, >= 1
    int height = 480;  ///< pixels, >= 1
    Color background{0.0f};
    Encoding encoding = Encoding::Srgb;
    SourceLoc loc;
};

/// The path tracer's denoiser ([render] denoise, --denoise; image/denoise.h).
enum class Denoiser {
    None,        ///< the Monte Carlo image as it is
    Apr,         ///< Adaptive Polynomial Rendering (Moon et al. 2016): order chosen per pixel
    FirstOrder,  ///< the first-order feature regression alone (the baseline APR improves on)
};
inline constexpr EnumName<Denoiser> denoiser_names[] = {
    {"none", Denoiser::None},
    {"apr", Denoiser::Apr},
    {"first-order", Denoiser::FirstOrder},
};
constexpr EnumTable<Denoiser> names_of(Denoiser) { return denoiser_names; }
inline std::string to_string(Denoiser value) { return std::string(enum_name(value)); }

struct RenderSettings {
    ShadingMode shading = ShadingMode::Phong;
    IlluminationModel model = IlluminationModel::Phong;
    Color global_ambient{0.2f};  ///< GL_LIGHT_MODEL_AMBIENT
    bool local_viewer = false;   ///< GL_LIGHT_MODEL_LOCAL_VIEWER
    bool two_sided = false;      ///< GL_LIGHT_MODEL_TWO_SIDE: back faces lit with -n
    FlatRule flat_rule = FlatRule::Face;
    /// The rasterizer and the viewer: shadow maps for every light (raster/shadow_map.h). The
    /// ray tracers always trace shadows.
    bool shadows = false;
    int shadow_map_size = 1024;  ///< texels on a side of each view, [64, 8192]
    int shadow_filter = 1;       ///< percentage-closer filter radius in texels, [0, 4]
    /// Ray tracers: at most this many ray segments per path (the camera ray counts as one);
    /// beyond, a ray returns black. [1, 64].
    int max_depth = 10;
    // The path tracer's settings; `illum render` flags of the same names override them.
    int spp = 64;       ///< samples per pixel, [1, max_spp]
    uint32_t seed = 0;  ///< of the sample sequence
    PixelFilter filter = PixelFilter::Box;
    SampleSequence sampler = SampleSequence::Sobol;
    ToneMap tonemap = ToneMap::None;  ///< 8-bit output only
    float exposure = 0.0f;            ///< stops (x 2^exposure), 8-bit output only; finite
    /// Adaptive sampling: > 0 stops each pixel once its estimated relative error is below this
    /// (spp is then each pixel's most); 0 = off. [0, 1].
    float target_error = 0.0f;
    Denoiser denoise = Denoiser::None;
    SourceLoc loc;
};

/// An object placed in the world. Every shape is kept as a mesh in object space; the shape
/// kind and its parameters are kept too, for renderers that can use them exactly.
struct Object {
    std::string name;
    ShapeKind shape = ShapeKind::Mesh;
    float radius = 1.0f;  ///< sphere only
    int stacks = 16;      ///< sphere only
    int slices = 32;      ///< sphere only
    std::string file;     ///< mesh only: the path as written in the scene file
    /// Mesh only: which part of `file` this object is (io::MeshPart order: one per (node, mesh),
    /// depth first), or -1 for every part merged into one mesh.
    int part = -1;
    /// Where the vertex normals come from: the shape or file itself, or recomputed from the
    /// faces with a weighting (`normals`), split across edges sharper than `crease_angle`.
    std::optional<NormalWeighting> normals;
    float crease_angle = 180.0f;  ///< degrees, [0, 180]
    int subdivide = 0;            ///< levels of subdivision applied after the normals
    SubdivisionScheme scheme = SubdivisionScheme::Midpoint;
    /// Plane only: the plane y = 0 of object space without end. The ray tracers intersect it
    /// exactly, at any distance; `mesh` is then a grid that reaches past the camera's far
    /// plane (infinite_plane_standin), for the rasterizer.
    bool infinite = false;
    Mesh mesh;  ///< object space, as rendered (normals and subdivision applied)
    Vec3 translate{0.0f};
    Vec3 rotate{0.0f};  ///< degrees about x, then y, then z (applied in that order)
    Vec3 scale{1.0f};
    uint32_t material = 0;  ///< index into Scene::materials
    SourceLoc loc;

    /// translate * Rz * Ry * Rx * scale: object -> world.
    Mat4 world_from_object() const;
    std::string to_string() const;
};

/// The mesh that stands for an infinite plane in the rasterizer (object space): a
/// make_plane_grid about the point under the camera's eye, fine near it (cells of a quarter
/// of the eye's height) and reaching twice the far distance from the eye, so that the far
/// plane clips it before it ends.
Mesh infinite_plane_standin(const Object& plane, const Camera& camera);

struct Scene {
    Camera camera;
    ImageSettings image;
    RenderSettings render;
    std::vector<Light> lights;
    std::vector<Material> materials;  ///< never empty: [0] is "default" unless the file defines it
    std::vector<Object> objects;
    /// Decoded textures, linear, with their mipmaps; materials refer to them by index.
    std::vector<Texture> textures;
    std::string source_file;  ///< the file the scene was read from, if any

    float aspect() const {
        return static_cast<float>(image.width) / static_cast<float>(image.height);
    }
    std::string to_string() const;
};

/// Each of the scene's materials as the back side of a surface is lit, index for index:
/// Material::back_face where render.two_sided is on (OpenGL uses GL_BACK only with two-sided
/// lighting), else the material itself. Every renderer draws back faces with these.
std::vector<Material> back_face_materials(const Scene& scene);

}  // namespace illum::scene
