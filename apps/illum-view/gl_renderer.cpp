#include "gl_renderer.h"

#include "raster/shadow_map.h"
#include "scene/normals.h"
#include "shading/illumination.h"

#include <epoxy/gl.h>
#include <fmt/format.h>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <compare>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace illum::view {

namespace {

GLuint compile(GLenum type, const std::string& source, const std::string& name) {
    GLuint shader = glCreateShader(type);
    const char* text = source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint length = 0;
        glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
        std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
        glGetShaderInfoLog(shader, length, nullptr, log.data());
        glDeleteShader(shader);
        while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
        throw ShaderError("cannot compile " + name + ":\n" + log);
    }
    return shader;
}

GLuint link(const std::vector<GLuint>& shaders, const std::string& name) {
    GLuint program = glCreateProgram();
    for (GLuint s : shaders) glAttachShader(program, s);
    glLinkProgram(program);
    for (GLuint s : shaders) glDeleteShader(s);  // flagged; freed with the program
    GLint ok = GL_FALSE;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint length = 0;
        glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
        std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
        glGetProgramInfoLog(program, length, nullptr, log.data());
        glDeleteProgram(program);
        throw ShaderError("cannot link " + name + ":\n" + log);
    }
    return program;
}

const std::string& source_of(const ShaderSources& sources, const std::string& name) {
    auto it = sources.find(name);
    if (it == sources.end()) throw ShaderError("no shader source '" + name + "'");
    return it->second;
}

/// The constants lighting.glsl compares with, from their C++ definitions, so that the shaders
/// never hold a copy: MAX_LIGHTS, MODEL_<NAME> for each illumination model (its name upper-cased,
/// '-' as '_'; the value is the enum's) and the LIGHT_* bits of shading::light_flags.
std::string shared_constants() {
    std::string out = "#define MAX_LIGHTS " + std::to_string(GlRenderer::max_lights) + "\n";
    for (const auto& entry : scene::illumination_model_names) {
        std::string name = "MODEL_";
        for (char c : entry.name) name += c == '-' ? '_' : static_cast<char>(std::toupper(c));
        out += "#define " + name + " " + std::to_string(static_cast<int>(entry.value)) + "\n";
    }
    out += "#define LIGHT_DIRECTIONAL " + std::to_string(shading::light_directional) + "\n";
    out += "#define LIGHT_ATTENUATED " + std::to_string(shading::light_attenuated) + "\n";
    out += "#define LIGHT_SPOT " + std::to_string(shading::light_spot) + "\n";
    out += "#define LIGHT_SMOOTH_SPOT " + std::to_string(shading::light_smooth_spot) + "\n";
    out += fmt::format("#define MIN_PBR_N_DOT_V {:.9g}\n", shading::min_pbr_n_dot_v);
    return out;
}

/// What a scene program is specialised on: the constants defined before lighting.glsl.
struct ProgramKey {
    int shading = 3;  ///< SHADING: 0 flat (face), 1 flat (provoking), 2 Gouraud, 3 Phong
    int model = 0;    ///< MODEL: the IlluminationModel's value
    std::vector<int> light_kinds;  ///< per light: shading::light_flags
    bool textured = false;
    bool two_sided = false;
    bool local_viewer = false;
    bool pbr = false;  ///< the object's material is glTF's metallic-roughness (scene::PbrMaterial)
    bool shadows = false;   ///< SHADOWS: render.shadows (raster/shadow_map.h)
    int shadow_filter = 0;  ///< SHADOW_FILTER: render.shadow_filter

    auto operator<=>(const ProgramKey&) const = default;

    std::string defines() const {
        auto flag = [](bool b) { return b ? "true" : "false"; };
        // GLSL has no empty arrays: a scene without lights gets one unused entry.
        std::string kinds;
        for (int k : light_kinds) kinds += (kinds.empty() ? "" : ", ") + std::to_string(k);
        if (kinds.empty()) kinds = "0";
        return shared_constants() + "#define SHADING " + std::to_string(shading) +
               "\n#define MODEL " + std::to_string(model) + "\n#define LIGHT_COUNT " +
               std::to_string(light_kinds.size()) + "\nconst int LIGHT_KINDS[" +
               std::to_string(std::max<size_t>(light_kinds.size(), 1)) + "] = int[](" + kinds +
               ");\nconst bool TEXTURED = " + flag(textured) +
               ";\nconst bool TWO_SIDED = " + flag(two_sided) +
               ";\nconst bool LOCAL_VIEWER = " + flag(local_viewer) +
               ";\nconst bool PBR = " + flag(pbr) + ";\n#define SHADOWS " + (shadows ? "1" : "0") +
               "\n#define SHADOW_FILTER " + std::to_string(shadow_filter) +
               fmt::format(
                   "\n#define SHADOW_NORMAL_OFFSET_TEXELS {:.9g}\n"
                   "#define SHADOW_DEPTH_BIAS_TEXELS {:.9g}\n",
                   raster::shadow_normal_offset_texels(shadow_filter),
                   raster::shadow_depth_bias_texels);
    }
};

