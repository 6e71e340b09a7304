#include "conformance/scenes.h"

#include "io/texture_io.h"
#include "scene/primitives.h"

#include <stdexcept>
#include <utility>

namespace illum::test {

using scene::IlluminationModel;
using scene::Light;
using scene::Material;
using scene::Mesh;
using scene::Object;
using scene::Scene;
using scene::ShadingMode;
using scene::ShapeKind;

namespace {

// A background whose channels are not on a k + 0.5 rounding tie, so that the clear colour
// itself cannot differ by an LSB.
const Color background{0.05f, 0.07f, 0.12f};

Scene base_scene(ShadingMode shading, int width = 256, int height = 256) {
    Scene s;
    s.image.width = width;
    s.image.height = height;
    s.image.background = background;
    s.image.encoding = Encoding::Raw;
    s.render.shading = shading;
    s.render.model = IlluminationModel::OpenGL;
    s.render.flat_rule = scene::FlatRule::Provoking;
    s.camera.eye = Vec3(0.0f, 0.0f, 4.0f);
    s.camera.target = Vec3(0.0f);
    s.camera.fov = 45.0f;
    s.camera.near = 0.5f;
    s.camera.far = 20.0f;
    s.materials.clear();
    return s;
}

uint32_t add_material(Scene& s, Material m) {
    s.materials.push_back(std::move(m));
    return static_cast<uint32_t>(s.materials.size() - 1);
}

Object& add_object(Scene& s, std::string name, Mesh mesh, uint32_t material) {
    Object o;
    o.name = std::move(name);
    o.shape = ShapeKind::Mesh;
    o.mesh = std::move(mesh);
    o.material = material;
    s.objects.push_back(std::move(o));
    return s.objects.back();
}

Object& add_sphere(Scene& s, int stacks, int slices, uint32_t material) {
    Object& o = add_object(s, "sphere", scene::make_sphere(1.0f, stacks, slices), material);
    o.shape = ShapeKind::Sphere;
    o.stacks = stacks;
    o.slices = slices;
    return o;
}

Material shiny(float shininess) {
    Material m;
    m.name = "shiny";
    m.ambient = Color(0.25f, 0.1f, 0.1f);
    m.diffuse = Color(0.7f, 0.22f, 0.18f);
    m.specular = Color(0.8f, 0.8f, 0.7f);
    m.shininess = shininess;
    return m;
}

Light point_light(Vec3 p) {
    Light l;
    l.position = Vec4(p, 1.0f);
    l.ambient = Color(0.1f);
    l.diffuse = Color(1.0f);
    l.specular = Color(1.0f);
    return l;
}

// A sphere lit by one point light up, right and in front.
Scene sphere_scene(ShadingMode shading, float shininess, int stacks, int slices) {
    Scene s = base_scene(shading);
    add_sphere(s, stacks, slices, add_material(s, shiny(shininess)));
    s.lights.push_back(point_light(Vec3(4.0f, 4.0f, 6.0f)));
    return s;
}

// The lecture's OpenGL example: light 0 a point light above, light 1 a directional light from
// below, seen from the side so that both hemispheres show.
Scene lecture_scene(ShadingMode shading, bool light0, bool light1) {
    Scene s = base_scene(shading);
    Material m;
    m.name = "lecture";
    m.ambient = Color(0.3f, 0.8f, 0.1f);
    m.diffuse = Color(0.3f, 0.8f, 0.1f);
    m.specular = Color(0.9f);
    m.shininess = 30.0f;
    add_sphere(s, 32, 64, add_material(s, m));
    // Slightly above the equator, so the highlights of both lights are in view.
    s.camera.eye = Vec3(0.0f, 1.0f, 4.0f);
    Light l;
    l.ambient = Color(0.1f);
    l.diffuse = Color(1.0f);
    l.specular = Color(1.0f);
    if (light0) {
        l.position = Vec4(0.0f, 10.0f, 0.0f, 1.0f);
        s.lights.push_back(l);
    }
    if (light1) {
        l.position = Vec4(0.0f, -10.0f, 0.0f, 0.0f);
        s.lights.push_back(l);
    }
    return s;
}

Material matte(Color kd) {
    Material m;
    m.name = "matte";
    m.ambient = kd;
    m.diffuse = kd;
    m.specular = Color(0.3f);
    m.shininess = 8.0f;
    return m;
}

// A sphere above a floor, lit by a point light with non-trivial attenuation.
Scene attenuation_scene(ShadingMode shading) {
    Scene s = base_scene(shading, 320, 240);
    s.camera.eye = Vec3(0.0f, 2.5f, 5.0f);
    s.camera.target = Vec3(0.0f, -0.3f, 0.0f);
    add_sphere(s, 32, 64, add_material(s, shiny(20.0f)));
    Object& floor =
        add_object(s, "floor", make_grid(48), add_material(s, matte({0.6f, 0.6f, 0.55f})));
    floor.translate = Vec3(0.0f, -1.0f, 0.0f);
    floor.scale = Vec3(3.0f, 1.0f, 3.0f);
    Light l = point_light(Vec3(1.5f, 1.8f, 1.2f));
    l.attenuation = Vec3(0.4f, 0.25f, 0.08f);
    s.lights.push_back(l);
    return s;
}

// A spot light shining obliquely onto a finely tessellated plane.
Scene spot_scene(ShadingMode shading) {
    Scene s = base_scene(shading);
    s.camera.eye = Vec3(0.0f, 3.0f, 3.5f);
    s.camera.target = Vec3(0.0f, -0.5f, 0.0f);
    Object& plane = add_object(s, "plane", make_grid(96), add_material(s, shiny(16.0f)));
    plane.scale = Vec3(2.5f, 1.0f, 2.5f);
    Light l = point_light(Vec3(-0.5f, 2.0f, 0.3f));
    l.spot_direction = Vec3(0.3f, -1.0f, -0.2f);
    l.spot_cutoff = 30.0f;
    l.spot_exponent = 10.0f;
    s.lights.push_back(l);
    return s;
}

// A directional light that is also a spot: OpenGL applies the spot factor to w = 0 lights, and
// since the direction to the light is the same everywhere the factor is a constant.
Scene spot_directional_scene() {
    Scene s = base_scene(ShadingMode::Phong);
    add_sphere(s, 32, 64, add_material(s, shiny(30.0f)));
    Light l;
    l.position = Vec4(0.4f, 0.6f, 1.0f, 0.0f);
    l.ambient = Color(0.1f);
    l.spot_direction = Vec3(-0.2f, -0.6f, -1.0f);  // within 60 degrees of -position
    l.spot_cutoff = 60.0f;
    l.spot_exponent = 4.0f;
    s.lights.push_back(l);
    return s;
}

// A close camera with a wide field of view, where the local viewer's v differs most from the
// infinite viewer's (0, 0, 1).
Scene local_viewer_scene(ShadingMode shading) {
    Scene s = base_scene(shading);
    s.camera.eye = Vec3(0.0f, 0.0f, 2.6f);
    s.camera.fov = 60.0f;
    s.render.local_viewer = true;
    add_sphere(s, 32, 64, add_material(s, shiny(30.0f)));
    s.lights.push_back(point_light(Vec3(-3.0f, 2.0f, 3.0f)));
    s.lights.push_back(point_light(Vec3(3.0f, -1.0f, 2.0f)));
    return s;
}

// Emission and a coloured global ambient on top of a dim light.
Scene emission_scene(ShadingMode shading) {
    Scene s = base_scene(shading);
    s.render.global_ambient = Color(0.3f, 0.2f, 0.4f);
    Material m = shiny(10.0f);
    m.ambient = Color(0.5f, 0.4f, 0.3f);
    m.emission = Color(0.1f, 0.2f, 0.05f);
    add_sphere(s, 24, 48, add_material(s, m));
    Light l = point_light(Vec3(-4.0f, 3.0f, 5.0f));
    l.diffuse = Color(0.5f);
    l.specular = Color(0.6f);
    s.lights.push_back(l);
    return s;
}

// A sphere with the cap that faces the camera cut away, so its inside (back faces) shows.
// `back_material`: the inside has OpenGL's back material (glMaterialfv GL_BACK), every colour
// and the shininess unlike the front's.
Scene open_sphere_scene(ShadingMode shading, bool two_sided, bool back_material = false) {
    Scene s = base_scene(shading);
    s.render.two_sided = two_sided;
    Mesh sphere = scene::make_sphere(1.0f, 24, 48);
    Mesh open = sphere;
    open.indices.clear();
    for (size_t t = 0; t < sphere.triangle_count(); ++t) {
        const uint32_t* tri = &sphere.indices[3 * t];
        float z =
            (sphere.positions[tri[0]].z + sphere.positions[tri[1]].z + sphere.positions[tri[2]].z) /
            3.0f;
        if (z < 0.35f) open.indices.insert(open.indices.end(), tri, tri + 3);
    }
    scene::Material m = shiny(20.0f);
    if (back_material) {
        m.back = scene::FaceColors{Color(0.25f, 0.05f, 0.1f), Color(0.9f, 0.3f, 0.1f),
                                   Color(0.2f, 0.4f, 0.9f), Color(0.02f, 0.0f, 0.06f), 6.0f};
    }
    Object& o = add_object(s, "open_sphere", std::move(open), add_material(s, m));
    o.rotate = Vec3(-20.0f, 25.0f, 0.0f);
    // In front of the opening, so that the inside is lit: lit front faces would need n.l > 0
    // on the outside, the back faces with two_sided on the inside.
    s.lights.push_back(point_light(Vec3(1.0f, 1.5f, 4.0f)));
    return s;
}

// A non-uniformly scaled, rotated sphere: normals by the inverse transpose, then GL_NORMALIZE.
Scene ellipsoid_scene(ShadingMode shading) {
    Scene s = base_scene(shading);
    Object& o = add_sphere(s, 20, 40, add_material(s, shiny(25.0f)));
    o.scale = Vec3(1.4f, 0.7f, 1.0f);
    o.rotate = Vec3(20.0f, 30.0f, 10.0f);
    o.translate = Vec3(0.1f, -0.1f, 0.0f);
    s.lights.push_back(point_light(Vec3(3.0f, 4.0f, 5.0f)));
    return s;
}

// Two interpenetrating objects, for the depth test, at a non-square aspect.
Scene depth_scene(ShadingMode shading) {
    Scene s = base_scene(shading, 320, 240);
    add_sphere(s, 12, 24, add_material(s, shiny(30.0f)));
    Object& cube =
        add_object(s, "cube", scene::make_cube(), add_material(s, matte({0.2f, 0.4f, 0.8f})));
    cube.shape = ShapeKind::Cube;
    cube.scale = Vec3(0.6f);
    cube.rotate = Vec3(30.0f, 40.0f, 0.0f);
    cube.translate = Vec3(0.9f, 0.2f, 0.5f);
    s.lights.push_back(point_light(Vec3(-2.0f, 3.0f, 4.0f)));
    Light fill;
    fill.position = Vec4(1.0f, -0.5f, 0.5f, 0.0f);
    fill.diffuse = Color(0.3f, 0.3f, 0.4f);
    fill.specular = Color(0.2f);
    s.lights.push_back(fill);
    return s;
}

// An orthographic camera: the infinite viewer is then exact.
Scene ortho_scene() {
    Scene s = sphere_scene(ShadingMode::Gouraud, 30.0f, 24, 48);
    s.camera.projection = scene::Projection::Orthographic;
    s.camera.ortho_height = 2.6f;
    return s;
}

// ---- Textured scenes ----------------------------------------------------------------------
// The texture images are made here as 8-bit RGBA bytes; illum decodes them with
// io::texture_from_rgba8, OpenGL with its own sRGB (or linear) conversion and mipmap generation.

/// Cells of distinct colours, `cell` texels square, with a one-texel dark border per cell, so
/// that both smooth (bilinear) and sharp (nearest, borders) content is compared.
TextureImage cells_image(int width, int height, int cell) {
    TextureImage img{width, height, {}};
    img.rgba.resize(4 * static_cast<size_t>(width) * static_cast<size_t>(height));
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            int i = x / cell, j = y / cell;
            bool border = x % cell == 0 || y % cell == 0;
            uint8_t* p = &img.rgba[4 * (static_cast<size_t>(y) * static_cast<size_t>(width) +
                                        static_cast<size_t>(x))];
            p[0] = border ? 25 : static_cast<uint8_t>(60 + (i * 53 + j * 19) % 190);
            p[1] = border ? 30 : static_cast<uint8_t>(50 + (i * 29 + j * 71) % 200);
            p[2] = border ? 35 : static_cast<uint8_t>(40 + (i * 97 + j * 37) % 210);
            p[3] = 255;
        }
    }
    return img;
}

