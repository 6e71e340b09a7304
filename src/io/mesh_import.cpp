// Mesh files through assimp (PLY and OBJ through illum's own readers, io/ply.h and io/obj.h),
// keeping what the file says: its normals, its triangles and their vertex order. The material,
// camera and light mapping rules are in docs/import.md; the ones every reader shares are in
// io/import_rules.h.
//
// Post-processing is limited to aiProcess_Triangulate on purpose. SortByPType, OptimizeMeshes,
// PreTransformVertices and FindDegenerates reorder or drop triangles; GenNormals and
// GenSmoothNormals replace the file's normals; JoinIdenticalVertices compares normals with a
// 1e-5 tolerance, so it could merge (and so change) normals that differ in the file. Vertices
// are joined here instead, only when position and normal are bit-identical, and degenerate
// triangles are dropped here, counted.
#include "io/mesh_import.h"

#include "core/error.h"
#include "core/text.h"
#include "io/import_rules.h"
#include "io/isolated.h"
#include "io/nesting_guard.h"
#include "io/obj.h"
#include "io/ply.h"
#include "io/texture_io.h"
#include "scene/memory.h"
#include "scene/normals.h"

#include <assimp/DefaultIOSystem.h>
#include <assimp/GltfMaterial.h>
#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <string_view>
#include <unordered_map>

namespace illum::io {

namespace {

namespace fs = std::filesystem;

/// The probe's time limit (probe_assimp): the largest assimp-testmodels file loads in well
/// under a second, a 100 MB glTF in a few seconds.
constexpr unsigned assimp_probe_seconds = 300;

/// One vertex of a built mesh, compared by the bits of its values.
struct VertexKey {
    /// position xyz, normal xyz (zero when the file has none), texture coordinate st (zero
    /// when none)
    std::array<uint32_t, 8> bits{};
    bool has_normal = false;

    bool operator==(const VertexKey&) const = default;
};

struct VertexKeyHash {
    size_t operator()(const VertexKey& k) const {
        size_t h = k.has_normal ? 0x9e3779b97f4a7c15ull : 0;
        for (uint32_t b : k.bits) h = (h ^ b) * 0x100000001b3ull;
        return h;
    }
};

uint32_t float_bits(float x) {
    uint32_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
}

Vec3 to_vec3(const aiVector3D& v) { return Vec3(v.x, v.y, v.z); }

bool is_finite(const aiVector3D& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

/// Builds one scene::Mesh from assimp meshes, joining bit-identical vertices.
class MeshBuilder {
public:
    explicit MeshBuilder(const std::string& path) : m_path(path) {}

    /// Appends the mesh's triangles in world space; returns how many were dropped as degenerate.
    /// `on_triangle` is called once per kept triangle.
    template <class OnTriangle>
    size_t add_mesh(const aiMesh& mesh, const aiMatrix4x4& world_from_mesh,
                    OnTriangle&& on_triangle) {
        if (!mesh.HasPositions()) return 0;
        bool identity = world_from_mesh.IsIdentity();
        // Normals transform by the inverse transpose; renormalised, as GL_NORMALIZE does.
        aiMatrix3x3 normal_matrix = aiMatrix3x3(world_from_mesh).Inverse().Transpose();
        std::vector<uint32_t> remap(mesh.mNumVertices, UINT32_MAX);

        auto position = [&](unsigned v) {
            aiVector3D p = mesh.mVertices[v];
            if (!is_finite(p)) {
                throw IoError(
                    fmt::format("mesh file \"{}\": a vertex position is not finite: "
                                "({}, {}, {})",
                                m_path, p.x, p.y, p.z));
            }
            if (!identity) p = world_from_mesh * p;
            if (!is_finite(p)) {
                throw IoError(
                    fmt::format("mesh file \"{}\": a vertex is not finite after the "
                                "file's node transform",
                                m_path));
            }
            return p;
        };

        auto vertex = [&](unsigned v, const aiVector3D& p) -> uint32_t {
            if (remap[v] != UINT32_MAX) return remap[v];
            VertexKey key;
            aiVector3D n(0.0f);
            if (mesh.HasNormals()) {
                n = mesh.mNormals[v];
                if (!is_finite(n)) {
                    throw IoError(
                        fmt::format("mesh file \"{}\": a vertex normal is not finite: "
                                    "({}, {}, {})",
                                    m_path, n.x, n.y, n.z));
                }
                // A zero normal (OBJ faces without normals in a mesh with some) means "none".
                key.has_normal = n.SquareLength() > 0.0f;
                if (key.has_normal && !identity) n = (normal_matrix * n).Normalize();
                if (!is_finite(n)) {
                    throw IoError(
                        fmt::format("mesh file \"{}\": a vertex normal is not finite after "
                                    "the file's node transform",
                                    m_path));
                }
            }
            if (!key.has_normal) n = aiVector3D(0.0f);
            // Texture coordinates from channel 0; assimp already gives them with (0, 0) at the
            // image's bottom left (its glTF reader flips t), as OpenGL and illum use them.
            aiVector3D uv(0.0f);
            if (mesh.HasTextureCoords(0)) {
                uv = mesh.mTextureCoords[0][v];
                if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) {
                    throw IoError(
                        fmt::format("mesh file \"{}\": a texture coordinate is not finite: "
                                    "({}, {})",
                                    m_path, uv.x, uv.y));
                }
                m_any_uv = true;
            }
            key.bits = {float_bits(p.x), float_bits(p.y), float_bits(p.z),  float_bits(n.x),
                        float_bits(n.y), float_bits(n.z), float_bits(uv.x), float_bits(uv.y)};
            auto [it, inserted] =
                m_index_of.try_emplace(key, static_cast<uint32_t>(m_mesh.positions.size()));
            if (inserted) {
                m_mesh.positions.emplace_back(p.x, p.y, p.z);
                m_mesh.normals.emplace_back(n.x, n.y, n.z);
                m_mesh.uvs.emplace_back(uv.x, uv.y);
                m_has_normal.push_back(key.has_normal);
            }
            remap[v] = it->second;
            return it->second;
        };

        size_t degenerate = 0;
        for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
            const aiFace& face = mesh.mFaces[f];
            if (face.mNumIndices != 3) continue;  // points and lines: nothing to shade
            for (unsigned k = 0; k < 3; ++k) {
                if (face.mIndices[k] >= mesh.mNumVertices) {
                    throw IoError(fmt::format(
                        "mesh file \"{}\": face {} of mesh \"{}\" uses "
                        "vertex {}, but the mesh has {} vertices",
                        m_path, f, mesh.mName.C_Str(), face.mIndices[k], mesh.mNumVertices));
                }
            }
            std::array<aiVector3D, 3> p;
            for (unsigned k = 0; k < 3; ++k) p[k] = position(face.mIndices[k]);
            if (rules::is_degenerate(to_vec3(p[0]), to_vec3(p[1]), to_vec3(p[2]))) {
                ++degenerate;
                continue;
            }
            for (unsigned k = 0; k < 3; ++k) {
                m_mesh.indices.push_back(vertex(face.mIndices[k], p[k]));
            }
            on_triangle();
        }
        return degenerate;
    }