/// One specialised scene program and its uniform locations.
struct SceneProgram {
    GLuint id = 0;
    GLint clip_from_world = -1, world_from_object = -1, normal_from_object = -1;
    GLint global_ambient = -1, eye = -1, backward = -1, terms = -1;
    struct MaterialLocations {
        GLint ka = -1, kd = -1, ks = -1, ke = -1, shininess = -1;
    };
    MaterialLocations front, back;
    GLint pbr_base_color = -1, pbr_metallic = -1, pbr_alpha = -1;
    GLint texture = -1, texture_size = -1, texture_scale = -1, texture_offset = -1,
          texture_rotation = -1;
    struct LightLocations {
        GLint position, ambient, diffuse, specular, attenuation, spot_direction, spot_exponent,
            cos_cutoff, spot_scale, spot_offset;
    };
    std::array<LightLocations, GlRenderer::max_lights> lights{};
    GLint shadow_maps = -1, shadow_views = -1, shadow_size = -1;  // -1 without SHADOWS
    std::array<GLint, GlRenderer::max_lights> shadow_first{}, shadow_count{};
};

SceneProgram make_scene_program(const ShaderSources& src, const ProgramKey& key) {
    static const char* const names[] = {"flat (face)", "flat (provoking)", "gouraud", "phong"};
    const int shading = key.shading;
    std::string header = "#version 330 core\n" + key.defines() + "#line 1\n";
    const std::string& lighting = source_of(src, "lighting.glsl");
    std::string label = std::string("the ") + names[shading] + " program's ";
    std::vector<GLuint> shaders;
    try {
        shaders.push_back(compile(GL_VERTEX_SHADER,
                                  header + lighting + "#line 1\n" + source_of(src, "scene.vert"),
                                  label + "scene.vert (after lighting.glsl)"));
        if (shading == 0) {
            shaders.push_back(compile(
                GL_GEOMETRY_SHADER, header + lighting + "#line 1\n" + source_of(src, "scene.geom"),
                label + "scene.geom (after lighting.glsl)"));
        }
        // The shadow lookups are the fragment stage's alone.
        shaders.push_back(compile(GL_FRAGMENT_SHADER,
                                  header + "#define FRAGMENT_STAGE 1\n#line 1\n" + lighting +
                                      "#line 1\n" + source_of(src, "scene.frag"),
                                  label + "scene.frag (after lighting.glsl)"));
    } catch (...) {
        for (GLuint s : shaders) glDeleteShader(s);
        throw;
    }
    SceneProgram p;
    p.id = link(shaders, std::string("the ") + names[shading] + " program");
    auto loc = [&](const std::string& n) { return glGetUniformLocation(p.id, n.c_str()); };
    p.clip_from_world = loc("u_clip_from_world");
    p.world_from_object = loc("u_world_from_object");
    p.normal_from_object = loc("u_normal_from_object");
    p.global_ambient = loc("u_global_ambient");
    p.eye = loc("u_eye");
    p.backward = loc("u_backward");
    p.terms = loc("u_terms");
    auto material = [&](const std::string& name) {
        return SceneProgram::MaterialLocations{loc(name + ".ka"), loc(name + ".kd"),
                                               loc(name + ".ks"), loc(name + ".ke"),
                                               loc(name + ".shininess")};
    };
    p.front = material("u_front");
    p.back = material("u_back");                 // -1 (unused) without TWO_SIDED
    p.pbr_base_color = loc("u_pbr_base_color");  // -1 (unused) without PBR
    p.pbr_metallic = loc("u_pbr_metallic");
    p.pbr_alpha = loc("u_pbr_alpha");
    p.texture = loc("u_texture");
    p.texture_size = loc("u_texture_size");
    p.texture_scale = loc("u_texture_scale");
    p.texture_rotation = loc("u_texture_rotation");
    p.texture_offset = loc("u_texture_offset");
    for (int i = 0; i < GlRenderer::max_lights; ++i) {
        std::string b = "u_lights[" + std::to_string(i) + "].";
        p.lights[static_cast<size_t>(i)] = {loc(b + "position"),      loc(b + "ambient"),
                                            loc(b + "diffuse"),       loc(b + "specular"),
                                            loc(b + "attenuation"),   loc(b + "spot_direction"),
                                            loc(b + "spot_exponent"), loc(b + "cos_cutoff"),
                                            loc(b + "spot_scale"),    loc(b + "spot_offset")};
        p.shadow_first[static_cast<size_t>(i)] = loc("u_shadow_first[" + std::to_string(i) + "]");
        p.shadow_count[static_cast<size_t>(i)] = loc("u_shadow_count[" + std::to_string(i) + "]");
    }
    p.shadow_maps = loc("u_shadow_maps");
    p.shadow_views = loc("u_shadow_views");
    p.shadow_size = loc("u_shadow_size");
    return p;
}

struct Programs {
    ShaderSources sources;
    /// The specialised scene programs made so far; more are compiled as draw meets them.
    std::map<ProgramKey, SceneProgram> scene;
    GLuint solid = 0, present = 0, shadow = 0;
    GLint solid_clip_from_world = -1, solid_world_from_object = -1, solid_color = -1;
    GLint shadow_map_from_world = -1, shadow_world_from_object = -1, shadow_perspective = -1,
          shadow_near = -1;
    GLint present_frame = -1, present_srgb = -1;

    const SceneProgram& scene_program(const ProgramKey& key) {
        auto it = scene.find(key);
        if (it == scene.end()) it = scene.emplace(key, make_scene_program(sources, key)).first;
        return it->second;
    }

    void destroy() {
        for (auto& [key, p] : scene) glDeleteProgram(p.id);
        scene.clear();
        if (solid != 0) glDeleteProgram(solid);
        if (present != 0) glDeleteProgram(present);
        if (shadow != 0) glDeleteProgram(shadow);
        solid = present = shadow = 0;
    }
};