/// Black and white checks `check` texels wide.
TextureImage checker_image(int size, int check) {
    TextureImage img{size, size, {}};
    img.rgba.resize(4 * static_cast<size_t>(size) * static_cast<size_t>(size));
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            uint8_t v = ((x / check) + (y / check)) % 2 == 0 ? 235 : 20;
            uint8_t* p = &img.rgba[4 * (static_cast<size_t>(y) * static_cast<size_t>(size) +
                                        static_cast<size_t>(x))];
            p[0] = v;
            p[1] = v;
            p[2] = v;
            p[3] = 255;
        }
    }
    return img;
}

/// Adds `image` to the scene's textures (decoded by illum) and to the reference's sources.
int32_t add_texture(ConformanceScene& c, TextureImage image, scene::ColorSpace space) {
    c.scene.textures.push_back(
        io::texture_from_rgba8("conformance", image.width, image.height, image.rgba, space));
    c.textures.push_back(std::move(image));
    return static_cast<int32_t>(c.scene.textures.size() - 1);
}

Material textured_material(int32_t texture, scene::TextureSampler sampler,
                           scene::ColorSpace space = scene::ColorSpace::Srgb) {
    Material m;
    m.name = "textured";
    m.ambient = Color(0.6f);
    m.diffuse = Color(0.9f, 0.85f, 0.8f);
    m.specular = Color(0.6f);
    m.shininess = 20.0f;
    m.emission = Color(0.05f, 0.02f, 0.0f);
    m.texture.file = "conformance";
    m.texture.index = texture;
    m.texture.sampler = sampler;
    m.texture.color_space = space;
    return m;
}

