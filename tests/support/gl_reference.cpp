#include "support/gl_reference.h"

// libOSMesa exports every GL entry point (it carries Mesa's glapi), so GL 2.0+ functions can
// be called directly instead of through OSMesaGetProcAddress.
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

// Mesa keeps a few small allocations (its glapi dispatch, LLVM's JIT state) until the process
// ends; they are not ours. LeakSanitizer reads this hook in every program that links the
// reference, so the sanitizer run of the golden tests reports only illum's own leaks.
#if defined(__SANITIZE_ADDRESS__)
extern "C" const char* __lsan_default_suppressions() {
    return "leak:libOSMesa.so\nleak:libLLVM\nleak:libgallium\nleak:libglapi.so\n";
}
#endif

namespace illum::test {

namespace {

// The lighting shared by both GLSL programs: OpenGL 2.1's equation (section 2.14.1), with the
// specular lobe chosen by u_model, in eye space, reading the state glLight / glMaterial /
// glLightModel set. Written from the spec, not from shading/.
const char* const lighting_glsl = R"(
uniform int u_light_count;
uniform int u_model;  // 0 opengl, 1 phong, 2 blinn-phong, 3 lambert
uniform bool u_local_viewer;

// x^y with OpenGL's 0^0 = 1 (GLSL leaves pow(0, 0) undefined).
float power(float x, float y) { return y == 0.0 ? 1.0 : pow(x, y); }

// The lit colour at eye-space point p with unit normal n, for material (ke, ka, kd, ks, s),
// split as GL_SEPARATE_SPECULAR_COLOR splits it: primary (emission, ambient, diffuse), which a
// GL_MODULATE texture multiplies, and secondary (specular), added after texturing.
void lit_color(vec3 p, vec3 n, vec3 ke, vec3 ka, vec3 kd, vec3 ks, float s,
               out vec3 primary, out vec3 secondary) {
    // Infinite viewer: v = (0, 0, 1) in eye space; local viewer: towards the eye at the origin.
    vec3 v = u_local_viewer ? normalize(-p) : vec3(0.0, 0.0, 1.0);
    vec3 c = ke + gl_LightModel.ambient.rgb * ka;
    vec3 spec = vec3(0.0);
    for (int i = 0; i < gl_MaxLights; ++i) {
        if (i >= u_light_count) break;
        vec4 lp = gl_LightSource[i].position;
        vec3 l;
        float att = 1.0;
        if (lp.w != 0.0) {
            vec3 to_light = lp.xyz / lp.w - p;
            float d = length(to_light);
            l = to_light / d;
            att = 1.0 / (gl_LightSource[i].constantAttenuation +
                         gl_LightSource[i].linearAttenuation * d +
                         gl_LightSource[i].quadraticAttenuation * d * d);
        } else {
            l = normalize(lp.xyz);
        }
        float spot = 1.0;
        if (gl_LightSource[i].spotCutoff != 180.0) {
            // The cosine between the spot axis and the ray from the light to p.
            float cos_angle = dot(-l, normalize(gl_LightSource[i].spotDirection));
            spot = cos_angle >= gl_LightSource[i].spotCosCutoff
                       ? power(max(cos_angle, 0.0), gl_LightSource[i].spotExponent)
                       : 0.0;
        }
        float n_dot_l = dot(n, l);
        vec3 term = ka * gl_LightSource[i].ambient.rgb +
                    max(n_dot_l, 0.0) * kd * gl_LightSource[i].diffuse.rgb;
        vec3 spec_term = vec3(0.0);
        if (n_dot_l > 0.0 && u_model != 3) {  // f_i = 1 only where n.l > 0
            float base;
            if (u_model == 1) {
                vec3 r = 2.0 * n_dot_l * n - l;
                base = max(dot(r, v), 0.0);
            } else {
                vec3 l_plus_v = l + v;
                float len = length(l_plus_v);
                base = len > 0.0 ? max(dot(n, l_plus_v / len), 0.0) : 0.0;
            }
            spec_term = power(base, s) * ks * gl_LightSource[i].specular.rgb;
        }
        c += att * spot * term;
        spec += att * spot * spec_term;
    }
    primary = u_model == 0 ? clamp(c, 0.0, 1.0) : c;
    secondary = u_model == 0 ? clamp(spec, 0.0, 1.0) : spec;
}

void lit_front(vec3 p, vec3 n, out vec3 primary, out vec3 secondary) {
    lit_color(p, n, gl_FrontMaterial.emission.rgb, gl_FrontMaterial.ambient.rgb,
              gl_FrontMaterial.diffuse.rgb, gl_FrontMaterial.specular.rgb,
              gl_FrontMaterial.shininess, primary, secondary);
}
void lit_back(vec3 p, vec3 n, out vec3 primary, out vec3 secondary) {
    lit_color(p, n, gl_BackMaterial.emission.rgb, gl_BackMaterial.ambient.rgb,
              gl_BackMaterial.diffuse.rgb, gl_BackMaterial.specular.rgb,
              gl_BackMaterial.shininess, primary, secondary);
}

// GL_MODULATE and the colour sum: texture * primary + secondary (texture unit 0).
uniform bool u_textured;

// Untextured, the two colours are one (GL_SINGLE_COLOR): summed, and clamped for opengl,
// before they are interpolated.
void single_color(inout vec3 primary, inout vec3 secondary) {
    if (u_textured) return;
    primary += secondary;
    if (u_model == 0) primary = clamp(primary, 0.0, 1.0);
    secondary = vec3(0.0);
}
uniform sampler2D u_texture;
vec3 textured(vec3 primary, vec3 secondary, vec2 st) {
    return (u_textured ? primary * texture2D(u_texture, st).rgb : primary) + secondary;
}
)";

// Phong shading: eye-space position and normal interpolated, lit per fragment.
const char* const phong_vertex_glsl = R"(#version 120
varying vec3 v_position;
varying vec3 v_normal;
void main() {
    vec4 p = gl_ModelViewMatrix * gl_Vertex;
    v_position = p.xyz / p.w;
    // Normalised per vertex as GL_NORMALIZE does, then interpolated and renormalised.
    v_normal = normalize(gl_NormalMatrix * gl_Normal);
    gl_TexCoord[0] = gl_TextureMatrix[0] * gl_MultiTexCoord0;
    gl_Position = ftransform();  // invariant with the fixed-function transform
}
)";