Programs make_programs(const ShaderSources& src) {
    Programs p;
    p.sources = src;
    try {
        // One program per shading mode now, so that a source that does not compile is reported
        // here (the specialisations differ only in constants, which every variant type-checks).
        for (int s = 0; s < 4; ++s) {
            ProgramKey key;
            key.shading = s;
            key.light_kinds = {shading::light_directional};
            p.scene_program(key);
        }
        const std::string header = "#version 330 core\n#line 1\n";
        p.solid =
            link({compile(GL_VERTEX_SHADER, header + source_of(src, "solid.vert"), "solid.vert"),
                  compile(GL_FRAGMENT_SHADER, header + source_of(src, "solid.frag"), "solid.frag")},
                 "the line program");
        p.present = link(
            {compile(GL_VERTEX_SHADER, header + source_of(src, "present.vert"), "present.vert"),
             compile(GL_FRAGMENT_SHADER, header + source_of(src, "present.frag"), "present.frag")},
            "the present program");
        p.shadow = link(
            {compile(GL_VERTEX_SHADER, header + source_of(src, "shadow.vert"), "shadow.vert"),
             compile(GL_FRAGMENT_SHADER, header + source_of(src, "shadow.frag"), "shadow.frag")},
            "the shadow program");
    } catch (...) {
        p.destroy();
        throw;
    }
    p.solid_clip_from_world = glGetUniformLocation(p.solid, "u_clip_from_world");
    p.solid_world_from_object = glGetUniformLocation(p.solid, "u_world_from_object");
    p.solid_color = glGetUniformLocation(p.solid, "u_color");
    p.present_frame = glGetUniformLocation(p.present, "u_frame");
    p.present_srgb = glGetUniformLocation(p.present, "u_srgb");
    p.shadow_map_from_world = glGetUniformLocation(p.shadow, "u_map_from_world");
    p.shadow_world_from_object = glGetUniformLocation(p.shadow, "u_world_from_object");
    p.shadow_perspective = glGetUniformLocation(p.shadow, "u_perspective");
    p.shadow_near = glGetUniformLocation(p.shadow, "u_near");
    return p;
}

struct GpuMesh {
    GLuint vao = 0, vbo = 0, ibo = 0;
    GLsizei index_count = 0;
    /// A closed surface (scene::is_closed_surface): its back faces may be culled when the
    /// camera is outside its bounding box (lo, hi; object space).
    bool closed = false;
    Vec3 lo{0.0f}, hi{0.0f};
    GLuint normals_vao = 0, normals_vbo = 0;  ///< vertex normals as lines, made on demand
    GLsizei normal_vertices = 0;
    float normals_length = 0.0f;
};

GLint gl_wrap(scene::TextureWrap w) {
    switch (w) {
        case scene::TextureWrap::Repeat: return GL_REPEAT;
        case scene::TextureWrap::ClampToEdge: return GL_CLAMP_TO_EDGE;
        case scene::TextureWrap::MirroredRepeat: return GL_MIRRORED_REPEAT;
    }
    return GL_REPEAT;
}

GLint gl_filter(scene::TextureFilter f) {
    switch (f) {
        case scene::TextureFilter::Nearest: return GL_NEAREST;
        case scene::TextureFilter::Linear: return GL_LINEAR;
        case scene::TextureFilter::NearestMipmapNearest: return GL_NEAREST_MIPMAP_NEAREST;
        case scene::TextureFilter::LinearMipmapNearest: return GL_LINEAR_MIPMAP_NEAREST;
        case scene::TextureFilter::NearestMipmapLinear: return GL_NEAREST_MIPMAP_LINEAR;
        case scene::TextureFilter::LinearMipmapLinear: return GL_LINEAR_MIPMAP_LINEAR;
    }
    return GL_LINEAR;
}

/// GL_TEXTURE_MAG_FILTER takes only NEAREST or LINEAR: the within-level part, as
/// scene::Texture::sample does.
GLint gl_mag_filter(scene::TextureFilter f) {
    switch (f) {
        case scene::TextureFilter::Nearest:
        case scene::TextureFilter::NearestMipmapNearest:
        case scene::TextureFilter::NearestMipmapLinear: return GL_NEAREST;
        default: return GL_LINEAR;
    }
}

void uniform3(GLint loc, const Vec3& v) { glUniform3f(loc, v.x, v.y, v.z); }

/// Meshes up to this many triangles are checked for being closed (back-face culling).
constexpr size_t max_culled_triangles = size_t{1} << 22;