    bool empty() const { return m_mesh.indices.empty(); }

    scene::Mesh finish() {
        compute_missing_normals();
        // Meshes without coordinates merged with ones that have them get (0, 0), as OpenGL's
        // default texture coordinate; with none at all the mesh has none.
        if (!m_any_uv) m_mesh.uvs = {};
        m_index_of.clear();
        return std::move(m_mesh);
    }

private:
    const std::string& m_path;
    scene::Mesh m_mesh;
    std::vector<bool> m_has_normal;  // per built vertex: the normal came from the file
    bool m_any_uv = false;           // some vertex has a texture coordinate from the file
    std::unordered_map<VertexKey, uint32_t, VertexKeyHash> m_index_of;

    /// Vertices without a normal from the file get the normalised average of the unit normals
    /// of the triangles around their position: vertices split only by a texture coordinate
    /// (a seam) or a file normal share the sum, so seams do not crease.
    void compute_missing_normals() {
        if (std::all_of(m_has_normal.begin(), m_has_normal.end(), [](bool b) { return b; })) {
            return;
        }
        // Each vertex's position, numbered by its first vertex (positions compared by bits).
        struct PositionHash {
            size_t operator()(const std::array<uint32_t, 3>& k) const {
                return (size_t{k[0]} * 0x9e3779b97f4a7c15ull) ^
                       (size_t{k[1]} * 0xc2b2ae3d27d4eb4full) ^
                       (size_t{k[2]} * 0x165667b19e3779f9ull);
            }
        };
        std::unordered_map<std::array<uint32_t, 3>, uint32_t, PositionHash> first_at;
        std::vector<uint32_t> position_of(m_mesh.positions.size());
        for (size_t v = 0; v < m_mesh.positions.size(); ++v) {
            const Vec3& p = m_mesh.positions[v];
            position_of[v] = first_at
                                 .try_emplace({float_bits(p.x), float_bits(p.y), float_bits(p.z)},
                                              static_cast<uint32_t>(v))
                                 .first->second;
        }
        std::vector<Vec3> sum(m_mesh.positions.size(), Vec3(0.0f));
        std::vector<Vec3> first(m_mesh.positions.size(), Vec3(0.0f));
        for (size_t t = 0; t < m_mesh.triangle_count(); ++t) {
            Vec3 n = m_mesh.face_normal(t);
            for (size_t k = 0; k < 3; ++k) {
                uint32_t v = position_of[m_mesh.indices[3 * t + k]];
                sum[v] += n;
                if (first[v] == Vec3(0.0f)) first[v] = n;
            }
        }
        for (size_t v = 0; v < m_mesh.positions.size(); ++v) {
            if (m_has_normal[v]) continue;
            uint32_t at = position_of[v];
            float len = glm::length(sum[at]);
            // Opposite faces cancel on thin sheets: fall back to one face's normal, and to +z
            // for a vertex whose triangles all round to zero area in float.
            if (len > 1e-6f) {
                m_mesh.normals[v] = sum[at] / len;
            } else if (first[at] != Vec3(0.0f)) {
                m_mesh.normals[v] = first[at];
            } else {
                m_mesh.normals[v] = Vec3(0.0f, 0.0f, 1.0f);
            }
        }
    }
};

/// Walks the node tree depth first, children in file order, with each node's world transform.
template <class Visit>
void walk_nodes(const std::string& path, const aiNode& node, const aiMatrix4x4& parent, int depth,
                Visit&& visit) {
    if (depth > max_node_depth) {
        throw IoError(
            fmt::format("mesh file \"{}\": the node hierarchy is deeper than {} levels (a cycle?)",
                        path, max_node_depth));
    }
    aiMatrix4x4 world_from_node = parent * node.mTransformation;
    visit(node, world_from_node);
    for (unsigned i = 0; i < node.mNumChildren; ++i) {
        if (node.mChildren[i]) {
            walk_nodes(path, *node.mChildren[i], world_from_node, depth + 1, visit);
        }
    }
}

aiMatrix4x4 world_from_node(const aiNode* node) {
    aiMatrix4x4 m;
    for (int depth = 0; node && depth <= max_node_depth; node = node->mParent, ++depth) {
        m = node->mTransformation * m;
    }
    return m;
}

// ---- Numbers --------------------------------------------------------------------------------

template <class T>
std::optional<T> parse_number(std::string_view s) {
    T value{};
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
    return value;
}

// ---- Materials ------------------------------------------------------------------------------

Color get_color(const aiMaterial& m, const char* key, unsigned type, unsigned index,
                Color fallback) {
    aiColor3D c;
    if (m.Get(key, type, index, c) != AI_SUCCESS) return fallback;
    Color out(c.r, c.g, c.b);
    return std::isfinite(out.x) && std::isfinite(out.y) && std::isfinite(out.z) ? out : fallback;
}

std::optional<float> get_float(const aiMaterial& m, const char* key, unsigned type,
                               unsigned index) {
    float value = 0.0f;
    if (m.Get(key, type, index, value) != AI_SUCCESS || !std::isfinite(value)) return {};
    return value;
}

/// The texture path as the later texture step can open it: relative paths resolved against
/// the model's folder (rules::resolve_model_file); assimp's "*N" (texture N embedded in the
/// file) kept as it is.
std::string texture_path(const aiMaterial& m, aiTextureType type, const fs::path& model) {
    aiString file;
    if (m.GetTextureCount(type) == 0 || m.GetTexture(type, 0, &file) != AI_SUCCESS) return {};
    std::string s = file.C_Str();
    if (s.empty() || s[0] == '*') return s;
    return rules::resolve_model_file(std::move(s), model);
}

Color mix(Color a, Color b, float t) { return a * (1.0f - t) + b * t; }

/// KHR_texture_transform (offset o, rotation r, scale s: st' = T(o) R(r) S(s) st in glTF's
/// texture space, t down from the top) as illum's texture matrix, whose t goes up (assimp flips
/// the coordinates, t' = 1 - t): with F(s, t) = (s, 1 - t), F(M(F(st))) is
///   scale s, rotation r (counter-clockwise), offset (o.x + sin r s.y, 1 - cos r s.y - o.y).
/// assimp stores it changed (rotation -r, a translation for its own convention); that change
/// is undone first.
void gltf_texture_transform(const aiMaterial& m, aiTextureType type, scene::TextureMap& out) {
    aiUVTransform t;
    if (m.Get(AI_MATKEY_UVTRANSFORM(type, 0), t) != AI_SUCCESS) return;
    const double sx = t.mScaling.x, sy = t.mScaling.y, r = -t.mRotation;
    const double c = std::cos(r), s = std::sin(r);
    const double ox = t.mTranslation.x - 0.5 * sx * (-c + s + 1.0);
    const double oy = 0.5 * sy * (s + c - 1.0) + 1.0 - sy - t.mTranslation.y;
    const Vec2 scale(static_cast<float>(sx), static_cast<float>(sy));
    const Vec2 offset(static_cast<float>(ox + s * sy), static_cast<float>(1.0 - c * sy - oy));
    const float rotation = static_cast<float>(r * 180.0 / M_PI);
    if (!std::isfinite(scale.x) || !std::isfinite(scale.y) || !std::isfinite(offset.x) ||
        !std::isfinite(offset.y) || !std::isfinite(rotation)) {
        return;
    }
    out.scale = scale;
    out.offset = offset;
    out.rotation = rotation;
}

/// A glTF texture's sampler, as assimp keeps it: wrap modes, and the filters as glTF's (GL)
/// enum values; what the file leaves out keeps illum's defaults (repeat, trilinear, linear),
/// which are glTF's suggested ones.
scene::TextureSampler gltf_sampler(const aiMaterial& m, aiTextureType type) {
    scene::TextureSampler sampler;
    auto wrap = [&](const char* key, unsigned t, unsigned index, scene::TextureWrap& out) {
        int mode = 0;
        if (m.Get(key, t, index, mode) != AI_SUCCESS) return;
        switch (mode) {
            case aiTextureMapMode_Wrap: out = scene::TextureWrap::Repeat; break;
            case aiTextureMapMode_Clamp: out = scene::TextureWrap::ClampToEdge; break;
            case aiTextureMapMode_Mirror: out = scene::TextureWrap::MirroredRepeat; break;
            default: break;
        }
    };
    wrap(AI_MATKEY_MAPPINGMODE_U(type, 0), sampler.wrap_s);
    wrap(AI_MATKEY_MAPPINGMODE_V(type, 0), sampler.wrap_t);
    int filter = 0;
    if (m.Get(AI_MATKEY_GLTF_MAPPINGFILTER_MAG(type, 0), filter) == AI_SUCCESS) {
        if (filter == 9728) sampler.mag_filter = scene::TextureFilter::Nearest;  // GL_NEAREST
        if (filter == 9729) sampler.mag_filter = scene::TextureFilter::Linear;   // GL_LINEAR
    }
    if (m.Get(AI_MATKEY_GLTF_MAPPINGFILTER_MIN(type, 0), filter) == AI_SUCCESS) {
        switch (filter) {
            case 9728: sampler.min_filter = scene::TextureFilter::Nearest; break;
            case 9729: sampler.min_filter = scene::TextureFilter::Linear; break;
            case 9984: sampler.min_filter = scene::TextureFilter::NearestMipmapNearest; break;
            case 9985: sampler.min_filter = scene::TextureFilter::LinearMipmapNearest; break;
            case 9986: sampler.min_filter = scene::TextureFilter::NearestMipmapLinear; break;
            case 9987: sampler.min_filter = scene::TextureFilter::LinearMipmapLinear; break;
            default: break;
        }
    }
    return sampler;
}

/// glTF 2.0 pbrMetallicRoughness (docs/import.md): the material's `pbr` (glTF's BRDF in every
/// renderer), its defaults glTF's (base 1, metallic 1, roughness 1), ka = base. The Phong
/// fields get the nearest Blinn-Phong material, for reading only (no renderer uses them for a
/// pbr material): kd = base (1 - metallic), ks = mix(0.04, base, metallic),
/// s = 2 / roughness^4 - 2 (the exponent whose lobe matches a GGX/Beckmann lobe of that
/// roughness), clamped to [1, 128].
void convert_pbr(const aiMaterial& m, const fs::path& model, scene::Material& out) {
    Color base = get_color(m, AI_MATKEY_BASE_COLOR, Color(1.0f));
    float metallic = std::clamp(get_float(m, AI_MATKEY_METALLIC_FACTOR).value_or(1.0f), 0.0f, 1.0f);
    float roughness =
        std::clamp(get_float(m, AI_MATKEY_ROUGHNESS_FACTOR).value_or(1.0f), 0.0f, 1.0f);
    out.pbr = scene::PbrMaterial{glm::clamp(base, Color(0.0f), Color(1.0f)), metallic, roughness};
    out.ambient = out.pbr->base_color;
    out.diffuse = base * (1.0f - metallic);
    out.specular = mix(Color(0.04f), base, metallic);
    float r4 = roughness * roughness * roughness * roughness;
    out.shininess = r4 > 0.0f ? std::clamp(2.0f / r4 - 2.0f, 1.0f, 128.0f) : 128.0f;
    out.emission = get_color(m, AI_MATKEY_COLOR_EMISSIVE, Color(0.0f));
    out.opacity = std::clamp(get_float(m, AI_MATKEY_OPACITY).value_or(1.0f), 0.0f, 1.0f);
    if (auto t = get_float(m, AI_MATKEY_TRANSMISSION_FACTOR)) out.transmission = Color(*t);
    aiTextureType type = aiTextureType_BASE_COLOR;
    out.texture.file = texture_path(m, type, model);
    if (out.texture.file.empty()) {
        type = aiTextureType_DIFFUSE;
        out.texture.file = texture_path(m, type, model);
    }
    if (!out.texture.file.empty()) {
        out.texture.sampler = gltf_sampler(m, type);
        gltf_texture_transform(m, type, out.texture);
    }
}

std::optional<Color> find_color(const aiMaterial& m, const char* key, unsigned type,
                                unsigned index) {
    aiColor3D c;
    if (m.Get(key, type, index, c) != AI_SUCCESS) return {};
    return Color(c.r, c.g, c.b);
}

/// Classic (Phong) material keys of the formats assimp maps to them (Collada, FBX, 3DS, ...),
/// through the same rules as illum's MTL reader. assimp's opacity is the format's own.
void convert_classic(const aiMaterial& m, const fs::path& model, scene::Material& out) {
    rules::ClassicMaterialKeys keys;
    keys.ambient = find_color(m, AI_MATKEY_COLOR_AMBIENT);
    keys.diffuse = find_color(m, AI_MATKEY_COLOR_DIFFUSE);
    keys.specular = find_color(m, AI_MATKEY_COLOR_SPECULAR);
    keys.emission = find_color(m, AI_MATKEY_COLOR_EMISSIVE);
    keys.shininess = get_float(m, AI_MATKEY_SHININESS);
    keys.ior = get_float(m, AI_MATKEY_REFRACTI);
    keys.dissolve = get_float(m, AI_MATKEY_OPACITY);
    keys.texture = texture_path(m, aiTextureType_DIFFUSE, model);
    rules::apply_classic_material(keys, out);
}

// ---- Cameras and lights -----------------------------------------------------------------

void convert_camera(const aiScene& scene, bool gltf2, ImportedMesh& out) {
    const aiCamera& c = *scene.mCameras[0];
    aiMatrix4x4 world = world_from_node(scene.mRootNode->FindNode(c.mName));
    aiMatrix3x3 rotation(world);
    // assimp 5.2's glTF reader copies the node's translation into mPosition as well, so
    // applying the node's transform to it would count the translation twice.
    aiVector3D eye = world * (gltf2 ? aiVector3D(0.0f) : c.mPosition);
    aiVector3D forward = (rotation * c.mLookAt).Normalize();
    aiVector3D up = (rotation * c.mUp).Normalize();
    if (!is_finite(eye) || !is_finite(forward) || !is_finite(up) ||
        forward.SquareLength() == 0.0f || up.SquareLength() == 0.0f) {
        out.warnings.push_back(
            fmt::format("camera \"{}\" has no usable position or direction; "
                        "the default camera is used",
                        cut(c.mName.C_Str())));
        return;
    }
    scene::Camera camera;
    camera.eye = to_vec3(eye);
    camera.target = to_vec3(eye + forward);
    camera.up = to_vec3(up);
    float aspect = std::isfinite(c.mAspect) && c.mAspect > 0.0f ? c.mAspect : 0.0f;
    float hfov = c.mHorizontalFOV;
    // assimp 5.2's glTF reader stores yfov * aspectRatio as the horizontal angle (not
    // 2 atan(tan(yfov / 2) aspect)), so yfov is that divided by the aspect. Other readers store
    // the full horizontal angle.
    float yfov = gltf2 ? hfov / (aspect > 0.0f ? aspect : 1.0f)
                       : 2.0f * std::atan(std::tan(hfov / 2.0f) / (aspect > 0.0f ? aspect : 1.0f));
    if (std::isfinite(yfov) && yfov > 0.0f && yfov < pi) camera.fov = degrees(yfov);
    if (std::isfinite(c.mClipPlaneNear) && c.mClipPlaneNear > 0.0f) {
        camera.near = c.mClipPlaneNear;
    }
    camera.far =
        std::isfinite(c.mClipPlaneFar) && c.mClipPlaneFar > camera.near ? c.mClipPlaneFar : 0.0f;
    if (c.mOrthographicWidth > 0.0f) {
        out.warnings.push_back(
            fmt::format("camera \"{}\" is orthographic; it is imported as a perspective camera",
                        cut(c.mName.C_Str())));
    }
    out.camera = camera;
    out.camera_aspect = aspect;
}

/// The OpenGL spot exponent e for a glTF cone (inner, outer angles from the axis): glTF's
/// smooth fall-off is 1/2 where cos θ is halfway between cos inner and cos outer, so e makes
/// cos^e θ = 1/2 there: e = ln 2 / -ln((cos inner + cos outer) / 2), clamped to [0, 128].
float spot_exponent_for(float inner, float outer) {
    double c = (std::cos(double{inner}) + std::cos(double{outer})) / 2.0;
    if (!(c < 1.0)) return 128.0f;
    if (!(c > 0.0)) return 0.0f;
    return static_cast<float>(std::clamp(std::log(2.0) / -std::log(c), 0.0, 128.0));
}

void convert_lights(const aiScene& scene, bool gltf2, ImportedMesh& out) {
    for (unsigned i = 0; i < scene.mNumLights; ++i) {
        const aiLight& l = *scene.mLights[i];
        aiMatrix4x4 world = world_from_node(scene.mRootNode->FindNode(l.mName));
        aiMatrix3x3 rotation(world);
        scene::Light light;
        light.name = l.mName.C_Str();
        // glTF's colour * intensity, which assimp already multiplied (and also put in ambient,
        // which glTF has not: ambient stays 0).
        Color colour(l.mColorDiffuse.r, l.mColorDiffuse.g, l.mColorDiffuse.b);
        light.diffuse = colour;
        light.specular = Color(l.mColorSpecular.r, l.mColorSpecular.g, l.mColorSpecular.b);
        light.ambient = Color(0.0f);
        // glTF's lights fall off as 1 / d^2 (assimp sets quadratic = 1); the lecture's model
        // with that would make a light 5 m away 25 times dimmer, so glTF lights get none.
        if (!gltf2) {
            Vec3 att(l.mAttenuationConstant, l.mAttenuationLinear, l.mAttenuationQuadratic);
            if (std::isfinite(att.x) && std::isfinite(att.y) && std::isfinite(att.z) &&
                att.x >= 0 && att.y >= 0 && att.z >= 0 && att != Vec3(0.0f)) {
                light.attenuation = att;
            }
        }
        aiVector3D position = world * l.mPosition;
        aiVector3D direction = rotation * l.mDirection;
        if (direction.SquareLength() > 0.0f) direction.Normalize();
        switch (l.mType) {
            case aiLightSource_DIRECTIONAL:
                // + 0: no -0 in what `to_toml` prints
                light.position = Vec4(Vec3(0.0f) - to_vec3(direction) + 0.0f, 0.0f);
                break;
            case aiLightSource_POINT: light.position = Vec4(to_vec3(position), 1.0f); break;
            case aiLightSource_SPOT:
                light.position = Vec4(to_vec3(position), 1.0f);
                light.spot_direction = to_vec3(direction);
                light.spot_cutoff = std::clamp(degrees(l.mAngleOuterCone), 0.0f, 90.0f);
                // glTF's own smooth falloff; the exponent is the nearest OpenGL spot, for
                // reading (and for writing to an OpenGL program).
                light.spot_exponent = spot_exponent_for(l.mAngleInnerCone, l.mAngleOuterCone);
                light.spot_inner_cutoff =
                    std::clamp(degrees(l.mAngleInnerCone), 0.0f, light.spot_cutoff);
                break;
            case aiLightSource_AMBIENT:
                light.ambient = Color(l.mColorAmbient.r, l.mColorAmbient.g, l.mColorAmbient.b);
                light.diffuse = light.specular = Color(0.0f);
                break;
            default:
                out.warnings.push_back(fmt::format(
                    "light \"{}\" is an area light (or of unknown type), which illum does "
                    "not have; it is left out",
                    cut(light.name)));
                continue;
        }
        bool finite = std::isfinite(light.position.x) && std::isfinite(light.position.y) &&
                      std::isfinite(light.position.z) && std::isfinite(light.diffuse.x) &&
                      std::isfinite(light.diffuse.y) && std::isfinite(light.diffuse.z);
        if (!finite || (light.is_directional() && direction.SquareLength() == 0.0f)) {
            out.warnings.push_back(
                fmt::format("light \"{}\" has no usable position or direction; it is left out",
                            cut(light.name)));
            continue;
        }
        out.lights.push_back(std::move(light));
    }
}

// ---- File checks --------------------------------------------------------------------------

/// ASCII OFF files state their counts first; assimp 5.2 allocates for them before reading, so
/// a file claiming 3.5e12 vertices (assimp-testmodels' invalid/OutOfMemory.off) takes many
/// gigabytes. Counts that the file's size cannot hold are rejected here first.
void check_off_counts(const fs::path& path, const std::string& shown) {
    std::ifstream in(path, std::ios::binary);
    std::string head(4096, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<size_t>(in.gcount()));
    std::vector<std::string_view> words;
    std::string_view rest(head);
    while (!rest.empty() && words.size() < 4) {
        size_t eol = rest.find('\n');
        std::string_view line = rest.substr(0, eol);
        rest = eol == std::string_view::npos ? std::string_view() : rest.substr(eol + 1);
        line = line.substr(0, line.find('#'));
        for (size_t at = 0; at < line.size() && words.size() < 4;) {
            size_t begin = line.find_first_not_of(" \t\r", at);
            if (begin == std::string_view::npos) break;
            size_t end = line.find_first_of(" \t\r", begin);
            if (end == std::string_view::npos) end = line.size();
            words.push_back(line.substr(begin, end - begin));
            at = end;
        }
    }
    if (words.size() < 4 || words[0].size() < 3 || words[0].substr(words[0].size() - 3) != "OFF") {
        return;  // no header or not ASCII OFF: left to assimp
    }
    auto vertices = parse_number<unsigned long long>(words[1]);
    auto faces = parse_number<unsigned long long>(words[2]);
    if (!vertices || !faces) return;
    std::error_code ec;
    auto size = static_cast<unsigned long long>(fs::file_size(path, ec));
    if (ec) return;
    // The shortest vertex line is "0 0 0\n" (6 bytes), the shortest face "3 0 0 0\n" (8 bytes).
    constexpr unsigned long long limit = 1ull << 40;
    if (*vertices > limit || *faces > limit || *vertices * 6 + *faces * 8 > size) {
        throw IoError(fmt::format(
            "cannot import mesh file \"{}\": it declares {} vertices and {} faces, more than "
            "its {} bytes can hold",
            shown, *vertices, *faces, size));
    }
}

/// Decodes the textures embedded in the file that materials use ("*N", or a name assimp
/// matches to an embedded texture) into out.textures, once each. One that fails to decode is a
/// warning; the material is then drawn untextured.
void decode_embedded_textures(const aiScene& scene, const std::string& shown, ImportedMesh& out) {
    std::map<const aiTexture*, int32_t> decoded;
    for (scene::Material& m : out.materials) {
        if (!m.texture.has_file()) continue;
        const aiTexture* t = scene.GetEmbeddedTexture(m.texture.file.c_str());
        if (!t || !t->pcData) continue;
        m.texture.embedded = true;
        auto [it, inserted] = decoded.try_emplace(t, -1);
        if (inserted) {
            std::string name = fmt::format("{} (embedded texture {})", shown, m.texture.file);
            try {
                if (t->mHeight == 0) {  // compressed (PNG, JPEG, ...): mWidth bytes
                    out.textures.push_back(decode_texture(
                        std::span(reinterpret_cast<const uint8_t*>(t->pcData), t->mWidth), name,
                        scene::ColorSpace::Srgb));
                } else {  // mWidth x mHeight texels, BGRA, top row first
                    size_t count = size_t{t->mWidth} * t->mHeight;
                    std::vector<uint8_t> rgba(4 * count);
                    for (size_t i = 0; i < count; ++i) {
                        const aiTexel& texel = t->pcData[i];
                        rgba[4 * i] = texel.r;
                        rgba[4 * i + 1] = texel.g;
                        rgba[4 * i + 2] = texel.b;
                        rgba[4 * i + 3] = texel.a;
                    }
                    out.textures.push_back(texture_from_rgba8(name, static_cast<int>(t->mWidth),
                                                              static_cast<int>(t->mHeight), rgba,
                                                              scene::ColorSpace::Srgb));
                }
                it->second = static_cast<int32_t>(out.textures.size() - 1);
            } catch (const std::exception& e) {
                out.warnings.push_back(
                    fmt::format("material \"{}\": {}; drawn without it", cut(m.name), e.what()));
            }
        }
        m.texture.index = it->second;
    }
}

std::string metadata_string(const aiScene& scene, const char* key) {
    aiString value;
    if (scene.mMetaData && scene.mMetaData->Get(key, value)) return value.C_Str();
    return {};
}

/// PLY through io::read_ply: geometry only (no materials, cameras or lights in PLY).
ImportedMesh import_ply(const fs::path& path, const MeshImportOptions& options) {
    PlyMesh ply = read_ply(path);
    ImportedMesh out;
    out.format = std::move(ply.format);
    out.degenerate_triangles = ply.degenerate_triangles;
    out.warnings = std::move(ply.warnings);
    out.materials.emplace_back();
    out.is_file_material.push_back(false);
    // As for other formats without normals: the average of the neighbouring face normals.
    if (ply.mesh.normals.size() != ply.mesh.positions.size()) {
        ply.mesh.normals.clear();
        scene::compute_normals(ply.mesh, scene::NormalWeighting::Average, 180.0f);
    }
    if (options.parts) {
        MeshPart part;
        part.name = path.stem().string();
        part.mesh = options.merged ? ply.mesh : std::move(ply.mesh);
        out.parts.push_back(std::move(part));
    }
    if (options.merged) out.mesh = std::move(ply.mesh);
    return out;
}

/// assimp's file system, confined: the model itself and files inside the folder open; any
/// other is refused (and remembered, for the message), so that a glTF buffer URI
/// "../../../../etc/passwd" is never read.
class ConfinedIOSystem : public Assimp::DefaultIOSystem {
public:
    ConfinedIOSystem(const fs::path& model, fs::path root)
        : m_model(fs::weakly_canonical(fs::absolute(model))), m_root(std::move(root)) {}

