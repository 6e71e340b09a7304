#include "io/scene_write.h"

#include "io/file_write.h"

#include <fmt/format.h>

#include <initializer_list>
#include <set>
#include <vector>

namespace illum::io {

namespace {

namespace fs = std::filesystem;

/// Shortest text that reads back as the same float; TOML takes "5" for 5.0 where floats go.
std::string number(float x) { return fmt::format("{}", x + 0.0f); }  // + 0: no "-0"

std::string array(std::initializer_list<float> v) {
    std::string out = "[";
    for (float x : v) out += (out.size() > 1 ? ", " : "") + number(x);
    return out + "]";
}
std::string array(const Vec3& v) { return array({v.x, v.y, v.z}); }
std::string array(const Vec2& v) { return array({v.x, v.y}); }

std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
            out += fmt::format("\\u{:04X}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        } else {
            out += c;
        }
    }
    return out + "\"";
}

/// A TOML bare key when it is one, else a quoted key.
std::string key(const std::string& s) {
    bool bare = !s.empty();
    for (char c : s) {
        bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                  c == '_' || c == '-';
        bare = bare && ok;
    }
    return bare ? s : quoted(s);
}

std::string absolute(const std::string& file, const scene::Scene& scene) {
    fs::path p(file);
    if (p.is_relative() && !scene.source_file.empty()) {
        p = fs::path(scene.source_file).parent_path() / p;
    }
    return fs::absolute(p).lexically_normal().string();
}

/// Each material's name in the written file: unique (a model may repeat names, and an MTL
/// material called "default" must not replace illum's default), never empty.
std::vector<std::string> unique_names(const std::vector<scene::Material>& materials) {
    std::vector<std::string> names;
    std::set<std::string> taken;
    for (size_t i = 0; i < materials.size(); ++i) {
        std::string base = i == 0 ? "default" : materials[i].name;
        if (base.empty()) base = "material";
        std::string name = base;
        for (int n = 2; i > 0 && taken.count(name); ++n) name = fmt::format("{}#{}", base, n);
        taken.insert(name);
        names.push_back(name);
    }
    return names;
}

}  // namespace

std::string to_toml(const scene::Scene& s, std::string_view comment) {
    std::string out = fmt::format("# {}\n\n", comment);
    out += to_toml(s.camera) + "\n";
    out += to_toml(s.image) + "\n";
    out += to_toml(s.render) + "\n";
    for (const scene::Light& l : s.lights) out += to_toml(l) + "\n";
    const std::vector<std::string> names = unique_names(s.materials);
    for (size_t i = 0; i < s.materials.size(); ++i) {
        const scene::Material& m = s.materials[i];
        // A texture embedded in a model file (GLB, a data URI) has no file a scene file could
        // name: such a material is left to its mesh file, which brings it (and the texture)
        // again for objects written without `material`.
        if (m.texture.embedded) continue;
        out += "[material." + key(names[i]) + "]\n";
        out += "ambient = " + array(m.ambient) + "\n";
        out += "diffuse = " + array(m.diffuse) + "\n";
        out += "specular = " + array(m.specular) + "\n";
        out += "emission = " + array(m.emission) + "\n";
        out += "shininess = " + number(m.shininess) + "\n";
        if (m.reflectivity != Color(0.0f)) out += "reflectivity = " + array(m.reflectivity) + "\n";
        if (m.transmission != Color(0.0f)) out += "transmission = " + array(m.transmission) + "\n";
        if (m.ior != 1.0f) out += "ior = " + number(m.ior) + "\n";
        if (m.pbr) {
            out += "[material." + key(names[i]) + ".pbr]\n";
            out += "base_color = " + array(m.pbr->base_color) + "\n";
            out += "metallic = " + number(m.pbr->metallic) + "\n";
            out += "roughness = " + number(m.pbr->roughness) + "\n";
        }
        if (m.back) {
            out += "[material." + key(names[i]) + ".back]\n";
            out += "ambient = " + array(m.back->ambient) + "\n";
            out += "diffuse = " + array(m.back->diffuse) + "\n";
            out += "specular = " + array(m.back->specular) + "\n";
            out += "emission = " + array(m.back->emission) + "\n";
            out += "shininess = " + number(m.back->shininess) + "\n";
        }
        if (m.texture.has_file() && !m.texture.loaded()) {
            // A model's texture that did not load was drawn untextured: a scene file naming it
            // would not load at all.
            out += "# texture " + quoted(absolute(m.texture.file, s)) + " did not load\n";
        } else if (m.texture.has_file()) {
            const scene::TextureMap& t = m.texture;
            out += "[material." + key(names[i]) + ".texture]\n";
            out += "file = " + quoted(absolute(t.file, s)) + "\n";
            out += "wrap_s = \"" + scene::to_string(t.sampler.wrap_s) + "\"\n";
            out += "wrap_t = \"" + scene::to_string(t.sampler.wrap_t) + "\"\n";
            out += "min_filter = \"" + scene::to_string(t.sampler.min_filter) + "\"\n";
            out += "mag_filter = \"" + scene::to_string(t.sampler.mag_filter) + "\"\n";
            out += "color_space = \"" + scene::to_string(t.color_space) + "\"\n";
            out += "scale = " + array(t.scale) + "\n";
            out += "offset = " + array(t.offset) + "\n";
            if (t.rotation != 0.0f) out += "rotation = " + number(t.rotation) + "\n";
        }
        out += "\n";
    }
    for (const scene::Object& o : s.objects) {
        out += "[[object]]\n";
        if (!o.name.empty()) out += "name = " + quoted(o.name) + "\n";
        out += fmt::format("shape = \"{}\"\n", scene::to_string(o.shape));
        if (o.shape == scene::ShapeKind::Sphere) {
            out += fmt::format("radius = {}\nstacks = {}\nslices = {}\n", number(o.radius),
                               o.stacks, o.slices);
        }
        if (o.infinite) out += "infinite = true\n";
        if (o.shape == scene::ShapeKind::Mesh) {
            out += "file = " + quoted(absolute(o.file, s)) + "\n";
            if (o.part >= 0) out += fmt::format("part = {}\n", o.part);
        }
        out += "translate = " + array(o.translate) + "\n";
        out += "rotate = " + array(o.rotate) + "\n";
        out += "scale = " + array(o.scale) + "\n";
        if (o.material < s.materials.size() && !s.materials[o.material].texture.embedded) {
            out += "material = " + quoted(names[o.material]) + "\n";
        }
        if (o.normals) {
            out += "normals = \"" + scene::to_string(*o.normals) + "\"\n";
            out += "crease_angle = " + number(o.crease_angle) + "\n";
        }
        if (o.subdivide > 0) {
            out += fmt::format("subdivide = {}\nscheme = \"{}\"\n", o.subdivide,
                               scene::to_string(o.scheme));
        }
        out += "\n";
    }
    return out;
}