const char* const phong_fragment_glsl = R"(
uniform bool u_two_sided;
varying vec3 v_position;
varying vec3 v_normal;
void main() {
    vec3 n = normalize(v_normal);
    vec3 primary, secondary;
    if (u_two_sided && !gl_FrontFacing) {
        lit_back(v_position, -n, primary, secondary);  // back faces: -n and the back material
    } else {
        lit_front(v_position, n, primary, secondary);
    }
    gl_FragColor = vec4(textured(primary, secondary, gl_TexCoord[0].st),
                        gl_FrontMaterial.diffuse.a);
}
)";

// Flat and Gouraud shading with the GLSL equation: lit per vertex; GL_FLAT / GL_SMOOTH and
// GL_VERTEX_PROGRAM_TWO_SIDE then act on gl_FrontColor / gl_BackColor as on fixed-function
// colours.
const char* const vertex_lit_vertex_glsl = R"(
void main() {
    vec4 pe = gl_ModelViewMatrix * gl_Vertex;
    vec3 p = pe.xyz / pe.w;
    vec3 n = normalize(gl_NormalMatrix * gl_Normal);
    vec3 primary, secondary;
    lit_front(p, n, primary, secondary);
    single_color(primary, secondary);
    gl_FrontColor = vec4(primary, gl_FrontMaterial.diffuse.a);
    gl_FrontSecondaryColor = vec4(secondary, 0.0);
    lit_back(p, -n, primary, secondary);
    single_color(primary, secondary);
    gl_BackColor = vec4(primary, gl_BackMaterial.diffuse.a);
    gl_BackSecondaryColor = vec4(secondary, 0.0);
    gl_TexCoord[0] = gl_TextureMatrix[0] * gl_MultiTexCoord0;
    gl_Position = ftransform();
}
)";

