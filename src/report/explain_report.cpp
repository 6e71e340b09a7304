#include "report/explain_report.h"

#include "image/encode.h"
#include "report/json.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <vector>

namespace illum::report {

namespace {

using scene::IlluminationModel;
using scene::ShadingMode;

// ---- Number formatting -------------------------------------------------------------------------

/// An input value, as short as it reads: 0.1, 30, 0.8660.
std::string num(float x) { return fmt::format("{:.4g}", x); }

/// A colour input: one number when the three channels agree (grey), else (r, g, b).
std::string col(const Color& c) {
    if (c.x == c.y && c.y == c.z) return num(c.x);
    return fmt::format("({}, {}, {})", num(c.x), num(c.y), num(c.z));
}

/// A computed vector or colour: fixed width, so results line up in columns.
std::string vec(const Vec3& v) {
    Vec3 u = v + Vec3(0.0f);  // -0 + 0 = +0: no "-0.0000" for a zero component
    return fmt::format("({: .4f}, {: .4f}, {: .4f})", u.x, u.y, u.z);
}

std::string vec(const Vec2& v) {
    Vec2 u = v + Vec2(0.0f);
    return fmt::format("({: .4f}, {: .4f})", u.x, u.y);
}

std::string fix(float x) { return fmt::format("{:.4f}", x); }

std::string pad(const std::string& s, size_t width) {
    // Count code points, not bytes: the report uses a few non-ASCII symbols (·, ⊙, ², ≤).
    size_t n = 0;
    for (unsigned char ch : s) n += (ch & 0xC0) != 0x80;
    return n >= width ? s : s + std::string(width - n, ' ');
}

/// Rows of cells whose columns are padded to the widest cell: keeps each block aligned.
class Table {
public:
    void row(std::vector<std::string> cells) { m_rows.push_back(std::move(cells)); }
    void write(std::string& out, const std::string& indent) const {
        std::vector<size_t> width;
        for (const auto& r : m_rows) {
            if (r.size() == 1) continue;  // a free line does not widen the columns
            width.resize(std::max(width.size(), r.size()), 0);
            for (size_t i = 0; i < r.size(); ++i) width[i] = std::max(width[i], pad_width(r[i]));
        }
        for (const auto& r : m_rows) {
            std::string line = indent;
            for (size_t i = 0; i < r.size(); ++i) {
                line += i + 1 < r.size() ? pad(r[i], width[i]) + "  " : r[i];
            }
            line.erase(line.find_last_not_of(' ') + 1);  // an empty last cell leaves no blanks
            out += line + "\n";
        }
    }

private:
    static size_t pad_width(const std::string& s) {
        size_t n = 0;
        for (unsigned char ch : s) n += (ch & 0xC0) != 0x80;
        return n;
    }
    std::vector<std::vector<std::string>> m_rows;
};

// ---- Describing the scene's parts --------------------------------------------------------------

std::string light_label(const scene::Light& l, size_t i) {
    std::string s = fmt::format("light {}", i);
    if (!l.name.empty()) s += fmt::format(" \"{}\"", l.name);
    return s;
}

std::string describe_light(const scene::Light& l) {
    Vec3 xyz(l.position);
    std::string s =
        l.is_directional()
            ? fmt::format("directional light from ({}, {}, {})", num(xyz.x), num(xyz.y), num(xyz.z))
            : fmt::format("point light at ({}, {}, {})", num(xyz.x / l.position.w),
                          num(xyz.y / l.position.w), num(xyz.z / l.position.w));
    if (l.is_spot()) {
        s += fmt::format(", spot towards ({}, {}, {}), cutoff {}°, exponent {}",
                         num(l.spot_direction.x), num(l.spot_direction.y), num(l.spot_direction.z),
                         num(l.spot_cutoff), num(l.spot_exponent));
    }
    return s + fmt::format("; La = {}, Ld = {}, Ls = {}", col(l.ambient), col(l.diffuse),
                           col(l.specular));
}

std::string describe_material(const scene::Material& m) {
    if (m.pbr) {
        return fmt::format(
            "\"{}\": pbr (glTF metallic-roughness): base = {}, metallic = {}, roughness = {}, "
            "ka = {}, emission = {}",
            m.name, col(m.pbr->base_color), num(m.pbr->metallic), num(m.pbr->roughness),
            col(m.ambient), col(m.emission));
    }
    return fmt::format("\"{}\": ka = {}, kd = {}, ks = {}, emission = {}, s = {}", m.name,
                       col(m.ambient), col(m.diffuse), col(m.specular), col(m.emission),
                       num(m.shininess));
}

/// A pbr material's equation (shading/pbr.h), each line starting with `indent`.
std::string pbr_equation(IlluminationModel model, const std::string& indent) {
    return indent + "I = e + ga·ka + Σ att·spot·(La⊙ka + π·Ld⊙(base·a + b)·max(0, n·l))\n" +
           indent + "    glTF metallic-roughness: f = base·a + b (GGX D, Smith V, Schlick S), " +
           "h = (l + v)/|l + v|" +
           (model == IlluminationModel::OpenGL ? "; each channel clamped to [0, 1]" : "") +
           "; e emission, ga global ambient, ⊙ per channel\n";
}

/// The model's equation, two lines, each starting with `indent`.
std::string equation(IlluminationModel model, const std::string& indent) {
    const std::string common = indent + "I = e + ga·ka + Σ att·spot·(La⊙ka + Ld⊙kd·max(0, n·l)";
    const std::string legend = "e emission, ga global ambient, ⊙ per channel";
    const std::string rest = "\n" + indent + "    ";
    switch (model) {
        case IlluminationModel::Phong:
            return common + " + f·Ls⊙ks·max(0, r·v)^s)" + rest + "r = 2(n·l)n − l, " +
                   "f = 1 if n·l > 0 else 0; " + legend + "\n";
        case IlluminationModel::BlinnPhong:
            return common + " + f·Ls⊙ks·max(0, n·h)^s)" + rest + "h = (l + v)/|l + v|, " +
                   "f = 1 if n·l > 0 else 0; " + legend + "\n";
        case IlluminationModel::OpenGL:
            return common + " + f·Ls⊙ks·max(0, n·h)^s)" + rest +
                   "OpenGL 2.1 §2.14.1: h = (l + v)/|l + v|, f = 1 if n·l > 0 else 0, " +
                   "each channel clamped to [0, 1]; " + legend + "\n";
        case IlluminationModel::Lambert:
            return common + ")" + rest + "lambert: no specular term; " + legend + "\n";
    }
    return common + "\n";
}

// ---- The text report ---------------------------------------------------------------------------

/// One light's part of the equation, every factor filled in. Columns: the symbol, its
/// definition, the value, and after "←" the definition with the numbers put in.
void write_light(std::string& out, const scene::Light& light, size_t index,
                 const shading::LightTerm& t, const scene::Material& m, IlluminationModel model,
                 const std::string& indent) {
    out += fmt::format("{}{}: {}\n", indent, light_label(light, index), describe_light(light));
    const bool pbr = m.pbr.has_value();  // glTF's BRDF, whatever the model
    const bool lambert = !pbr && model == IlluminationModel::Lambert;
    const bool phong = !pbr && model == IlluminationModel::Phong;
    const std::string lobe = phong ? "r·v" : "n·h";
    const std::string from = "← ";
    Table tab;
    if (light.is_directional()) {
        tab.row({"l", "= normalize(position.xyz)", "= " + vec(t.l)});
    } else {
        tab.row({"l", "= normalize(light − p)", "= " + vec(t.l),
                 fmt::format("d = |light − p| = {}", num(t.distance))});
    }
    if (phong) {
        tab.row({"r", "= 2(n·l)n − l", "= " + vec(t.r_or_h)});
    } else if (!lambert) {
        tab.row({"h", "= (l + v)/|l + v|", "= " + vec(t.r_or_h)});
    }
    tab.row({"n·l", "", "= " + fix(t.n_dot_l),
             lambert ? ""
             : pbr   ? (t.highlight ? "" : "n·l ≤ 0: the light adds no diffuse or specular")
             : t.highlight ? "f = 1 (n·l > 0)"
                           : "f = 0 (n·l ≤ 0: no highlight)"});
    if (!lambert) tab.row({lobe, "", "= " + fix(t.spec_cos)});
    if (light.is_directional()) {
        tab.row({"att", "", "= " + fix(t.attenuation), "directional light: no attenuation"});
    } else {
        Vec3 k = light.attenuation;
        float d = t.distance;
        tab.row({"att", "= 1/(kc + kl·d + kq·d²)", "= " + fix(t.attenuation),
                 fmt::format("{}1/({} + {}·{} + {}·{})", from, num(k.x), num(k.y), num(d), num(k.z),
                             num(d * d))});
    }
    if (!light.is_spot()) {
        tab.row({"spot", "", "= " + fix(t.spot), "not a spot light (cutoff 180°)"});
    } else {
        float c = std::max(0.0f, -glm::dot(t.l, glm::normalize(light.spot_direction)));
        float off_axis = degrees(std::acos(std::min(c, 1.0f)));
        if (t.spot == 0.0f) {
            tab.row({"spot", "", "= " + fix(t.spot),
                     fmt::format("{}° off the axis: outside the {}° cutoff", num(off_axis),
                                 num(light.spot_cutoff))});
        } else if (light.has_smooth_spot()) {
            tab.row({"spot", "= clamp((c − cos outer)/(cos inner − cos outer))²",
                     "= " + fix(t.spot),
                     fmt::format("{}c = {}; glTF's falloff: {}° inner, {}° outer (cutoff)", from,
                                 num(c), num(light.spot_inner_cutoff), num(light.spot_cutoff))});
        } else {
            tab.row({"spot", "= max(0, −l·axis)^e", "= " + fix(t.spot),
                     fmt::format("{}{}^{}; {}° off the axis: inside the {}° cutoff", from, num(c),
                                 num(light.spot_exponent), num(off_axis), num(light.spot_cutoff))});
        }
    }
    const std::string scale = fmt::format("{}·{}", num(t.attenuation), num(t.spot));
    tab.row({"ambient", "= att·spot · La⊙ka", "= " + vec(t.ambient),
             fmt::format("{}{} · {} ⊙ {}", from, scale, col(light.ambient), col(m.ambient))});
    if (pbr) {
        if (t.highlight) {
            const scene::PbrMaterial& p = *m.pbr;
            const float alpha = shading::pbr_alpha(p.roughness);
            tab.row({"D", "= α²/(π((n·h)²(α²−1) + 1)²)", "= " + fix(t.pbr.d),
                     fmt::format("GGX, α = roughness² = {}", num(alpha))});
            tab.row({"V", "= ½/(n·l√((n·v)²(1−α²)+α²) + n·v√((n·l)²(1−α²)+α²))",
                     "= " + fix(t.pbr.v), "Smith, height-correlated"});
            tab.row({"S", "= (1 − |v·h|)⁵", "= " + fix(t.pbr.s), "Schlick"});
            tab.row({"a", "= (1−m)(1 − F)/π + m(1 − S)·D·V", "= " + fix(t.pbr.a),
                     fmt::format("F = 0.04 + 0.96·S, m = metallic = {}", num(p.metallic))});
            tab.row({"b", "= ((1−m)·F + m·S)·D·V", "= " + fix(t.pbr.b)});
        }
        // The base colour's part (what a texture modulates: the dielectric's diffuse and the
        // metal's reflection) and the untinted rest (Fresnel), the terms' two colours.
        tab.row({"tinted", "= att·spot · π·Ld⊙base · a · max(0, n·l)", "= " + vec(t.diffuse),
                 fmt::format("base = {}", col(m.pbr->base_color))});
        tab.row({"untinted", "= att·spot · π·Ld · b · max(0, n·l)", "= " + vec(t.specular)});
        tab.row({"sum", "", "= " + vec(t.sum())});
        tab.write(out, indent + "  ");
        return;
    }
    tab.row({"diffuse", "= att·spot · Ld⊙kd · max(0, n·l)", "= " + vec(t.diffuse),
             fmt::format("{}{} · {} ⊙ {} · {}", from, scale, col(light.diffuse), col(m.diffuse),
                         num(std::max(0.0f, t.n_dot_l)))});
    if (!lambert) {
        std::string formula = "= att·spot · f · Ls⊙ks · max(0, " + lobe + ")^s";
        if (t.highlight) {
            tab.row({"specular", formula, "= " + vec(t.specular),
                     fmt::format("{}{} · 1 · {} ⊙ {} · {}^{}", from, scale, col(light.specular),
                                 col(m.specular), num(t.spec_cos), num(m.shininess))});
        } else {
            tab.row({"specular", formula, "= " + vec(t.specular), "f = 0: no highlight"});
        }
    }
    tab.row({"sum", "", "= " + vec(t.sum())});
    tab.write(out, indent + "  ");
}

/// One evaluation of the model: its point, normal and view vector, then every term.
void write_evaluation(std::string& out, const raster::Evaluation& e, const scene::Scene& scene,
                      const raster::ExplainResult& r, const std::string& indent) {
    Table where;
    where.row({"p", "= " + vec(e.point.position), "position (world)"});
    where.row({"n", "= " + vec(e.point.normal),
               r.back_facing && r.two_sided ? "normal (negated: two-sided, back face)"
                                            : "normal (unit)"});
    where.row({"v", "= " + vec(e.view),
               r.local_viewer ? "towards the eye (local viewer)"
                              : "towards the eye (infinite viewer: the camera's backward axis)"});
    where.write(out, indent);
    out += "\n";
    const shading::Breakdown& b = e.breakdown;
    Table base;
    base.row({"emission", "= e", "= " + vec(b.emission)});
    base.row({"global ambient", "= ga·ka", "= " + vec(b.global_ambient),
              fmt::format("← {} ⊙ {}", col(scene.render.global_ambient), col(r.material.ambient))});
    base.write(out, indent);
    for (size_t i = 0; i < b.lights.size(); ++i) {
        out += "\n";
        write_light(out, scene.lights[i], i, b.lights[i], r.material, r.model, indent);
    }
    out += "\n";
    Table total;
    if (r.model == IlluminationModel::OpenGL) {
        total.row({"sum of the terms", "= " + vec(b.unclamped)});
        total.row({"I, clamped", "= " + vec(b.total)});
    } else {
        total.row({"I", "= " + vec(b.total)});
    }
    total.write(out, indent);
}

std::string shading_heading(const raster::ExplainResult& r) {
    switch (r.shading) {
        case ShadingMode::Phong:
            return "phong shading: position and normal interpolated, the normal renormalised,\n"
                   "  the model evaluated at this pixel";
        case ShadingMode::Gouraud:
            return "gouraud shading: the model evaluated at the triangle's three vertices,\n"
                   "  their colours interpolated with the pixel's weights";
        case ShadingMode::Flat:
            return r.flat_rule == scene::FlatRule::Face
                       ? "flat shading (face rule): one evaluation for the whole triangle,\n"
                         "  at its centroid with the face normal"
                       : "flat shading (provoking rule, as GL_FLAT): one evaluation for the\n"
                         "  whole triangle, at its last vertex with that vertex's normal";
    }
    return "";
}

std::string stored_values(const Color& c, Encoding encoding) {
    auto encode = [encoding](float x) {
        float clamped = std::clamp(x, 0.0f, 1.0f);
        return image::unorm8_from_float(
            encoding == Encoding::Srgb ? image::srgb_from_linear(clamped) : clamped);
    };
    return fmt::format("({}, {}, {}) of 255 in a PNG ({} encoding)", encode(c.x), encode(c.y),
                       encode(c.z), scene::to_string(encoding));
}

// ---- JSON --------------------------------------------------------------------------------------

std::string jlights(const std::vector<shading::LightTerm>& terms, const scene::Scene& scene,
                    IlluminationModel model, bool pbr, const std::string& indent) {
    if (terms.empty()) return "[]";
    std::string out = "[";
    for (size_t i = 0; i < terms.size(); ++i) {
        const shading::LightTerm& t = terms[i];
        const scene::Light& light = scene.lights[i];
        std::vector<std::pair<std::string, std::string>> f = {
            {"index", fmt::format("{}", i)},
            {"name", json_string(light.name)},
            {"kind", json_string(scene::to_string(light.kind()))},
            {"l", json_vec(t.l)},
        };
        if (pbr) {  // glTF's BRDF (shading/pbr.h): diffuse is the tinted part, specular the rest
            f.insert(f.end(), {{"h", json_vec(t.r_or_h)},
                               {"n_dot_h", json_number(t.spec_cos)},
                               {"pbr_d", json_number(t.pbr.d)},
                               {"pbr_v", json_number(t.pbr.v)},
                               {"pbr_schlick", json_number(t.pbr.s)},
                               {"pbr_a", json_number(t.pbr.a)},
                               {"pbr_b", json_number(t.pbr.b)}});
        } else if (model == IlluminationModel::Phong) {
            f.push_back({"r", json_vec(t.r_or_h)});
            f.push_back({"r_dot_v", json_number(t.spec_cos)});
        } else if (model != IlluminationModel::Lambert) {
            f.push_back({"h", json_vec(t.r_or_h)});
            f.push_back({"n_dot_h", json_number(t.spec_cos)});
        }
        f.insert(f.end(), {{"n_dot_l", json_number(t.n_dot_l)},
                           {"distance", json_number(t.distance)},
                           {"attenuation", json_number(t.attenuation)},
                           {"spot", json_number(t.spot)},
                           {"highlight", json_bool(t.highlight)},
                           {"ambient", json_vec(t.ambient)},
                           {"diffuse", json_vec(t.diffuse)},
                           {"specular", json_vec(t.specular)},
                           {"sum", json_vec(t.sum())}});
        out += (i > 0 ? ",\n" : "\n") + indent + "  " + json_object(f);
    }
    return out + "\n" + indent + "]";
}

/// render.shadows: each light's visibility at the pixel; [] without shadows.
std::string jvisibility(const std::vector<float>& visibility) {
    std::string out = "[";
    for (size_t i = 0; i < visibility.size(); ++i) {
        out += (i > 0 ? ", " : "") + json_number(visibility[i]);
    }
    return out + "]";
}

}  // namespace

std::string explain_text(const raster::ExplainResult& r, const scene::Scene& scene,
                         const ReportContext& ctx) {
    std::string out = fmt::format("illum explain: pixel ({}, {}) of {} ({}x{})\n", r.x, r.y,
                                  ctx.scene_file, scene.image.width, scene.image.height);
    if (!r.hit) {
        out += fmt::format(
            "\n  background: no triangle covers this pixel's centre.\n"
            "  colour = {}  ->  {}\n",
            vec(r.color), stored_values(r.color, scene.image.encoding));
        return out;
    }
    out += fmt::format("  {} shading · {} model · {} viewer · {}-sided lighting\n\n",
                       scene::to_string(r.shading), scene::to_string(r.model),
                       r.local_viewer ? "local" : "infinite", r.two_sided ? "two" : "one");

    const scene::Object& object = scene.objects[r.object];
    Table hit;
    std::string name = r.object_name.empty() ? "" : fmt::format(" \"{}\"", r.object_name);
    hit.row(
        {"object", fmt::format("{}{} ({}), triangle {}: vertices {}, {}, {}; {} face", r.object,
                               name, scene::to_string(object.shape), r.triangle, r.vertices[0],
                               r.vertices[1], r.vertices[2], r.back_facing ? "back" : "front")});
    hit.row({"weights", fmt::format("{}  perspective-correct barycentrics; depth {:.6f}",
                                    vec(r.barycentric), r.depth)});
    hit.row({"material", describe_material(r.material) +
                             (r.back_material ? " (its back: two-sided, back face)" : "")});
    hit.write(out, "  ");
    out += "\n" + (r.material.pbr ? pbr_equation(r.model, "  ") : equation(r.model, "  ")) + "\n";
    out += "  " + shading_heading(r) + "\n";

    switch (r.shading) {
        case ShadingMode::Phong:
            out += "\n";
            write_evaluation(out, r.evaluations[0], scene, r, "    ");
            break;
        case ShadingMode::Flat: {
            Table px;
            px.row({"(the pixel itself is at p = " + vec(r.pixel.point.position) + ")"});
            px.write(out, "  ");
            out += "\n";
            write_evaluation(out, r.evaluations[0], scene, r, "    ");
            break;
        }
        case ShadingMode::Gouraud: {
            const char* names[3] = {"I0", "I1", "I2"};
            for (size_t k = 0; k < 3; ++k) {
                out +=
                    fmt::format("\n  vertex {} (mesh index {}), weight {}: {}\n", k, r.vertices[k],
                                fix(r.barycentric[static_cast<int>(k)]), names[k]);
                write_evaluation(out, r.evaluations[k], scene, r, "    ");
            }
            out += "\n";
            Table blend;
            blend.row({"I",
                       fmt::format("= {}·I0 + {}·I1 + {}·I2", fix(r.barycentric.x),
                                   fix(r.barycentric.y), fix(r.barycentric.z)),
                       "= " + vec(r.terms.total)});
            blend.write(out, "  ");
            break;
        }
    }

    if (r.shadows) {
        out +=
            "\n  shadow maps (render.shadows): each light's diffuse and specular terms times the\n"
            "  fraction of it that reaches p, looked up per pixel\n";
        Table sh;
        for (size_t i = 0; i < r.visibility.size(); ++i) {
            const float f = r.visibility[i];
            sh.row({light_label(scene.lights[i], i), "visibility = " + fix(f),
                    f == 1.0f   ? "lit"
                    : f == 0.0f ? "in shadow"
                                : "at a filtered shadow edge"});
        }
        sh.write(out, "    ");
        Table sum;
        sum.row({"I", "= " + vec(r.terms.total),
                 r.model == IlluminationModel::OpenGL ? "the shadowed terms' sum, clamped"
                                                      : "the shadowed terms' sum"});
        sum.write(out, "  ");
    }

    if (r.textured) {
        out += "\n";
        Table tex;
        tex.row({"texture",
                 fmt::format("\"{}\" at uv {}; lod {} (d uv / dx {}, d uv / dy {})", r.texture_name,
                             vec(r.uv), fix(r.lod), vec(r.duv_dx), vec(r.duv_dy))});
        tex.row({"texel", "= " + vec(r.texel)});
        if (r.material.pbr) {
            tex.row({"modulated", "primary (ambient + tinted) = " + vec(r.split.primary)});
            tex.row({"added", "secondary (emission + untinted) = " + vec(r.split.secondary)});
        } else {
            tex.row(
                {"modulated", "primary (emission + ambient + diffuse) = " + vec(r.split.primary)});
            tex.row({"added", "secondary (specular) = " + vec(r.split.secondary)});
        }
        tex.row({"I", "= primary ⊙ texel + secondary (GL_MODULATE, separate specular)"});
        tex.write(out, "  ");
    }
    out += fmt::format("\n  final colour = {}  ->  {}\n", vec(r.color),
                       stored_values(r.color, scene.image.encoding));
    if (ctx.aa > 1) {
        out += fmt::format(
            "  (with --aa {} the rendered pixel averages {}x{} samples; this is "
            "the sample at its centre)\n",
            ctx.aa, ctx.aa, ctx.aa);
    }
    return out;
}

std::string explain_json(const raster::ExplainResult& r, const scene::Scene& scene) {
    using Fields = std::vector<std::pair<std::string, std::string>>;
    Fields top = {{"pixel", fmt::format("[{}, {}]", r.x, r.y)}, {"hit", json_bool(r.hit)}};
    if (!r.hit) {
        top.insert(top.end(), {{"background", json_vec(scene.image.background)},
                               {"total", json_vec(r.color)},
                               {"color", json_vec(r.color)}});
        return json_object(top, "", true) + "\n";
    }
    const scene::Object& object = scene.objects[r.object];
    const scene::Material& m = r.material;
    // Where the model ran: the flat point, the pixel (phong); gouraud ran at the vertices, so
    // the pixel's interpolated point is given.
    const raster::Evaluation& at =
        r.shading == ShadingMode::Gouraud ? r.pixel : r.evaluations.front();

    std::string evaluations = "[";
    for (size_t k = 0; k < r.evaluations.size(); ++k) {
        const raster::Evaluation& e = r.evaluations[k];
        float weight =
            r.shading == ShadingMode::Gouraud ? r.barycentric[static_cast<int>(k)] : 1.0f;
        Fields f = {
            {"weight", json_number(weight)},
            {"position", json_vec(e.point.position)},
            {"normal", json_vec(e.point.normal)},
            {"view", json_vec(e.view)},
            {"lights", jlights(e.breakdown.lights, scene, r.model, m.pbr.has_value(), "      ")},
            {"emission", json_vec(e.breakdown.emission)},
            {"global_ambient", json_vec(e.breakdown.global_ambient)},
            {"unclamped", json_vec(e.breakdown.unclamped)},
            {"total", json_vec(e.breakdown.total)}};
        evaluations += (k > 0 ? ", " : "") + json_object(f, "    ", true);
    }
    evaluations += "]";

    top.insert(
        top.end(),
        {{"object", json_object({{"index", fmt::format("{}", r.object)},
                                 {"name", json_string(r.object_name)},
                                 {"shape", json_string(scene::to_string(object.shape))}})},
         {"triangle", fmt::format("{}", r.triangle)},
         {"vertices", fmt::format("[{}, {}, {}]", r.vertices[0], r.vertices[1], r.vertices[2])},
         {"barycentric", json_vec(r.barycentric)},
         {"back_facing", json_bool(r.back_facing)},
         {"depth", json_number(r.depth)},
         {"shading", json_string(scene::to_string(r.shading))},
         {"model", json_string(scene::to_string(r.model))},
         {"flat_rule", json_string(scene::to_string(r.flat_rule))},
         {"local_viewer", json_bool(r.local_viewer)},
         {"two_sided", json_bool(r.two_sided)},
         {"shadows", json_bool(r.shadows)},
         {"visibility", jvisibility(r.visibility)},
         {"material",
          json_object({{"index", fmt::format("{}", r.material_index)},
                       {"name", json_string(m.name)},
                       {"side", json_string(r.back_material ? "back" : "front")},
                       {"ambient", json_vec(m.ambient)},
                       {"diffuse", json_vec(m.diffuse)},
                       {"specular", json_vec(m.specular)},
                       {"emission", json_vec(m.emission)},
                       {"shininess", json_number(m.shininess)},
                       {"pbr", m.pbr ? json_object({{"base_color", json_vec(m.pbr->base_color)},
                                                    {"metallic", json_number(m.pbr->metallic)},
                                                    {"roughness", json_number(m.pbr->roughness)}})
                                     : "null"}})},
         {"position", json_vec(at.point.position)},
         {"normal", json_vec(at.point.normal)},
         {"view", json_vec(at.view)},
         {"lights", jlights(r.terms.lights, scene, r.model, m.pbr.has_value(), "  ")},
         {"emission", json_vec(r.terms.emission)},
         {"global_ambient", json_vec(r.terms.global_ambient)},
         {"unclamped", json_vec(r.terms.unclamped)},
         {"total", json_vec(r.terms.total)},
         {"color", json_vec(r.color)},
         {"evaluations", evaluations}});
    if (r.textured) {
        top.push_back(
            {"texture",
             json_object({{"name", json_string(r.texture_name)},
                          {"uv", fmt::format("[{}, {}]", json_number(r.uv.x), json_number(r.uv.y))},
                          {"duv_dx", fmt::format("[{}, {}]", json_number(r.duv_dx.x),
                                                 json_number(r.duv_dx.y))},
                          {"duv_dy", fmt::format("[{}, {}]", json_number(r.duv_dy.x),
                                                 json_number(r.duv_dy.y))},
                          {"lod", json_number(r.lod)},
                          {"texel", json_vec(r.texel)},
                          {"primary", json_vec(r.split.primary)},
                          {"secondary", json_vec(r.split.secondary)}},
                         "  ", true)});
    }
    return json_object(top, "", true) + "\n";
}

}  // namespace illum::report
