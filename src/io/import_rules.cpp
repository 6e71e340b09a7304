#include "io/import_rules.h"

#include "core/error.h"
#include "core/text.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <system_error>

namespace illum::io::rules {

namespace fs = std::filesystem;

File open_mesh_file(const fs::path& path) {
    const std::string shown = path.string();
    std::error_code ec;
    fs::file_status status = fs::status(path, ec);
    if (!fs::exists(status)) {
        throw IoError(fmt::format("cannot open mesh file \"{}\": no such file", shown));
    }
    if (fs::is_directory(status)) {
        throw IoError(fmt::format("cannot open mesh file \"{}\": is a directory", shown));
    }
    // A FIFO would block the open, a device such as /dev/zero never end.
    if (!fs::is_regular_file(status)) {
        throw IoError(
            fmt::format("cannot open mesh file \"{}\": not a regular file (a FIFO, "
                        "socket or device)",
                        shown));
    }
    File file(std::fopen(shown.c_str(), "rb"));
    if (!file) {
        throw IoError(fmt::format("cannot open mesh file \"{}\": {}", shown, std::strerror(errno)));
    }
    std::setvbuf(file.get(), nullptr, _IONBF, 0);
    return file;
}

bool is_degenerate(const Vec3& a, const Vec3& b, const Vec3& c) {
    if (a == b || b == c || a == c) return true;
    double ux = double{b.x} - a.x, uy = double{b.y} - a.y, uz = double{b.z} - a.z;
    double vx = double{c.x} - a.x, vy = double{c.y} - a.y, vz = double{c.z} - a.z;
    return uy * vz - uz * vy == 0.0 && uz * vx - ux * vz == 0.0 && ux * vy - uy * vx == 0.0;
}

std::string dropped_note(size_t degenerate) {
    if (degenerate == 0) return {};
    return fmt::format(" ({} degenerate triangle{} dropped)", degenerate,
                       degenerate == 1 ? "" : "s");
}

std::string resolve_model_file(std::string name, const fs::path& model) {
    auto resolve = [&](const std::string& n) {
        fs::path p(n);
        return p.is_absolute() ? n : (model.parent_path() / p).lexically_normal().string();
    };
    std::string resolved = resolve(name);
    std::error_code ec;
    if (name.find('\\') != std::string::npos && !fs::exists(resolved, ec)) {
        std::replace(name.begin(), name.end(), '\\', '/');
        resolved = resolve(name);
    }
    return resolved;
}

namespace {

/// `p` made absolute with every symlink resolved (the part that does not exist yet kept as
/// written, normalised); empty when that fails.
fs::path resolved_path(const fs::path& p) {
    std::error_code ec;
    fs::path absolute = fs::absolute(p, ec);
    if (ec) return {};
    fs::path canonical = fs::weakly_canonical(absolute, ec);
    if (ec) return {};
    // "/srv/job/" has an empty last element, which no file path shares.
    if (canonical.has_relative_path() && canonical.filename().empty()) {
        canonical = canonical.parent_path();
    }
    return canonical;
}

}  // namespace

/// Paths are quoted whole, up to PATH_MAX: a longer "path" from a file is no path at all.
constexpr size_t path_chars = 4096;

bool is_confined(const fs::path& file, const fs::path& root) {
    if (root.empty()) return true;
    fs::path r = resolved_path(root);
    fs::path f = resolved_path(file);
    if (r.empty() || f.empty()) return false;
    auto [at_root, at_file] = std::mismatch(r.begin(), r.end(), f.begin(), f.end());
    return at_root == r.end();
}

void check_confined(const fs::path& file, std::string_view what, const std::string& referrer,
                    const fs::path& root) {
    if (is_confined(file, root)) return;
    fs::path resolved = resolved_path(file);
    throw IoError(fmt::format(
        "{} \"{}\" named by \"{}\" resolves to \"{}\", outside the "
        "folder that references are confined to (\"{}\")",
        what, cut(file.string(), path_chars), referrer,
        cut(resolved.empty() ? file.string() : resolved.string(), path_chars), root.string()));
}

namespace {

std::optional<Color> finite(const std::optional<Color>& c) {
    if (c && std::isfinite(c->x) && std::isfinite(c->y) && std::isfinite(c->z)) return c;
    return std::nullopt;
}

std::optional<float> finite(const std::optional<float>& x) {
    if (x && std::isfinite(*x)) return x;
    return std::nullopt;
}

}  // namespace

void apply_classic_material(const ClassicMaterialKeys& keys, scene::Material& out) {
    if (auto c = finite(keys.ambient)) out.ambient = *c;
    if (auto c = finite(keys.diffuse)) out.diffuse = *c;
    if (auto c = finite(keys.specular)) out.specular = *c;
    if (auto c = finite(keys.emission)) out.emission = *c;
    // MTL's Ns is the Phong exponent itself (0..1000), so it is kept as it is.
    if (auto s = finite(keys.shininess); s && *s >= 0.0f) out.shininess = *s;
    if (auto ior = finite(keys.ior); ior && *ior > 0.0f) out.ior = *ior;
    // The MTL specification has d only; Tr (1 - d, from other programs) counts without a d.
    if (auto d = finite(keys.dissolve)) {
        out.opacity = std::clamp(*d, 0.0f, 1.0f);
    } else if (auto tr = finite(keys.transparency)) {
        out.opacity = std::clamp(1.0f - *tr, 0.0f, 1.0f);
    }
    out.texture.file = keys.texture;
    const Color base = out.diffuse;  // Kd, before illum 0 moves it to the emission
    if (keys.illum) {
        out.illum_model = *keys.illum;
        apply_illum(out.illum_model, out, finite(keys.transmission_filter).value_or(Color(1.0f)));
    }
    auto roughness = finite(keys.roughness), metallic = finite(keys.metallic);
    if ((roughness || metallic) && out.illum_model != 0) {
        float r = 1.0f;
        if (roughness) {
            r = *roughness;
        } else if (auto ns = finite(keys.shininess)) {
            r = 1.0f - std::sqrt(std::clamp(*ns, 0.0f, 1000.0f) / 1000.0f);  // Blender's rule
        }
        out.pbr = scene::PbrMaterial{base, std::clamp(metallic.value_or(0.0f), 0.0f, 1.0f),
                                     std::clamp(r, 0.0f, 1.0f)};
        if (!finite(keys.ambient)) out.ambient = base;
    }
}

void apply_illum(int illum, scene::Material& out, Color transmission_filter) {
    switch (illum) {
        case 0:  // colour on, ambient off: the constant colour Kd, unlit
            out.emission = out.diffuse;
            out.ambient = out.diffuse = out.specular = Color(0.0f);
            break;
        case 1:  // colour on, ambient on: no highlight
            out.specular = Color(0.0f);
            break;
        case 3:  // reflection on, ray trace on
        case 5:  // + Fresnel
        case 8:  // reflection on, ray trace off
            out.reflectivity = out.specular;
            break;
        case 4:  // glass on (transparency from d), ray-traced reflection
        case 9:  // glass on, reflection without ray tracing
            out.reflectivity = out.specular;
            out.transmission = Color(1.0f - out.opacity);
            break;
        case 6:  // refraction on (through Tf, with Ni)
        case 7:  // + Fresnel
            out.reflectivity = out.specular;
            out.transmission = transmission_filter;
            break;
        default:  // 2: highlight on; 10: shadows on invisible surfaces; others: as given
            break;
    }
}

}  // namespace illum::io::rules