const char* const vertex_lit_fragment_glsl = R"(#version 120
uniform bool u_textured;
uniform sampler2D u_texture;
void main() {
    vec3 primary = gl_Color.rgb, secondary = gl_SecondaryColor.rgb;
    gl_FragColor = vec4((u_textured ? primary * texture2D(u_texture, gl_TexCoord[0].st).rgb
                                    : primary) + secondary, gl_Color.a);
}
)";

const char* gl_error_name(GLenum e) {
    switch (e) {
        case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
        case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
        case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
        case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
        case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
        case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
        default: return "unknown GL error";
    }
}

void check_gl(const char* where) {
    std::string errors;
    for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError()) {
        if (!errors.empty()) errors += ", ";
        errors += gl_error_name(e);
    }
    if (!errors.empty())
        throw std::runtime_error(std::string("OpenGL error in ") + where + ": " + errors);
}

GLuint compile_shader(GLenum type, const std::vector<const char*>& sources, const char* name) {
    GLuint shader = glCreateShader(type);
    glShaderSource(shader, static_cast<GLsizei>(sources.size()), sources.data(), nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint length = 0;
        glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
        std::string log(static_cast<size_t>(length > 0 ? length : 1), '\0');
        glGetShaderInfoLog(shader, length, nullptr, log.data());
        glDeleteShader(shader);
        throw std::runtime_error(std::string("cannot compile GLSL shader '") + name + "': " + log);
    }
    return shader;
}

GLuint link_program(GLuint vs, GLuint fs, const char* name) {
    GLuint program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
    glDeleteShader(vs);  // flagged; freed with the program
    glDeleteShader(fs);
    GLint ok = GL_FALSE;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint length = 0;
        glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
        std::string log(static_cast<size_t>(length > 0 ? length : 1), '\0');
        glGetProgramInfoLog(program, length, nullptr, log.data());
        glDeleteProgram(program);
        throw std::runtime_error(std::string("cannot link GLSL program '") + name + "': " + log);
    }
    return program;
}

struct Program {
    GLuint id = 0;
    GLint light_count = -1, model = -1, local_viewer = -1, two_sided = -1;
    GLint textured = -1, texture = -1;
};

Program make_program(const std::vector<const char*>& vs, const std::vector<const char*>& fs,
                     const char* name) {
    Program p;
    p.id = link_program(compile_shader(GL_VERTEX_SHADER, vs, name),
                        compile_shader(GL_FRAGMENT_SHADER, fs, name), name);
    p.light_count = glGetUniformLocation(p.id, "u_light_count");
    p.model = glGetUniformLocation(p.id, "u_model");
    p.local_viewer = glGetUniformLocation(p.id, "u_local_viewer");
    p.two_sided = glGetUniformLocation(p.id, "u_two_sided");  // -1 in the per-vertex program
    p.textured = glGetUniformLocation(p.id, "u_textured");
    p.texture = glGetUniformLocation(p.id, "u_texture");
    return p;
}

struct GpuMesh {
    GLuint vbo = 0;  ///< interleaved position, normal, texture coordinate
    GLuint ibo = 0;
    GLsizei index_count = 0;
    Mat4 world_from_object{1.0f};
    scene::Material material;
    GLuint texture = 0;  ///< 0: untextured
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

void set_rgba(GLenum face, GLenum pname, const Color& c) {
    const GLfloat v[4] = {c.x, c.y, c.z, 1.0f};
    glMaterialfv(face, pname, v);
}

void set_light_rgba(GLenum light, GLenum pname, const Color& c) {
    const GLfloat v[4] = {c.x, c.y, c.z, 1.0f};
    glLightfv(light, pname, v);
}

}  // namespace

struct GlReference::Impl {
    OSMesaContext context = nullptr;
    std::vector<unsigned char> color;  ///< the RGBA8 buffer OSMesa renders into
    int width = 0, height = 0;
    GlReferenceOptions options;
    Program phong;
    Program vertex_lit;
    GLint max_lights = 8;

    std::vector<GpuMesh> meshes;
    scene::Camera camera;
    scene::RenderSettings render;
    Color background{0.0f};
    std::vector<scene::Light> lights;
    bool uploaded = false;