void save_scene(const scene::Scene& scene, const std::filesystem::path& path,
                std::string_view comment) {
    std::string text = to_toml(scene, comment);
    io::write_file_atomically(path, std::vector<unsigned char>(text.begin(), text.end()));
}

std::string to_toml(const scene::Camera& c) {
    std::string out = "[camera]\n";
    out += "eye = " + array(c.eye) + "\n";
    out += "target = " + array(c.target) + "\n";
    out += "up = " + array(c.up) + "\n";
    if (c.projection == scene::Projection::Orthographic) {
        out += "projection = \"orthographic\"\n";
        out += "ortho_height = " + number(c.ortho_height) + "\n";
    } else {
        out += "fov = " + number(c.fov) + "\n";
    }
    out += "near = " + number(c.near) + "\n";
    out += "far = " + number(c.far) + "\n";
    return out;
}

std::string to_toml(const scene::Light& l) {
    std::string out = "[[light]]\n";
    if (!l.name.empty()) out += "name = " + quoted(l.name) + "\n";
    out += "position = " + array({l.position.x, l.position.y, l.position.z, l.position.w}) + "\n";
    out += "ambient = " + array(l.ambient) + "\n";
    out += "diffuse = " + array(l.diffuse) + "\n";
    out += "specular = " + array(l.specular) + "\n";
    if (!l.is_directional()) out += "attenuation = " + array(l.attenuation) + "\n";
    if (l.is_spot()) {
        out += "spot_direction = " + array(l.spot_direction) + "\n";
        out += "spot_exponent = " + number(l.spot_exponent) + "\n";
        out += "spot_cutoff = " + number(l.spot_cutoff) + "\n";
        if (l.has_smooth_spot()) {
            out += "spot_inner_cutoff = " + number(l.spot_inner_cutoff) + "\n";
        }
    }
    return out;
}

std::string to_toml(const scene::ImageSettings& image) {
    return fmt::format("[image]\nwidth = {}\nheight = {}\nbackground = {}\nencoding = \"{}\"\n",
                       image.width, image.height, array(image.background),
                       scene::to_string(image.encoding));
}

std::string to_toml(const scene::RenderSettings& r) {
    return fmt::format(
        "[render]\nshading = \"{}\"\nmodel = \"{}\"\nglobal_ambient = {}\nlocal_viewer = {}\n"
        "two_sided = {}\nflat_rule = \"{}\"\nshadows = {}\nshadow_map_size = {}\n"
        "shadow_filter = {}\nmax_depth = {}\nspp = {}\nseed = {}\nfilter = "
        "\"{}\"\nsampler = \"{}\"\ntonemap = \"{}\"\nexposure = {}\ntarget_error = {}\ndenoise = "
        "\"{}\"\n",
        scene::to_string(r.shading), scene::to_string(r.model), array(r.global_ambient),
        r.local_viewer, r.two_sided, scene::to_string(r.flat_rule), r.shadows, r.shadow_map_size,
        r.shadow_filter, r.max_depth, r.spp, r.seed, to_string(r.filter), to_string(r.sampler),
        to_string(r.tonemap), number(r.exposure), number(r.target_error),
        scene::to_string(r.denoise));
}

}  // namespace illum::io