/// Whether every corner of the box (lo, hi) lies beyond the near plane (view space: z < -near,
/// for perspective and orthographic cameras alike).
bool in_front_of_near_plane(const Mat4& view_from_object, const Vec3& lo, const Vec3& hi,
                            float near) {
    for (int c = 0; c < 8; ++c) {
        Vec3 corner((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
        Vec4 v = view_from_object * Vec4(corner, 1.0f);
        if (!(v.z < -near)) return false;
    }
    return true;
}

}  // namespace

struct GlRenderer::Impl {
    struct ScenePass;
    void draw_object(ScenePass& pass, ProgramKey& key, size_t i, const Mat4& view_from_world);
    void draw_overlays(const scene::Scene& scene, const DrawOptions& options,
                       const Mat4& clip_from_world, size_t n);
    /// render.shadows: draws every view of `maps` (planned, not drawn) into shadow_maps and
    /// their projections into shadow_views.
    void draw_shadow_maps(const scene::Scene& scene, const raster::ShadowMaps& maps, bool reuse);

    Programs programs;
    std::vector<GpuMesh> meshes;
    std::vector<GLuint> textures;  ///< per Scene::textures
    GLuint sampler = 0;
    GLuint fbo = 0, color = 0, depth = 0;
    GLuint empty_vao = 0;  ///< for the present pass (core profile draws need a VAO)
    int width = 0, height = 0;
    /// Shadow maps: an R32F array texture (a layer a view), its framebuffer, and the views'
    /// projections (5 RGBA32F texels a view: map_from_world's columns, then perspective,
    /// near, texel_scale).
    GLuint shadow_maps = 0, shadow_fbo = 0, shadow_views = 0;
    int shadow_size = 0, shadow_layers = 0;
    /// What the maps drawn last depend on (DrawOptions::reuse_shadow_maps): the views'
    /// texels, then per object its world_from_object and whether it casts; cleared by upload.
    std::vector<float> shadow_inputs;

    void free_shadows() {
        if (shadow_maps != 0) glDeleteTextures(1, &shadow_maps);
        if (shadow_views != 0) glDeleteTextures(1, &shadow_views);
        if (shadow_fbo != 0) glDeleteFramebuffers(1, &shadow_fbo);
        shadow_maps = shadow_views = shadow_fbo = 0;
        shadow_size = shadow_layers = 0;
        shadow_inputs.clear();
    }

    void free_scene() {
        for (GpuMesh& m : meshes) {
            glDeleteVertexArrays(1, &m.vao);
            glDeleteBuffers(1, &m.vbo);
            glDeleteBuffers(1, &m.ibo);
            if (m.normals_vao != 0) glDeleteVertexArrays(1, &m.normals_vao);
            if (m.normals_vbo != 0) glDeleteBuffers(1, &m.normals_vbo);
        }
        meshes.clear();
        if (!textures.empty())
            glDeleteTextures(static_cast<GLsizei>(textures.size()), textures.data());
        textures.clear();
    }

    void resize(int w, int h) {
        if (fbo != 0 && w == width && h == height) return;
        // illum's limits (scene/limits.h) are checked before; this OpenGL may allow less.
        GLint max_texture = 0, max_renderbuffer = 0;
        glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture);
        glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_renderbuffer);
        const int most = std::min(max_texture, max_renderbuffer);
        if (w > most || h > most) {
            throw std::runtime_error(
                fmt::format("{} x {} is larger than this OpenGL's framebuffers "
                            "({} x {} at most)",
                            w, h, most, most));
        }
        if (fbo == 0) {
            glGenFramebuffers(1, &fbo);
            glGenTextures(1, &color);
            glGenRenderbuffers(1, &depth);
        }
        width = w;
        height = h;
        glBindTexture(GL_TEXTURE_2D, color);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, w, h, 0, GL_RGBA, GL_FLOAT, nullptr);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glBindTexture(GL_TEXTURE_2D, 0);
        glBindRenderbuffer(GL_RENDERBUFFER, depth);
        // Float depth, as illum's rasterizer keeps it.
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
        glBindRenderbuffer(GL_RENDERBUFFER, 0);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color, 0);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
        GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        if (status != GL_FRAMEBUFFER_COMPLETE) {
            throw std::runtime_error("the RGBA32F framebuffer object is incomplete (status " +
                                     std::to_string(status) + ")");
        }
    }

    void make_normals(GpuMesh& g, const scene::Mesh& mesh, float length) {
        if (g.normals_vao != 0 && g.normals_length == length) return;
        std::vector<Vec3> lines;
        lines.reserve(2 * mesh.positions.size());
        for (size_t i = 0; i < mesh.positions.size(); ++i) {
            Vec3 n = mesh.normals[i];
            float len = glm::length(n);
            lines.push_back(mesh.positions[i]);
            lines.push_back(mesh.positions[i] + (len > 0.0f ? n * (length / len) : Vec3(0.0f)));
        }
        if (g.normals_vao == 0) {
            glGenVertexArrays(1, &g.normals_vao);
            glGenBuffers(1, &g.normals_vbo);
        }
        glBindVertexArray(g.normals_vao);
        glBindBuffer(GL_ARRAY_BUFFER, g.normals_vbo);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(lines.size() * sizeof(Vec3)),
                     lines.data(), GL_STATIC_DRAW);
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vec3), nullptr);
        glBindVertexArray(0);
        g.normal_vertices = static_cast<GLsizei>(lines.size());
        g.normals_length = length;
    }
};

GlRenderer::GlRenderer(const ShaderSources& sources) : m_impl(std::make_unique<Impl>()) {
    m_impl->programs = make_programs(sources);
    glGenSamplers(1, &m_impl->sampler);
    glGenVertexArrays(1, &m_impl->empty_vao);
}

GlRenderer::~GlRenderer() {
    Impl& d = *m_impl;
    d.free_scene();
    d.programs.destroy();
    glDeleteSamplers(1, &d.sampler);
    glDeleteVertexArrays(1, &d.empty_vao);
    d.free_shadows();
    if (d.fbo != 0) {
        glDeleteFramebuffers(1, &d.fbo);
        glDeleteTextures(1, &d.color);
        glDeleteRenderbuffers(1, &d.depth);
    }
}

void GlRenderer::set_shader_sources(const ShaderSources& sources) {
    Programs fresh = make_programs(sources);  // throws before anything is replaced
    m_impl->programs.destroy();
    m_impl->programs = std::move(fresh);
}