    void make_current() {
        if (OSMesaMakeCurrent(context, color.data(), GL_UNSIGNED_BYTE, width, height) != GL_TRUE) {
            throw std::runtime_error("OSMesaMakeCurrent failed for " + std::to_string(width) + "x" +
                                     std::to_string(height));
        }
    }

    void resize(int w, int h) {
        if (w <= 0 || h <= 0) throw std::invalid_argument("GlReference: image size must be >= 1");
        if (w == width && h == height) return;
        width = w;
        height = h;
        color.assign(static_cast<size_t>(w) * static_cast<size_t>(h) * 4, 0);
        make_current();
    }

    void free_meshes() {
        for (GpuMesh& m : meshes) {
            glDeleteBuffers(1, &m.vbo);
            glDeleteBuffers(1, &m.ibo);
            if (m.texture != 0) glDeleteTextures(1, &m.texture);
        }
        meshes.clear();
    }
};

GlReference::GlReference(int width, int height, GlReferenceOptions options)
    : m_impl(std::make_unique<Impl>()) {
    Impl& d = *m_impl;
    d.options = options;
    // RGBA colour, 24-bit depth, no stencil or accumulation buffer; compatibility profile, so
    // the fixed-function pipeline and GLSL 1.20 are both there.
    d.context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (d.context == nullptr) throw std::runtime_error("OSMesaCreateContextExt failed");
    try {
        d.resize(width, height);
        glGetIntegerv(GL_MAX_LIGHTS, &d.max_lights);
        d.phong = make_program({phong_vertex_glsl},
                               {"#version 120\n", lighting_glsl, phong_fragment_glsl}, "phong");
        d.vertex_lit = make_program({"#version 120\n", lighting_glsl, vertex_lit_vertex_glsl},
                                    {vertex_lit_fragment_glsl}, "per-vertex");
        check_gl("GlReference set-up");
    } catch (...) {
        OSMesaDestroyContext(d.context);
        throw;
    }
}

GlReference::~GlReference() {
    Impl& d = *m_impl;
    try {
        d.make_current();
        d.free_meshes();
        glDeleteProgram(d.phong.id);
        glDeleteProgram(d.vertex_lit.id);
    } catch (...) {
        // Destroying the context frees its objects anyway.
    }
    OSMesaDestroyContext(d.context);
}

int GlReference::width() const { return m_impl->width; }
int GlReference::height() const { return m_impl->height; }

std::string GlReference::renderer() const {
    m_impl->make_current();
    const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return s != nullptr ? s : "";
}

std::string GlReference::version() const {
    m_impl->make_current();
    const auto* s = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    return s != nullptr ? s : "";
}