// A tilted square close to the camera: a 16 x 16 texture magnified (each texel ~ 12 pixels),
// repeated 1.5 times (scale), lit by a point light with a highlight on top of the texture.
// `rotation`: the texture matrix's (glRotatef about z, between the translation and the scale).
ConformanceScene textured_quad_scene(std::string name, ShadingMode shading,
                                     scene::TextureSampler sampler,
                                     scene::ColorSpace space = scene::ColorSpace::Srgb,
                                     float rotation = 0.0f) {
    ConformanceScene c{std::move(name), base_scene(shading), {}, false};
    int32_t t = add_texture(c, cells_image(16, 16, 4), space);
    Material m = textured_material(t, sampler, space);
    m.texture.scale = Vec2(1.5f, 1.5f);
    m.texture.offset = Vec2(-0.2f, 0.1f);
    m.texture.rotation = rotation;
    Object& quad = add_object(c.scene, "quad", make_grid(16), add_material(c.scene, m));
    quad.rotate = Vec3(70.0f, 15.0f, 0.0f);  // facing the camera, tilted back
    quad.scale = Vec3(1.3f);
    c.scene.lights.push_back(point_light(Vec3(1.0f, 2.0f, 4.0f)));
    return c;
}

// A textured sphere: the texture both magnified (centre) and minified (towards the rim and
// the poles), trilinear, with the seam and the poles in view.
ConformanceScene textured_sphere_scene(ShadingMode shading) {
    ConformanceScene c{"textured_sphere", base_scene(shading), {}, true};
    scene::TextureSampler sampler;  // repeat, trilinear, linear
    int32_t t = add_texture(c, cells_image(128, 64, 8), scene::ColorSpace::Srgb);
    Object& sphere =
        add_sphere(c.scene, 32, 64, add_material(c.scene, textured_material(t, sampler)));
    sphere.rotate = Vec3(25.0f, 160.0f, 0.0f);  // the seam (s = 0) and the north pole in view
    c.scene.lights.push_back(point_light(Vec3(3.0f, 4.0f, 6.0f)));
    return c;
}