void GlRenderer::upload(const scene::Scene& scene) {
    for (const scene::Object& o : scene.objects) {
        if (o.mesh.normals.size() != o.mesh.positions.size()) {
            throw std::invalid_argument("object '" + o.name + "' has " +
                                        std::to_string(o.mesh.normals.size()) + " normals for " +
                                        std::to_string(o.mesh.positions.size()) + " positions");
        }
    }
    Impl& d = *m_impl;
    d.free_scene();
    d.shadow_inputs.clear();  // new geometry: the maps are drawn again
    for (const scene::Texture& t : scene.textures) {
        GLuint id = 0;
        glGenTextures(1, &id);
        d.textures.push_back(id);
        glBindTexture(GL_TEXTURE_2D, id);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        // illum's own mip chain, level by level, so that both sample the same texels.
        for (size_t level = 0; level < t.levels.size(); ++level) {
            const scene::TextureLevel& l = t.levels[level];
            glTexImage2D(GL_TEXTURE_2D, static_cast<GLint>(level), GL_RGB32F, l.width, l.height, 0,
                         GL_RGB, GL_FLOAT, l.texels.data());
        }
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL,
                        std::max(0, static_cast<int>(t.levels.size()) - 1));
    }
    glBindTexture(GL_TEXTURE_2D, 0);
    for (const scene::Object& o : scene.objects) {
        GpuMesh g;
        // The check sorts 3 edges per triangle: skipped for the largest meshes.
        g.closed =
            o.mesh.triangle_count() <= max_culled_triangles && scene::is_closed_surface(o.mesh);
        if (!o.mesh.positions.empty()) {
            g.lo = g.hi = o.mesh.positions[0];
            for (const Vec3& p : o.mesh.positions) {
                g.lo = glm::min(g.lo, p);
                g.hi = glm::max(g.hi, p);
            }
        }
        std::vector<float> interleaved;
        interleaved.reserve(o.mesh.positions.size() * 8);
        for (size_t i = 0; i < o.mesh.positions.size(); ++i) {
            const Vec3& p = o.mesh.positions[i];
            const Vec3& n = o.mesh.normals[i];
            Vec2 uv = o.mesh.has_uvs() ? o.mesh.uvs[i] : Vec2(0.0f);
            interleaved.insert(interleaved.end(), {p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y});
        }
        glGenVertexArrays(1, &g.vao);
        glGenBuffers(1, &g.vbo);
        glGenBuffers(1, &g.ibo);
        d.meshes.push_back(g);  // owned from here on
        glBindVertexArray(g.vao);
        glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)),
                     interleaved.data(), GL_STATIC_DRAW);
        const auto stride = static_cast<GLsizei>(8 * sizeof(float));
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
        glEnableVertexAttribArray(1);
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                              reinterpret_cast<const void*>(3 * sizeof(float)));
        glEnableVertexAttribArray(2);
        glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride,
                              reinterpret_cast<const void*>(6 * sizeof(float)));
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                     static_cast<GLsizeiptr>(o.mesh.indices.size() * sizeof(uint32_t)),
                     o.mesh.indices.data(), GL_STATIC_DRAW);
        glBindVertexArray(0);
        d.meshes.back().index_count = static_cast<GLsizei>(o.mesh.indices.size());
    }
    glBindBuffer(GL_ARRAY_BUFFER, 0);
}