    bool Exists(const char* file) const override {
        return allowed(file) && DefaultIOSystem::Exists(file);
    }
    Assimp::IOStream* Open(const char* file, const char* mode) override {
        return allowed(file) ? DefaultIOSystem::Open(file, mode) : nullptr;
    }
    /// The first file refused, as assimp asked for it.
    const std::optional<std::string>& refused() const { return m_refused; }

private:
    bool allowed(const char* file) const {
        std::error_code ec;
        if (fs::weakly_canonical(fs::absolute(file, ec), ec) == m_model && !ec) return true;
        if (rules::is_confined(file, m_root)) return true;
        if (!m_refused) m_refused = file;
        return false;
    }

    fs::path m_model;
    fs::path m_root;
    mutable std::optional<std::string> m_refused;
};

/// assimp's ReadFile with illum's settings; throws IoError when assimp cannot read the file or
/// it names a file outside options.confine.
const aiScene* read_with_assimp(Assimp::Importer& importer, const fs::path& path,
                                const MeshImportOptions& options) {
    const std::string shown = path.string();
    ConfinedIOSystem* io = nullptr;
    if (!options.confine.empty()) {
        io = new ConfinedIOSystem(path, options.confine);
        importer.SetIOHandler(io);  // the importer owns and deletes it
    }
    const aiScene* scene = importer.ReadFile(shown, aiProcess_Triangulate);
    if (io && io->refused()) {
        rules::check_confined(*io->refused(), "a file (buffer or image)", shown, options.confine);
    }
    if (!scene || !scene->mRootNode) {
        throw IoError(fmt::format("cannot import mesh file \"{}\": {}", shown,
                                  cut(importer.GetErrorString(), 2 * max_quoted_chars)));
    }
    return scene;
}

/// assimp's readers crash on some malformed files (5.2.5's glTF readers: ai_assert's abort,
/// NULL dereferences, heap overflows; docs/fuzzing.md), and the next version will have others:
/// read the file in a child process first, and refuse it if that child dies. Its error (an
/// unreadable file, a confinement refusal) is thrown as the in-process read would throw it,
/// without reading the file twice. Costs a second parse of files that load (docs/import.md).
void probe_assimp(const fs::path& path, const MeshImportOptions& options) {
    const std::string shown = path.string();
    IsolatedResult result = run_isolated(
        [&]() -> std::string {
            try {
                Assimp::Importer importer;
                read_with_assimp(importer, path, options);
                return "L";
            } catch (const IoError& e) {
                return std::string("E") + e.what();
            } catch (const std::exception& e) {
                return std::string("X") + e.what();
            }
        },
        {assimp_probe_seconds, scene::default_memory_limit()});
    switch (result.kind) {
        case IsolatedResult::Kind::Finished:
            if (result.output.rfind('E', 0) == 0) throw IoError(result.output.substr(1));
            if (result.output.rfind('X', 0) == 0) {
                throw IoError(fmt::format("cannot import mesh file \"{}\": assimp failed: {}",
                                          shown, cut(result.output.substr(1), max_quoted_chars)));
            }
            return;  // it loads: read it here
        case IsolatedResult::Kind::Signalled:
            throw IoError(
                fmt::format("cannot import mesh file \"{}\": assimp crashed reading it "
                            "({}); the file is malformed",
                            shown, signal_name(result.signal)));
        case IsolatedResult::Kind::TimedOut:
            throw IoError(
                fmt::format("cannot import mesh file \"{}\": assimp took longer than "
                            "{} s to read it",
                            shown, assimp_probe_seconds));
        case IsolatedResult::Kind::Exited:
            // A sanitizer's report (a heap overflow inside assimp) ends the child this way.
            throw IoError(
                fmt::format("cannot import mesh file \"{}\": assimp crashed reading "
                            "it (its process exited with status {}); the file is "
                            "malformed",
                            shown, result.exit_status));
        case IsolatedResult::Kind::NotRun:
            throw IoError(
                fmt::format("cannot import mesh file \"{}\": cannot start the process "
                            "that reads it: {}",
                            shown, result.output));
    }
}

ImportedMesh import_mesh_file(const fs::path& path, const MeshImportOptions& options) {
    const std::string shown = path.string();
    // The same checks and messages as the own readers (assimp would only say "Unable to open
    // file"; the system says why).
    rules::open_mesh_file(path);
    std::string extension = ascii_lower(path.extension().string());
    // PLY and OBJ have illum's own readers: faster and leaner than assimp's, and the OBJ
    // reader honours smoothing groups, which assimp 5.2 drops.
    if (extension == ".ply") return import_ply(path, options);
    if (extension == ".obj") return read_obj(path, options);
    if (extension == ".off") check_off_counts(path, shown);
    // assimp's readers recurse once per level of nesting: refuse what would overflow the stack.
    check_model_nesting(path);

    probe_assimp(path, options);
    Assimp::Importer importer;
    const aiScene* scene = read_with_assimp(importer, path, options);

    ImportedMesh out;
    out.format = metadata_string(*scene, "SourceAsset_Format");
    bool gltf2 = out.format.rfind("glTF2", 0) == 0;

    // Materials, in assimp's order.
    for (unsigned i = 0; i < scene->mNumMaterials; ++i) {
        const aiMaterial& m = *scene->mMaterials[i];
        aiString name;
        bool named = m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS && name.length > 0;
        // assimp's stand-in for faces without a material, and the unnamed one that PLY and STL
        // readers make up, are not the file's; glTF materials may be unnamed.
        bool file_material =
            named ? std::strcmp(name.C_Str(), AI_DEFAULT_MATERIAL_NAME) != 0 : gltf2;
        scene::Material material;  // OpenGL's defaults for anything the file leaves out
        if (file_material) {
            material.name = named ? name.C_Str() : fmt::format("material{}", i);
            if (gltf2) {
                convert_pbr(m, path, material);
            } else {
                convert_classic(m, path, material);
            }
        }
        out.materials.push_back(std::move(material));
        out.is_file_material.push_back(file_material);
    }
    decode_embedded_textures(*scene, shown, out);
    if (out.materials.empty()) {
        out.materials.emplace_back();
        out.is_file_material.push_back(false);
    }
    auto material_of = [&](const aiMesh& mesh) -> uint32_t {
        return mesh.mMaterialIndex < out.materials.size() ? mesh.mMaterialIndex : 0;
    };

    // Geometry: the merged mesh, the parts, or both, each in one walk over the nodes.
    auto mesh_at = [&](const aiNode& node, unsigned i) -> const aiMesh* {
        unsigned index = node.mMeshes[i];
        if (index >= scene->mNumMeshes || !scene->mMeshes[index]) {
            throw IoError(
                fmt::format("mesh file \"{}\": node \"{}\" uses mesh {}, but the file "
                            "has {} meshes",
                            shown, node.mName.C_Str(), index, scene->mNumMeshes));
        }
        return scene->mMeshes[index];
    };
    bool counted = false;
    if (options.merged) {
        MeshBuilder builder(shown);
        std::optional<uint32_t> first_material;
        walk_nodes(shown, *scene->mRootNode, aiMatrix4x4(), 0,
                   [&](const aiNode& node, const aiMatrix4x4& world) {
                       for (unsigned i = 0; i < node.mNumMeshes; ++i) {
                           const aiMesh& mesh = *mesh_at(node, i);
                           uint32_t material = material_of(mesh);
                           out.degenerate_triangles += builder.add_mesh(mesh, world, [&] {
                               out.triangle_material.push_back(material);
                               if (!first_material && out.is_file_material[material]) {
                                   first_material = material;
                               }
                           });
                       }
                   });
        if (builder.empty()) {
            throw IoError(fmt::format("mesh file \"{}\" has no triangles{}", shown,
                                      rules::dropped_note(out.degenerate_triangles)));
        }
        out.mesh = builder.finish();
        if (first_material) out.material = out.materials[*first_material];
        counted = true;
    }
    if (options.parts) {
        size_t degenerate = 0;
        walk_nodes(shown, *scene->mRootNode, aiMatrix4x4(), 0,
                   [&](const aiNode& node, const aiMatrix4x4& world) {
                       for (unsigned i = 0; i < node.mNumMeshes; ++i) {
                           const aiMesh& mesh = *mesh_at(node, i);
                           MeshBuilder builder(shown);
                           degenerate += builder.add_mesh(mesh, world, [] {});
                           if (builder.empty()) continue;
                           MeshPart part;
                           part.name = node.mName.C_Str();
                           if (node.mNumMeshes > 1) {
                               part.name +=
                                   "/" + (mesh.mName.length > 0 ? std::string(mesh.mName.C_Str())
                                                                : std::to_string(i));
                           }
                           part.mesh = builder.finish();
                           part.material = material_of(mesh);
                           out.parts.push_back(std::move(part));
                       }
                   });
        if (!counted) out.degenerate_triangles = degenerate;
        if (out.parts.empty()) {
            throw IoError(fmt::format("mesh file \"{}\" has no triangles{}", shown,
                                      rules::dropped_note(degenerate)));
        }
    }

    if (scene->mNumCameras > 0 && scene->mCameras[0]) convert_camera(*scene, gltf2, out);
    convert_lights(*scene, gltf2, out);
    return out;
}

}  // namespace

ImportedMesh import_mesh(const std::filesystem::path& path, const MeshImportOptions& options) {
    ImportedMesh out = import_mesh_file(path, options);
    // Texture files are only named here and read later: refused now, before anything is read.
    if (!options.confine.empty()) {
        for (const scene::Material& m : out.materials) {
            if (m.texture.has_file() && !m.texture.embedded && m.texture.file[0] != '*') {
                rules::check_confined(m.texture.file, "texture", path.string(), options.confine);
            }
        }
    }
    return out;
}

}  // namespace illum::io