// A floor receding to the horizon under a 256 x 256 checker repeated 16 times: strong
// minification, where the mipmap level follows the texture-coordinate derivatives.
ConformanceScene textured_floor_scene(std::string name, scene::TextureFilter min_filter) {
    ConformanceScene c{std::move(name), base_scene(ShadingMode::Gouraud, 320, 240), {}, true};
    c.scene.camera.eye = Vec3(0.0f, 1.0f, 4.0f);
    c.scene.camera.target = Vec3(0.0f, 0.2f, -10.0f);
    c.scene.camera.far = 60.0f;
    scene::TextureSampler sampler;
    sampler.min_filter = min_filter;
    int32_t t = add_texture(c, checker_image(256, 16), scene::ColorSpace::Srgb);
    Material m = textured_material(t, sampler);
    m.specular = Color(0.0f);
    m.texture.scale = Vec2(16.0f);
    Object& floor = add_object(c.scene, "floor", make_grid(32), add_material(c.scene, m));
    floor.scale = Vec3(30.0f, 1.0f, 30.0f);
    Light l;
    l.position = Vec4(0.2f, 1.0f, 0.5f, 0.0f);
    l.ambient = Color(0.2f);
    c.scene.lights.push_back(l);
    return c;
}

}  // namespace

std::vector<ConformanceScene> textured_conformance_scenes() {
    const ShadingMode flat = ShadingMode::Flat;
    const ShadingMode gouraud = ShadingMode::Gouraud;
    const ShadingMode phong = ShadingMode::Phong;
    scene::TextureSampler linear;  // mag linear; the quads are magnified everywhere
    scene::TextureSampler nearest;
    nearest.mag_filter = scene::TextureFilter::Nearest;
    nearest.min_filter = scene::TextureFilter::Nearest;
    scene::TextureSampler clamp = linear;
    clamp.wrap_s = clamp.wrap_t = scene::TextureWrap::ClampToEdge;
    scene::TextureSampler mirrored = linear;
    mirrored.wrap_s = mirrored.wrap_t = scene::TextureWrap::MirroredRepeat;
    std::vector<ConformanceScene> scenes;
    scenes.push_back(textured_quad_scene("textured_linear_phong", phong, linear));
    scenes.push_back(textured_quad_scene("textured_linear_gouraud", gouraud, linear));
    scenes.push_back(textured_quad_scene("textured_linear_flat", flat, linear));
    scenes.push_back(textured_quad_scene("textured_nearest", phong, nearest));
    scenes.push_back(textured_quad_scene("textured_clamp", gouraud, clamp));
    scenes.push_back(textured_quad_scene("textured_mirrored", gouraud, mirrored));
    scenes.push_back(
        textured_quad_scene("textured_linear_space", phong, linear, scene::ColorSpace::Linear));
    scenes.push_back(
        textured_quad_scene("textured_rotated", phong, linear, scene::ColorSpace::Srgb, 30.0f));
    scenes.push_back(textured_quad_scene("textured_rotated_gouraud", gouraud, linear,
                                         scene::ColorSpace::Srgb, -50.0f));
    scenes.push_back(textured_sphere_scene(phong));
    scenes.push_back(
        textured_floor_scene("textured_floor_trilinear", scene::TextureFilter::LinearMipmapLinear));
    scenes.push_back(textured_floor_scene("textured_floor_bilinear_mipmap",
                                          scene::TextureFilter::LinearMipmapNearest));
    return scenes;
}