namespace {

/// The fixed-function state of a scene pass, and the cleared frame.
void begin_scene_pass(const scene::Scene& scene, int width, int height) {
    glViewport(0, 0, width, height);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glFrontFace(GL_CCW);
    glProvokingVertex(GL_LAST_VERTEX_CONVENTION);  // GL_FLAT: the last vertex, as illum
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    const Color& bg = scene.image.background;
    glClearColor(bg.x, bg.y, bg.z, 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

/// Which program draws the scene: its shading, model and lights (textured is per object).
ProgramKey scene_program_key(const scene::RenderSettings& r,
                             const std::vector<shading::PreparedLight>& lights) {
    ProgramKey key;
    if (r.shading == scene::ShadingMode::Flat) {
        key.shading = r.flat_rule == scene::FlatRule::Face ? 0 : 1;
    } else if (r.shading == scene::ShadingMode::Gouraud) {
        key.shading = 2;
    }
    key.model = static_cast<int>(r.model);
    for (const shading::PreparedLight& l : lights)
        key.light_kinds.push_back(shading::light_flags(l));
    key.two_sided = r.two_sided;
    key.local_viewer = r.local_viewer;
    key.shadows = r.shadows;
    key.shadow_filter = r.shadows ? r.shadow_filter : 0;
    return key;
}

/// Vertex-lit shading with shadows interpolates each light's two terms apart, for each side:
/// refused, with the reason, where that is more than this OpenGL's fragment stage takes.
void check_shadow_varyings(const ProgramKey& key) {
    if (key.shading == 3) return;
    GLint most = 0;
    glGetIntegerv(GL_MAX_FRAGMENT_INPUT_COMPONENTS, &most);
    const int sides = key.two_sided ? 2 : 1;
    const int lights = static_cast<int>(key.light_kinds.size());
    const int needed = sides * 3 * (2 + 2 * lights) + 8;  // + position, normal, uv
    if (needed > most) {
        throw std::invalid_argument(fmt::format(
            "shadows with {} shading, {} lights{} need {} interpolated values a fragment in "
            "the viewer, more than this OpenGL's {}: use phong shading, fewer lights{}",
            key.shading == 2 ? "gouraud" : "flat", lights,
            key.two_sided ? " and two-sided lighting" : "", needed, most,
            key.two_sided ? " or one-sided lighting" : ""));
    }
}

}  // namespace

/// One frame's scene pass: what is the same for every object, set once per program.
struct GlRenderer::Impl::ScenePass {
    const scene::Scene& scene;
    const DrawOptions& options;
    Mat4 clip_from_world;
    /// The derived constants from shading::prepare_light, so that both renderers start from
    /// the same numbers.
    std::vector<shading::PreparedLight> lights;
    const raster::ShadowMaps* shadows = nullptr;  ///< render.shadows: the planned views
    const SceneProgram* current = nullptr;

    /// Binds the program for `key` and, when it changes, sets the frame's uniforms.
    const SceneProgram& use(Programs& programs, const ProgramKey& key) {
        const SceneProgram& p = programs.scene_program(key);
        if (&p == current) return p;
        current = &p;
        const scene::RenderSettings& r = scene.render;
        glUseProgram(p.id);
        glUniformMatrix4fv(p.clip_from_world, 1, GL_FALSE, glm::value_ptr(clip_from_world));
        uniform3(p.global_ambient, r.global_ambient);
        uniform3(p.eye, scene.camera.eye);
        uniform3(p.backward, scene.camera.backward());
        glUniform4f(p.terms, options.emission ? 1.0f : 0.0f, options.ambient ? 1.0f : 0.0f,
                    options.diffuse ? 1.0f : 0.0f, options.specular ? 1.0f : 0.0f);
        glUniform1i(p.texture, 0);
        for (size_t i = 0; i < lights.size(); ++i) {
            const shading::PreparedLight& l = lights[i];
            const SceneProgram::LightLocations& u = p.lights[i];
            uniform3(u.position, l.position);
            uniform3(u.ambient, l.ambient);
            uniform3(u.diffuse, l.diffuse);
            uniform3(u.specular, l.specular);
            uniform3(u.attenuation, l.attenuation);
            uniform3(u.spot_direction, l.spot_direction);
            glUniform1f(u.spot_exponent, l.spot_exponent);
            glUniform1f(u.cos_cutoff, l.cos_cutoff);
            glUniform1f(u.spot_scale, l.spot_scale);
            glUniform1f(u.spot_offset, l.spot_offset);
            if (shadows) {
                const raster::LightShadow& ls = shadows->lights()[i];
                glUniform1i(p.shadow_first[i], ls.first_view);
                glUniform1i(p.shadow_count[i], ls.view_count);
            }
        }
        if (shadows) {
            glUniform1i(p.shadow_maps, 1);
            glUniform1i(p.shadow_views, 2);
            glUniform1i(p.shadow_size, shadows->size());
        }
        return p;
    }
};

void GlRenderer::Impl::draw_object(ScenePass& pass, ProgramKey& key, size_t i,
                                   const Mat4& view_from_world) {
    const scene::Scene& scene = pass.scene;
    const scene::Object& o = scene.objects[i];
    const GpuMesh& g = meshes[i];
    if (g.index_count == 0 || o.material >= scene.materials.size()) return;
    const scene::Material& m = scene.materials[o.material];
    Mat4 world_from_object = o.world_from_object();
    // Back faces of a closed surface seen from outside are hidden by its front faces, and
    // llvmpipe shades the ones drawn first: culling them changes no pixel and halves the
    // Phong pass on a sphere. "Outside": the whole bounding box beyond the near plane (so
    // neither the eye nor the near plane is inside the surface); not for mirroring
    // transforms, which swap the faces' winding.
    bool cull =
        g.closed && glm::determinant(Mat3(world_from_object)) > 0.0f &&
        in_front_of_near_plane(view_from_world * world_from_object, g.lo, g.hi, scene.camera.near);
    if (cull) {
        glEnable(GL_CULL_FACE);
    } else {
        glDisable(GL_CULL_FACE);
    }
    // Textured as raster::detail::ObjectTexture::of decides.
    const scene::TextureMap& map = m.texture;
    key.textured =
        map.loaded() && o.mesh.has_uvs() && static_cast<size_t>(map.index) < textures.size();
    key.pbr = m.pbr.has_value();
    const SceneProgram& p = pass.use(programs, key);
    Mat3 normal_from_object = glm::transpose(glm::inverse(Mat3(world_from_object)));
    glUniformMatrix4fv(p.world_from_object, 1, GL_FALSE, glm::value_ptr(world_from_object));
    glUniformMatrix3fv(p.normal_from_object, 1, GL_FALSE, glm::value_ptr(normal_from_object));
    auto set_material = [](const SceneProgram::MaterialLocations& at, const scene::FaceColors& c) {
        uniform3(at.ka, c.ambient);
        uniform3(at.kd, c.diffuse);
        uniform3(at.ks, c.specular);
        uniform3(at.ke, c.emission);
        glUniform1f(at.shininess, c.shininess);
    };
    set_material(p.front, m.front());
    if (key.two_sided) set_material(p.back, m.back.value_or(m.front()));
    if (m.pbr) {
        uniform3(p.pbr_base_color, m.pbr->base_color);
        glUniform1f(p.pbr_metallic, std::clamp(m.pbr->metallic, 0.0f, 1.0f));
        glUniform1f(p.pbr_alpha, shading::pbr_alpha(m.pbr->roughness));
    }
    if (key.textured) {
        const scene::Texture& t = scene.textures[static_cast<size_t>(map.index)];
        glBindTexture(GL_TEXTURE_2D, textures[static_cast<size_t>(map.index)]);
        glSamplerParameteri(sampler, GL_TEXTURE_WRAP_S, gl_wrap(map.sampler.wrap_s));
        glSamplerParameteri(sampler, GL_TEXTURE_WRAP_T, gl_wrap(map.sampler.wrap_t));
        glSamplerParameteri(sampler, GL_TEXTURE_MIN_FILTER, gl_filter(map.sampler.min_filter));
        glSamplerParameteri(sampler, GL_TEXTURE_MAG_FILTER, gl_mag_filter(map.sampler.mag_filter));
        glUniform2f(p.texture_size, static_cast<float>(t.width()), static_cast<float>(t.height()));
        glUniform2f(p.texture_scale, map.scale.x, map.scale.y);
        glUniform2f(p.texture_offset, map.offset.x, map.offset.y);
        const float radians_rotation = radians(map.rotation);
        glUniform2f(p.texture_rotation, std::cos(radians_rotation), std::sin(radians_rotation));
    } else {
        glBindTexture(GL_TEXTURE_2D, 0);
    }
    glBindVertexArray(g.vao);
    glDrawElements(GL_TRIANGLES, g.index_count, GL_UNSIGNED_INT, nullptr);
}

void GlRenderer::Impl::draw_shadow_maps(const scene::Scene& scene, const raster::ShadowMaps& maps,
                                        bool reuse) {
    const int size = maps.size();
    const int layers = std::max<int>(1, static_cast<int>(maps.views().size()));
    if (shadow_maps == 0 || shadow_size != size || shadow_layers != layers) {
        GLint max_layers = 0, max_size = 0;
        glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &max_layers);
        glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
        if (layers > max_layers || size > max_size) {
            throw std::runtime_error(fmt::format(
                "render.shadow_map_size: {} shadow views of {} x {} exceed this OpenGL's array "
                "textures ({} layers of {} x {} at most)",
                layers, size, size, max_layers, max_size, max_size));
        }
        free_shadows();
        glGenTextures(1, &shadow_maps);
        glBindTexture(GL_TEXTURE_2D_ARRAY, shadow_maps);
        glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_R32F, size, size, layers, 0, GL_RED, GL_FLOAT,
                     nullptr);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAX_LEVEL, 0);
        glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
        glGenTextures(1, &shadow_views);
        glGenFramebuffers(1, &shadow_fbo);
        shadow_size = size;
        shadow_layers = layers;
    }
    std::vector<float> views;
    for (const raster::ShadowView& v : maps.views()) {
        const float* m = glm::value_ptr(v.map_from_world);
        views.insert(views.end(), m, m + 16);
        views.insert(views.end(), {v.perspective ? 1.0f : 0.0f, v.near, v.texel_scale, 0.0f});
    }
    views.resize(std::max<size_t>(views.size(), 20), 0.0f);
    std::vector<float> inputs = views;
    inputs.push_back(static_cast<float>(size));
    for (size_t i = 0; i < std::min(scene.objects.size(), meshes.size()); ++i) {
        const scene::Object& o = scene.objects[i];
        const Mat4 m = o.world_from_object();
        inputs.insert(inputs.end(), glm::value_ptr(m), glm::value_ptr(m) + 16);
        const bool casts = o.material < scene.materials.size() &&
                           scene.materials[o.material].transmission == Color(0.0f);
        inputs.push_back(casts ? 1.0f : 0.0f);
    }
    // (Compared bit for bit: a NaN never equals itself, so it redraws, which is safe.)
    if (reuse && inputs == shadow_inputs) return;
    shadow_inputs = std::move(inputs);
    glBindTexture(GL_TEXTURE_2D, shadow_views);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, 5, layers, 0, GL_RGBA, GL_FLOAT, views.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    glBindTexture(GL_TEXTURE_2D, 0);

    // Each view: cleared to "nothing" (the largest float; the rasterizer's +infinity compares
    // the same with every finite depth), then every opaque object's depths kept at their
    // minimum by GL_MIN blending, both faces, no depth buffer.
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
    glViewport(0, 0, size, size);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glEnable(GL_BLEND);
    glBlendEquation(GL_MIN);
    glBlendFunc(GL_ONE, GL_ONE);
    glUseProgram(programs.shadow);
    const GLfloat nothing[4] = {std::numeric_limits<float>::max(), 0.0f, 0.0f, 1.0f};
    for (size_t v = 0; v < maps.views().size(); ++v) {
        const raster::ShadowView& view = maps.views()[v];
        glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, shadow_maps, 0,
                                  static_cast<GLint>(v));
        glClearBufferfv(GL_COLOR, 0, nothing);
        glUniformMatrix4fv(programs.shadow_map_from_world, 1, GL_FALSE,
                           glm::value_ptr(view.map_from_world));
        glUniform1i(programs.shadow_perspective, view.perspective ? 1 : 0);
        glUniform1f(programs.shadow_near, view.near);
        for (size_t i = 0; i < std::min(scene.objects.size(), meshes.size()); ++i) {
            const scene::Object& o = scene.objects[i];
            if (meshes[i].index_count == 0 || o.material >= scene.materials.size()) continue;
            // The casters are the rasterizer's: opaque materials (raster/shadow_map.h).
            if (scene.materials[o.material].transmission != Color(0.0f)) continue;
            Mat4 world_from_object = o.world_from_object();
            glUniformMatrix4fv(programs.shadow_world_from_object, 1, GL_FALSE,
                               glm::value_ptr(world_from_object));
            glBindVertexArray(meshes[i].vao);
            glDrawElements(GL_TRIANGLES, meshes[i].index_count, GL_UNSIGNED_INT, nullptr);
        }
    }
    glBlendEquation(GL_FUNC_ADD);
    glDisable(GL_BLEND);
    glBindVertexArray(0);
    glUseProgram(0);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void GlRenderer::Impl::draw_overlays(const scene::Scene& scene, const DrawOptions& options,
                                     const Mat4& clip_from_world, size_t n) {
    glUseProgram(programs.solid);
    glUniformMatrix4fv(programs.solid_clip_from_world, 1, GL_FALSE,
                       glm::value_ptr(clip_from_world));
    glDepthFunc(GL_LEQUAL);
    for (size_t i = 0; i < n; ++i) {
        const scene::Object& o = scene.objects[i];
        GpuMesh& g = meshes[i];
        Mat4 world_from_object = o.world_from_object();
        glUniformMatrix4fv(programs.solid_world_from_object, 1, GL_FALSE,
                           glm::value_ptr(world_from_object));
        if (options.wireframe && g.index_count > 0) {
            glUniform3f(programs.solid_color, 0.05f, 0.05f, 0.05f);
            glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
            glEnable(GL_POLYGON_OFFSET_LINE);
            glPolygonOffset(-1.0f, -1.0f);  // lines in front of their own faces
            glBindVertexArray(g.vao);
            glDrawElements(GL_TRIANGLES, g.index_count, GL_UNSIGNED_INT, nullptr);
            glDisable(GL_POLYGON_OFFSET_LINE);
            glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
        }
        if (options.normals) {
            make_normals(g, o.mesh, options.normal_length);
            glUniform3f(programs.solid_color, 0.1f, 0.6f, 1.0f);
            glBindVertexArray(g.normals_vao);
            glDrawArrays(GL_LINES, 0, g.normal_vertices);
        }
    }
    glDepthFunc(GL_LESS);
}