void GlReference::upload(const scene::Scene& scene, std::span<const TextureImage> textures) {
    Impl& d = *m_impl;
    const scene::RenderSettings& r = scene.render;
    if (r.shading == scene::ShadingMode::Flat && r.flat_rule == scene::FlatRule::Face) {
        throw std::invalid_argument(
            "GlReference: flat_rule = face has no OpenGL equivalent (GL_FLAT uses the provoking "
            "vertex); use flat_rule = provoking");
    }
    if (static_cast<GLint>(scene.lights.size()) > d.max_lights) {
        throw std::invalid_argument("GlReference: " + std::to_string(scene.lights.size()) +
                                    " lights, but GL_MAX_LIGHTS is " +
                                    std::to_string(d.max_lights));
    }
    for (const scene::Light& l : scene.lights) {
        bool cutoff_ok =
            (l.spot_cutoff >= 0.0f && l.spot_cutoff <= 90.0f) || l.spot_cutoff == 180.0f;
        if (!cutoff_ok || l.spot_exponent < 0.0f || l.spot_exponent > 128.0f) {
            throw std::invalid_argument("GlReference: light outside OpenGL's ranges: " +
                                        l.to_string());
        }
    }
    for (const scene::Object& o : scene.objects) {
        if (o.material >= scene.materials.size()) {
            throw std::invalid_argument("GlReference: object '" + o.name + "' has no material " +
                                        std::to_string(o.material));
        }
        float s = scene.materials[o.material].shininess;
        if (s < 0.0f || s > 128.0f) {
            throw std::invalid_argument("GlReference: shininess outside OpenGL's [0, 128]: " +
                                        scene.materials[o.material].to_string());
        }
        if (o.mesh.normals.size() != o.mesh.positions.size()) {
            throw std::invalid_argument("GlReference: object '" + o.name +
                                        "' has not one normal per position");
        }
        const scene::TextureMap& map = scene.materials[o.material].texture;
        if (map.loaded() && o.mesh.has_uvs()) {
            auto t = static_cast<size_t>(map.index);
            if (t >= textures.size() ||
                textures[t].rgba.size() != 4 * static_cast<size_t>(textures[t].width) *
                                               static_cast<size_t>(textures[t].height)) {
                throw std::invalid_argument("GlReference: object '" + o.name +
                                            "' is textured, but texture " + std::to_string(t) +
                                            " has no 8-bit source image to upload");
            }
        }
    }

    d.resize(scene.image.width, scene.image.height);
    d.make_current();
    d.free_meshes();
    for (const scene::Object& o : scene.objects) {
        GpuMesh m;
        m.world_from_object = o.world_from_object();
        m.material = scene.materials[o.material];
        m.index_count = static_cast<GLsizei>(o.mesh.indices.size());
        std::vector<float> interleaved;
        interleaved.reserve(o.mesh.positions.size() * 8);
        for (size_t i = 0; i < o.mesh.positions.size(); ++i) {
            const Vec3& p = o.mesh.positions[i];
            const Vec3& n = o.mesh.normals[i];
            Vec2 uv = o.mesh.has_uvs() ? o.mesh.uvs[i] : Vec2(0.0f);
            interleaved.insert(interleaved.end(), {p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y});
        }
        glGenBuffers(1, &m.vbo);
        glGenBuffers(1, &m.ibo);
        const scene::TextureMap& map = m.material.texture;
        if (map.loaded() && o.mesh.has_uvs()) {
            // The source bytes, decoded by OpenGL itself (GL_SRGB8_ALPHA8: sRGB to linear before
            // filtering, as GL 2.1 specifies), mipmaps made by OpenGL (GL_GENERATE_MIPMAP).
            const TextureImage& image = textures[static_cast<size_t>(map.index)];
            glGenTextures(1, &m.texture);
            glBindTexture(GL_TEXTURE_2D, m.texture);
            glTexParameteri(GL_TEXTURE_2D, GL_GENERATE_MIPMAP, GL_TRUE);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, gl_wrap(map.sampler.wrap_s));
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, gl_wrap(map.sampler.wrap_t));
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                            gl_filter(map.sampler.min_filter));
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER,
                            gl_filter(map.sampler.mag_filter));
            glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
            // Rows go bottom first (t = 0), as glTexImage2D reads them.
            std::vector<unsigned char> bottom_up(image.rgba.size());
            size_t row = 4 * static_cast<size_t>(image.width);
            for (int y = 0; y < image.height; ++y) {
                std::copy_n(image.rgba.data() + static_cast<size_t>(image.height - 1 - y) * row,
                            row, bottom_up.data() + static_cast<size_t>(y) * row);
            }
            GLint internal =
                map.color_space == scene::ColorSpace::Srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8;
            glTexImage2D(GL_TEXTURE_2D, 0, internal, image.width, image.height, 0, GL_RGBA,
                         GL_UNSIGNED_BYTE, bottom_up.data());
            glBindTexture(GL_TEXTURE_2D, 0);
        }
        d.meshes.push_back(m);  // owned from here on, so a later failure frees them
        glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)),
                     interleaved.data(), GL_STATIC_DRAW);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                     static_cast<GLsizeiptr>(o.mesh.indices.size() * sizeof(uint32_t)),
                     o.mesh.indices.data(), GL_STATIC_DRAW);
    }
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
    check_gl("GlReference::upload");

    d.camera = scene.camera;
    d.render = scene.render;
    d.background = scene.image.background;
    d.lights = scene.lights;
    d.uploaded = true;
}