Mesh make_grid(int segments) {
    Mesh mesh;
    auto n = static_cast<float>(segments);
    for (int j = 0; j <= segments; ++j) {
        float z = 1.0f - 2.0f * static_cast<float>(j) / n;  // from +z to -z, as make_plane
        for (int i = 0; i <= segments; ++i) {
            float x = -1.0f + 2.0f * static_cast<float>(i) / n;
            mesh.positions.emplace_back(x, 0.0f, z);
            mesh.normals.emplace_back(0.0f, 1.0f, 0.0f);
            mesh.uvs.emplace_back((x + 1.0f) / 2.0f, (1.0f - z) / 2.0f);  // as make_plane
        }
    }
    auto vertex = [segments](int i, int j) {
        return static_cast<uint32_t>(j * (segments + 1) + i);
    };
    for (int j = 0; j < segments; ++j) {
        for (int i = 0; i < segments; ++i) {
            uint32_t a = vertex(i, j), b = vertex(i + 1, j);
            uint32_t c = vertex(i + 1, j + 1), d = vertex(i, j + 1);
            mesh.indices.insert(mesh.indices.end(),
                                {a, b, c, a, c, d});  // counter-clockwise from +y
        }
    }
    return mesh;
}

std::vector<ConformanceScene> conformance_scenes() {
    const ShadingMode flat = ShadingMode::Flat;
    const ShadingMode gouraud = ShadingMode::Gouraud;
    const ShadingMode phong = ShadingMode::Phong;
    return {
        {"sphere_s3", sphere_scene(phong, 3.0f, 32, 64)},
        {"sphere_s10", sphere_scene(phong, 10.0f, 32, 64)},
        {"sphere_s30", sphere_scene(phong, 30.0f, 32, 64)},
        {"sphere_s30_gouraud", sphere_scene(gouraud, 30.0f, 32, 64)},
        {"lowpoly_flat", sphere_scene(flat, 30.0f, 8, 12)},
        {"lowpoly_gouraud", sphere_scene(gouraud, 30.0f, 8, 12)},
        {"lowpoly_phong", sphere_scene(phong, 30.0f, 8, 12)},
        {"lecture_light0", lecture_scene(phong, true, false)},
        {"lecture_light1", lecture_scene(phong, false, true)},
        {"lecture_both", lecture_scene(phong, true, true)},
        {"lecture_both_gouraud", lecture_scene(gouraud, true, true)},
        {"attenuation", attenuation_scene(phong)},
        {"attenuation_gouraud", attenuation_scene(gouraud)},
        {"spot_plane", spot_scene(phong)},
        {"spot_plane_gouraud", spot_scene(gouraud)},
        {"spot_directional", spot_directional_scene()},
        {"local_viewer", local_viewer_scene(phong)},
        {"local_viewer_gouraud", local_viewer_scene(gouraud)},
        {"emission_ambient", emission_scene(phong)},
        {"emission_ambient_gouraud", emission_scene(gouraud)},
        {"two_sided", open_sphere_scene(phong, true)},
        {"two_sided_gouraud", open_sphere_scene(gouraud, true)},
        {"one_sided_gouraud", open_sphere_scene(gouraud, false)},
        {"back_material", open_sphere_scene(phong, true, true)},
        {"back_material_gouraud", open_sphere_scene(gouraud, true, true)},
        {"back_material_flat", open_sphere_scene(flat, true, true)},
        // Without two-sided lighting OpenGL never reads GL_BACK: the front colours everywhere.
        {"back_material_one_sided", open_sphere_scene(gouraud, false, true)},
        {"ellipsoid", ellipsoid_scene(phong)},
        {"ellipsoid_gouraud", ellipsoid_scene(gouraud)},
        {"depth_flat", depth_scene(flat)},
        {"depth_phong", depth_scene(phong)},
        {"ortho_gouraud", ortho_scene()},
    };
}

ConformanceScene conformance_scene(const std::string& name) {
    for (ConformanceScene& c : conformance_scenes()) {
        if (c.name == name) return std::move(c);
    }
    for (ConformanceScene& c : textured_conformance_scenes()) {
        if (c.name == name) return std::move(c);
    }
    throw std::out_of_range("no conformance scene '" + name + "'");
}

std::vector<std::string> conformance_scene_names() {
    std::vector<std::string> names;
    for (const ConformanceScene& c : conformance_scenes()) names.push_back(c.name);
    return names;
}

}  // namespace illum::test