void GlRenderer::draw(const scene::Scene& scene, int width, int height,
                      const DrawOptions& options) {
    if (scene.lights.size() > static_cast<size_t>(max_lights)) {
        throw std::invalid_argument("the scene has " + std::to_string(scene.lights.size()) +
                                    " lights; the viewer draws at most " +
                                    std::to_string(max_lights));
    }
    Impl& d = *m_impl;
    std::vector<shading::PreparedLight> lights = shading::prepare_lights(scene.lights);
    ProgramKey key = scene_program_key(scene.render, lights);
    std::optional<raster::ShadowMaps> shadows;
    if (key.shadows) {
        check_shadow_varyings(key);
        shadows = raster::ShadowMaps::plan(scene, lights);  // throws before anything is drawn
        d.draw_shadow_maps(scene, *shadows, options.reuse_shadow_maps);
    }
    d.resize(width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, d.fbo);
    begin_scene_pass(scene, width, height);

    // The same matrix product as the rasterizer's (raster::Rasterizer::Impl::prepare).
    float aspect = static_cast<float>(width) / static_cast<float>(height);
    Impl::ScenePass pass{scene, options,
                         scene.camera.clip_from_view(aspect) * scene.camera.view_from_world(),
                         std::move(lights), shadows ? &*shadows : nullptr};
    if (shadows) {
        glActiveTexture(GL_TEXTURE1);
        glBindTexture(GL_TEXTURE_2D_ARRAY, d.shadow_maps);
        glActiveTexture(GL_TEXTURE2);
        glBindTexture(GL_TEXTURE_2D, d.shadow_views);
    }

    size_t n = std::min(scene.objects.size(), d.meshes.size());
    glActiveTexture(GL_TEXTURE0);
    glBindSampler(0, d.sampler);
    glCullFace(GL_BACK);
    const Mat4 view_from_world = scene.camera.view_from_world();
    for (size_t i = 0; i < n; ++i) d.draw_object(pass, key, i, view_from_world);
    glBindTexture(GL_TEXTURE_2D, 0);
    glBindSampler(0, 0);
    if (shadows) {
        glActiveTexture(GL_TEXTURE1);
        glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
        glActiveTexture(GL_TEXTURE2);
        glBindTexture(GL_TEXTURE_2D, 0);
        glActiveTexture(GL_TEXTURE0);
    }
    glDisable(GL_CULL_FACE);

    if (options.wireframe || options.normals) {
        d.draw_overlays(scene, options, pass.clip_from_world, n);
    }
    glBindVertexArray(0);
    glUseProgram(0);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void GlRenderer::finish() { glFinish(); }

image::Image GlRenderer::read_back() {
    Impl& d = *m_impl;
    image::Image img(d.width, d.height);
    if (d.fbo == 0) return img;
    std::vector<float> rgba(4 * static_cast<size_t>(d.width) * static_cast<size_t>(d.height));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, d.fbo);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, d.width, d.height, GL_RGBA, GL_FLOAT, rgba.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    for (int y = 0; y < d.height; ++y) {
        // GL's row 0 is the bottom one; the image's row 0 is the top.
        const float* row =
            rgba.data() + 4 * static_cast<size_t>(d.height - 1 - y) * static_cast<size_t>(d.width);
        for (int x = 0; x < d.width; ++x) {
            const float* q = row + 4 * static_cast<size_t>(x);
            img.at(x, y) = Color(q[0], q[1], q[2]);
        }
    }
    return img;
}

image::Image GlRenderer::render(const scene::Scene& scene, const DrawOptions& options) {
    upload(scene);
    draw(scene, scene.image.width, scene.image.height, options);
    return read_back();
}

uint32_t GlRenderer::color_texture() const { return m_impl->color; }
int GlRenderer::width() const { return m_impl->width; }
int GlRenderer::height() const { return m_impl->height; }

void GlRenderer::present(Encoding encoding, int x, int y, int w, int h) {
    Impl& d = *m_impl;
    glViewport(x, y, w, h);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glUseProgram(d.programs.present);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, d.color);
    glUniform1i(d.programs.present_frame, 0);
    glUniform1i(d.programs.present_srgb, encoding == Encoding::Srgb ? 1 : 0);
    glBindVertexArray(d.empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    glBindTexture(GL_TEXTURE_2D, 0);
    glUseProgram(0);
}

}  // namespace illum::view