void GlReference::draw() {
    Impl& d = *m_impl;
    if (!d.uploaded) throw std::logic_error("GlReference::draw before upload");
    d.make_current();
    const scene::RenderSettings& r = d.render;

    glViewport(0, 0, d.width, d.height);
    glDisable(GL_DITHER);  // dithering would perturb the 8-bit values being compared
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    glFrontFace(GL_CCW);
    glClearDepth(1.0);
    glClearColor(d.background.x, d.background.y, d.background.z, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    float aspect = static_cast<float>(d.width) / static_cast<float>(d.height);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixf(glm::value_ptr(d.camera.clip_from_view(aspect)));
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixf(glm::value_ptr(d.camera.view_from_world()));

    // Set with the view matrix loaded, so that GL transforms the world-space positions and spot
    // directions to eye space itself (positions by the modelview, directions by its upper 3x3).
    for (GLint i = 0; i < d.max_lights; ++i) {
        auto light = static_cast<GLenum>(GL_LIGHT0 + i);
        if (static_cast<size_t>(i) >= d.lights.size()) {
            glDisable(light);
            continue;
        }
        const scene::Light& l = d.lights[static_cast<size_t>(i)];
        glEnable(light);
        glLightfv(light, GL_POSITION, glm::value_ptr(l.position));
        set_light_rgba(light, GL_AMBIENT, l.ambient);
        set_light_rgba(light, GL_DIFFUSE, l.diffuse);
        set_light_rgba(light, GL_SPECULAR, l.specular);
        glLightf(light, GL_CONSTANT_ATTENUATION, l.attenuation.x);
        glLightf(light, GL_LINEAR_ATTENUATION, l.attenuation.y);
        glLightf(light, GL_QUADRATIC_ATTENUATION, l.attenuation.z);
        glLightfv(light, GL_SPOT_DIRECTION, glm::value_ptr(l.spot_direction));
        glLightf(light, GL_SPOT_EXPONENT, l.spot_exponent);
        glLightf(light, GL_SPOT_CUTOFF, l.spot_cutoff);
    }
    const GLfloat ambient[4] = {r.global_ambient.x, r.global_ambient.y, r.global_ambient.z, 1.0f};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, r.local_viewer ? GL_TRUE : GL_FALSE);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, r.two_sided ? GL_TRUE : GL_FALSE);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    glEnable(GL_LIGHTING);
    glDisable(GL_COLOR_MATERIAL);
    glEnable(GL_NORMALIZE);
    glShadeModel(r.shading == scene::ShadingMode::Flat ? GL_FLAT : GL_SMOOTH);
    check_gl("GlReference::draw (state)");

    const Program* program = nullptr;
    if (r.shading == scene::ShadingMode::Phong) {
        program = &d.phong;
    } else if (r.model != scene::IlluminationModel::OpenGL || !d.options.fixed_function) {
        program = &d.vertex_lit;
    }
    if (program != nullptr) {
        int model = 0;
        switch (r.model) {
            case scene::IlluminationModel::OpenGL: model = 0; break;
            case scene::IlluminationModel::Phong: model = 1; break;
            case scene::IlluminationModel::BlinnPhong: model = 2; break;
            case scene::IlluminationModel::Lambert: model = 3; break;
        }
        glUseProgram(program->id);
        glUniform1i(program->light_count, static_cast<GLint>(d.lights.size()));
        glUniform1i(program->model, model);
        glUniform1i(program->local_viewer, r.local_viewer ? 1 : 0);
        if (program->two_sided >= 0) glUniform1i(program->two_sided, r.two_sided ? 1 : 0);
        glUniform1i(program->texture, 0);  // texture unit 0
        if (r.two_sided) {
            glEnable(GL_VERTEX_PROGRAM_TWO_SIDE);
        } else {
            glDisable(GL_VERTEX_PROGRAM_TWO_SIDE);
        }
        // The lecture's models are unclamped until the image is written: let per-vertex colours
        // be interpolated unclamped, as illum does (the framebuffer clamps at the end).
        glClampColor(GL_CLAMP_VERTEX_COLOR, model == 0 ? GL_TRUE : GL_FALSE);
        check_gl("GlReference::draw (program)");
    } else {
        glUseProgram(0);
        glClampColor(GL_CLAMP_VERTEX_COLOR, GL_TRUE);
    }

    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    glEnableClientState(GL_TEXTURE_COORD_ARRAY);
    for (const GpuMesh& m : d.meshes) {
        if (m.index_count == 0) continue;
        // The material's scale and offset as the texture matrix: st' = offset + scale st.
        glMatrixMode(GL_TEXTURE);
        glLoadIdentity();
        glTranslatef(m.material.texture.offset.x, m.material.texture.offset.y, 0.0f);
        glRotatef(m.material.texture.rotation, 0.0f, 0.0f, 1.0f);
        glScalef(m.material.texture.scale.x, m.material.texture.scale.y, 1.0f);
        glMatrixMode(GL_MODELVIEW);
        // Textured: the specular colour added after texturing; untextured, one colour (which
        // matters for Gouraud: the two colours are clamped and interpolated separately).
        glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL,
                      m.texture != 0 ? GL_SEPARATE_SPECULAR_COLOR : GL_SINGLE_COLOR);
        if (m.texture != 0) {
            glEnable(GL_TEXTURE_2D);
            glBindTexture(GL_TEXTURE_2D, m.texture);
        } else {
            glDisable(GL_TEXTURE_2D);
            glBindTexture(GL_TEXTURE_2D, 0);
        }
        if (program != nullptr) glUniform1i(program->textured, m.texture != 0 ? 1 : 0);
        glPushMatrix();
        glMultMatrixf(glm::value_ptr(m.world_from_object));
        set_rgba(GL_FRONT_AND_BACK, GL_AMBIENT, m.material.ambient);
        set_rgba(GL_FRONT_AND_BACK, GL_DIFFUSE, m.material.diffuse);
        set_rgba(GL_FRONT_AND_BACK, GL_SPECULAR, m.material.specular);
        set_rgba(GL_FRONT_AND_BACK, GL_EMISSION, m.material.emission);
        glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, m.material.shininess);
        if (const auto& back = m.material.back) {
            set_rgba(GL_BACK, GL_AMBIENT, back->ambient);
            set_rgba(GL_BACK, GL_DIFFUSE, back->diffuse);
            set_rgba(GL_BACK, GL_SPECULAR, back->specular);
            set_rgba(GL_BACK, GL_EMISSION, back->emission);
            glMaterialf(GL_BACK, GL_SHININESS, back->shininess);
        }
        glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
        glVertexPointer(3, GL_FLOAT, 8 * sizeof(float), nullptr);
        glNormalPointer(GL_FLOAT, 8 * sizeof(float),
                        reinterpret_cast<const void*>(3 * sizeof(float)));
        glTexCoordPointer(2, GL_FLOAT, 8 * sizeof(float),
                          reinterpret_cast<const void*>(6 * sizeof(float)));
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
        glDrawElements(GL_TRIANGLES, m.index_count, GL_UNSIGNED_INT, nullptr);
        glPopMatrix();
    }
    glDisableClientState(GL_VERTEX_ARRAY);
    glDisableClientState(GL_NORMAL_ARRAY);
    glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    glDisable(GL_TEXTURE_2D);
    glBindTexture(GL_TEXTURE_2D, 0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
    glUseProgram(0);
    glFinish();
    check_gl("GlReference::draw");
}

image::Image GlReference::read_back() {
    Impl& d = *m_impl;
    d.make_current();
    std::vector<unsigned char> rgba(static_cast<size_t>(d.width) * static_cast<size_t>(d.height) *
                                    4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, d.width, d.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    check_gl("glReadPixels");
    image::Image img(d.width, d.height);
    for (int y = 0; y < d.height; ++y) {
        // GL's row 0 is the bottom one; the image's row 0 is the top.
        const unsigned char* row =
            rgba.data() + static_cast<size_t>(d.height - 1 - y) * static_cast<size_t>(d.width) * 4;
        for (int x = 0; x < d.width; ++x) {
            const unsigned char* p = row + 4 * static_cast<size_t>(x);
            img.at(x, y) = Color(static_cast<float>(p[0]), static_cast<float>(p[1]),
                                 static_cast<float>(p[2])) /
                           255.0f;
        }
    }
    return img;
}

image::Image GlReference::render(const scene::Scene& scene,
                                 std::span<const TextureImage> textures) {
    upload(scene, textures);
    draw();
    return read_back();
}

}  // namespace illum::test
