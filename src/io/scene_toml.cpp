// Scene files in TOML. Every key is documented in docs/scene-format.md; keep the two in step.
//
// The parser reads each section into the plain scene types, checking every value where it is
// read, through the typed reader of io/toml_reader.h: the keys a section's parser asks for are
// the keys its table allows. Errors do not stop the parse: each becomes a Diagnostic with the
// offending value's file:line:column and source line, and all of them are thrown together at
// the end as one InputError (pbrt's deferred errors), so a user fixes a file in one round.
#include "io/scene_toml.h"

#include "core/text.h"
#include "io/import_rules.h"
#include "io/material_textures.h"
#include "io/mesh_import.h"
#include "io/nesting_guard.h"
#include "io/texture_io.h"
#include "io/toml_reader.h"
#include "scene/limits.h"
#include "scene/primitives.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <utility>
#include <variant>

namespace illum::io {

namespace {

namespace fs = std::filesystem;
using scene::Scene;

// Every limit is in scene/limits.h, shared with the command line and the viewer.
using scene::max_image_pixels;
using scene::max_image_side;
using scene::max_sphere_divisions;
using scene::max_subdivide;
using scene::max_subdivided_triangles;

/// `normals`: "file" keeps the shape's or file's own normals (no weighting); the others are
/// NormalWeighting's names.
constexpr auto normals_names = [] {
    std::array<EnumName<std::optional<scene::NormalWeighting>>,
               std::size(scene::normal_weighting_names) + 1>
        out{};
    out[0] = {"file", std::nullopt};
    for (size_t i = 0; i < std::size(scene::normal_weighting_names); ++i) {
        out[i + 1] = {scene::normal_weighting_names[i].name,
                      scene::normal_weighting_names[i].value};
    }
    return out;
}();

/// `mag_filter`: only the filters that read level 0 (OpenGL's magnification).
constexpr auto mag_filter_names = [] {
    std::array<EnumName<scene::TextureFilter>, 2> out{};
    size_t n = 0;
    for (const auto& entry : scene::texture_filter_names) {
        if (!scene::uses_mipmaps(entry.value)) out[n++] = entry;
    }
    return out;
}();

// ---- overrides (KeyOverride) ----------------------------------------------------------------

/// One step of an override path: `name` or `name[index]`.
struct PathSegment {
    std::string name;
    std::optional<size_t> index;
};

/// "a.b[2].c" -> segments, or the reason it is not a path.
std::variant<std::vector<PathSegment>, std::string> split_override_path(std::string_view key) {
    std::vector<PathSegment> out;
    size_t i = 0;
    auto name_char = [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    };
    while (true) {
        PathSegment seg;
        while (i < key.size() && name_char(key[i])) seg.name += key[i++];
        if (seg.name.empty()) {
            return fmt::format("\"{}\": expected a key name at position {}", key, i + 1);
        }
        if (i < key.size() && key[i] == '[') {
            size_t close = key.find(']', i);
            std::string_view digits = close == std::string_view::npos
                                          ? std::string_view()
                                          : key.substr(i + 1, close - i - 1);
            bool ok = !digits.empty() && digits.size() < 10 &&
                      std::all_of(digits.begin(), digits.end(),
                                  [](char c) { return c >= '0' && c <= '9'; });
            if (!ok)
                return fmt::format("\"{}\": expected [N] with N = 0, 1, ... after \"{}\"", key,
                                   seg.name);
            seg.index = std::stoul(std::string(digits));
            i = close + 1;
        }
        out.push_back(std::move(seg));
        if (i == key.size()) break;
        if (key[i] != '.') {
            return fmt::format("\"{}\": unexpected '{}' at position {}", key, key[i], i + 1);
        }
        ++i;
    }
    if (out.back().index) {
        return fmt::format("\"{}\": the last part must be a key, not an index", key);
    }
    return out;
}

/// The keys of one kind of table ("camera", "material.texture", ...), in the order its parser
/// asks for them (scene_vocabulary, below).
std::vector<std::string_view> keys_of(std::string_view kind);

/// The tables a bare key may address, tried in this order; material keys go to every material.
constexpr std::string_view bare_key_tables[] = {"render", "material", "image", "camera"};

std::optional<std::string_view> bare_key_section(std::string_view key) {
    for (std::string_view table : bare_key_tables) {
        std::vector<std::string_view> keys = keys_of(table);
        if (std::find(keys.begin(), keys.end(), key) != keys.end()) return table;
    }
    return std::nullopt;
}

/// A value's text as a TOML basic string.
std::string toml_quoted(std::string_view text) {
    std::string out = "\"";
    for (char c : text) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out + '"';
}

class SceneParser : public TomlReader {
public:
    SceneParser(std::string_view text, std::string source_name, fs::path base_dir,
                std::vector<KeyOverride> overrides = {}, SceneLoadOptions options = {})
        : TomlReader(text, std::move(source_name)),
          m_text(text),
          m_base_dir(std::move(base_dir)),
          m_overrides(std::move(overrides)),
          m_options(std::move(options)) {}

    Scene parse(std::vector<Diagnostic>* warnings) {
        Scene scene;
        scene.source_file = file();
        parse_into(scene);
        finish(warnings);
        return scene;
    }

private:
    std::string_view m_text;
    fs::path m_base_dir;
    /// Imports by resolved path, so that a mesh used by several objects is read once.
    std::map<fs::path, ImportedMesh> m_imports;
    /// Index of the material added for a mesh file's own material, by resolved path and the
    /// material's index in the file (-1: the merged mesh's material).
    std::map<std::pair<fs::path, int>, uint32_t> m_import_materials;
    /// How the objects still to come use each mesh file. The last one takes the imported mesh
    /// instead of a copy (a 10-million-triangle scan is not held twice); the file is imported
    /// merged, in parts, or both, as its objects ask.
    struct MeshUses {
        int left = 0;
        bool merged = false;  ///< an object without `part`
        bool parts = false;   ///< an object with `part`
        /// An object that keeps the file's normals (no `normals` key, or "file"); when none
        /// does, the file's smoothing need not split its vertices.
        bool file_normals = false;
    };
    std::map<fs::path, MeshUses> m_mesh_uses;
    scene::Camera m_camera;  ///< the scene's, once read: an infinite plane's square reaches past it
    /// Where each material's texture was named, for messages: the scene file's `texture` key,
    /// or (textures a model file names) the object's `file` key.
    struct TextureOrigin {
        toml::source_region where;
        std::string path;  ///< "material.wood.texture" or "object[2].file"
        bool from_model = false;
    };
    std::map<size_t, TextureOrigin> m_texture_origins;  ///< by material index
    Scene* m_scene = nullptr;
    std::vector<KeyOverride> m_overrides;
    SceneLoadOptions m_options;

    // ---- sections -------------------------------------------------------------------------

    void parse_into(Scene& scene) {
        // toml++'s tree is the first big allocation: refuse a file whose tree alone is over.
        scene::MemoryEstimate text;
        text.add("the parsed scene file (toml++)", m_text.size() * scene::toml_bytes_per_byte);
        scene::check_memory(text, m_options.memory, "parsing " + file());
        toml::table root;
        // toml++ builds and frees its tree recursively: a header nested 50,000 deep would
        // overflow the stack. Refused first (an InputError at the too-deep key).
        check_toml_nesting(m_text, file());
        try {
            root = toml::parse(m_text, file());
        } catch (const toml::parse_error& e) {
            // toml++ quotes whole keys in some messages: cut them to a line.
            error(e.source(),
                  fmt::format("syntax error: {}", cut(e.description(), 2 * max_quoted_chars)));
            return;
        }
        for (size_t i = 0; i < m_overrides.size(); ++i) apply_override(root, m_overrides[i], i);
        // Every section is looked up first, so that the file's unknown top-level keys are
        // known (and reported) before anything is built.
        Table top(*this, root, "", "");
        const toml::table* camera = section(top, "camera");
        const toml::table* image = section(top, "image");
        const toml::table* render = section(top, "render");
        std::vector<const toml::table*> lights = array_of_tables(top, "light");
        const toml::table* materials = section(top, "material");
        std::vector<const toml::table*> objects = array_of_tables(top, "object");
        top.finish();
        if (camera) parse_camera(*camera, scene.camera);
        m_camera = scene.camera;
        if (image) parse_image(*image, scene.image);
        if (render) parse_render(*render, scene.render);
        if (!within_count(root, "light", lights.size(), scene::max_lights)) return;
        for (const toml::table* t : lights) {
            scene.lights.push_back(parse_light(*t, scene.lights.size()));
        }
        if (materials && !within_count(root, "material", materials->size(), scene::max_materials))
            return;
        parse_materials(materials, scene.materials);
        m_scene = &scene;
        if (!within_count(root, "object", objects.size(), scene::max_objects)) return;
        if (!check_memory_before_loading(objects, scene)) return;
        for (const toml::table* t : objects) {
            const toml::node* file = t->get("file");
            const toml::node* shape = t->get("shape");
            if (file && file->is_string() && shape && shape->value<std::string>() == "mesh") {
                MeshUses& uses = m_mesh_uses[resolve_path(file->value<std::string>().value_or(""))];
                ++uses.left;
                (t->get("part") ? uses.parts : uses.merged) = true;
                const toml::node* normals = t->get("normals");
                if (!normals || normals->value<std::string>() == "file") uses.file_normals = true;
            }
        }
        for (const toml::table* t : objects) {
            scene.objects.push_back(parse_object(*t, scene.objects.size(), scene.materials));
        }
        load_textures(scene);
        m_scene = nullptr;
    }

    /// False, with an error, when the file has more than `most` of `key` (objects, lights, ...).
    bool within_count(const toml::table& root, std::string_view key, size_t count, int64_t most) {
        if (count <= static_cast<size_t>(most)) return true;
        error(root.get(key)->source(),
              fmt::format("{}: {} entries; at most {} are allowed", key, count, most));
        return false;
    }

    // ---- the memory estimate --------------------------------------------------------------

    /// Throws scene::MemoryLimitError, before any mesh is built or texture decoded, when what the
    /// objects and textures will take (from their parameters and the files' sizes and headers)
    /// and what the render needs exceed the budget. Values that are out of range are clamped
    /// here; parse_object reports them. When errors were found already (an image too large,
    /// say), returns false instead: those are reported, and nothing is built.
    bool check_memory_before_loading(const std::vector<const toml::table*>& objects,
                                     const Scene& scene) {
        if (m_options.memory.limit == 0) return true;
        scene::MemoryEstimate estimate;
        estimate.add("the parsed scene file (toml++)", m_text.size() * scene::toml_bytes_per_byte);
        scene::MeshSize all, spheres;
        uint64_t largest_build = 0;  // the temporaries of building the largest mesh
        std::map<fs::path, bool> files;
        for (size_t i = 0; i < objects.size(); ++i) {
            const toml::table& t = *objects[i];
            std::string shape = t["shape"].value_or(std::string());
            int levels = std::clamp(t["subdivide"].value_or(0), 0, max_subdivide);
            std::string name = t["name"].value_or(std::string());
            std::string what = fmt::format("object[{}]{}", i,
                                           name.empty() ? "" : fmt::format(" \"{}\"", cut(name)));
            scene::MeshSize size;
            uint64_t bytes = 0;
            if (shape == "sphere") {
                int stacks = std::clamp(t["stacks"].value_or(16), 2, int{max_sphere_divisions});
                int slices = std::clamp(t["slices"].value_or(32), 3, int{max_sphere_divisions});
                size = scene::subdivided_size(scene::sphere_size(stacks, slices), levels);
                what += fmt::format(" (sphere, {} x {} stacks x slices", stacks, slices);
            } else if (shape == "cube" || shape == "plane") {
                size = scene::subdivided_size(
                    shape == "cube" ? scene::MeshSize{24, 12} : scene::MeshSize{4, 2}, levels);
                what += fmt::format(" ({}", shape);
            } else if (shape == "mesh" && t["file"].is_string()) {
                // The import's size is only known once it is read: estimate it from the file's
                // size, charged once per file (later objects share the import).
                fs::path file = resolve_path(t["file"].value_or(std::string()));
                std::error_code ec;
                uint64_t file_bytes = fs::is_regular_file(file, ec) ? fs::file_size(file, ec) : 0;
                if (ec || !files.emplace(file, true).second) file_bytes = 0;
                bytes = file_bytes * scene::mesh_file_bytes_per_byte << (2 * levels);
                size.triangles = file_bytes / scene::mesh_file_bytes_per_triangle << (2 * levels);
                size.vertices = size.triangles / 2;
                what += fmt::format(" (mesh file \"{}\", {}", cut(file.filename().string()),
                                    scene::format_bytes(file_bytes));
            } else {
                continue;  // an error parse_object reports
            }
            // Over the per-object limit: an error (apply_geometry_options), nothing is built.
            if (levels > 0 && size.triangles > static_cast<uint64_t>(max_subdivided_triangles)) {
                continue;
            }
            if (levels > 0) what += fmt::format(", {} subdivision levels", levels);
            what += fmt::format(", {} triangles)", size.triangles);
            // The per-byte constant of mesh files includes their import's peak; built shapes and
            // subdivision need their temporaries besides.
            if (bytes == 0 || levels > 0) {
                largest_build = std::max(largest_build,
                                         scene::mesh_bytes(size) * (scene::mesh_build_factor - 1));
            }
            if (bytes == 0) bytes = scene::mesh_bytes(size);
            all.vertices += size.vertices;
            all.triangles += size.triangles;
            if (shape == "sphere") {
                spheres.vertices += size.vertices;
                spheres.triangles += size.triangles;
            }
            estimate.add(std::move(what), bytes);
        }
        if (largest_build > 0)
            estimate.add("building the largest mesh (temporaries)", largest_build);
        std::map<std::string, bool> textures;
        for (const scene::Material& m : scene.materials) {
            const std::string& file = m.texture.file;
            if (file.empty() || m.texture.embedded || !textures.emplace(file, true).second) {
                continue;
            }
            if (auto size = texture_file_size(file)) {
                // Sizes over the texture limit are refused when it is read.
                int w = std::min(size->first, max_texture_size);
                int h = std::min(size->second, max_texture_size);
                estimate.add(fmt::format("texture \"{}\" ({} x {})",
                                         cut(fs::path(file).filename().string()), w, h),
                             uint64_t(w) * uint64_t(h) * scene::texture_bytes_per_texel);
            }
        }
        scene::add_render_items(estimate, m_options.render, all, spheres, objects.size(),
                                scene.image.width, scene.image.height, m_options.aa);
        if (estimate.total > m_options.memory.limit && has_errors()) return false;
        scene::check_memory(
            estimate, m_options.memory,
            fmt::format("{} {}",
                        m_options.render == scene::RenderKind::None ? "loading" : "rendering",
                        file()));
        return true;
    }

    /// A path from the scene file, absolute (so that messages name the file whatever the
    /// working directory is): relative ones are relative to the scene file's folder.
    fs::path resolve_path(const std::string& file) const {
        fs::path resolved = fs::path(file);
        if (resolved.is_relative()) resolved = m_base_dir / resolved;
        std::error_code ec;
        fs::path absolute = fs::absolute(resolved, ec);
        if (!ec) resolved = absolute;
        return resolved.lexically_normal();
    }

    // ---- textures -------------------------------------------------------------------------

    /// `texture = "file.png"` or `texture = { file = "file.png", wrap = "clamp", ... }`.
    /// Returns the node that named the file (for messages about it), or null.
    const toml::node* parse_texture(const toml::node& n, const std::string& path,
                                    scene::TextureMap& tex) {
        std::string name;
        const toml::node* file_node = &n;
        if (const auto* s = n.as_string()) {
            name = s->get();
        } else if (const toml::table* table = n.as_table()) {
            Table t(*this, *table, path, "material.texture");
            file_node = t.get("file");
            if (!file_node) error(table->source(), fmt::format("{}: missing key \"file\"", path));
            read_string(t, "file", name);
            scene::TextureWrap wrap = tex.sampler.wrap_s;
            if (read_enum(t, "wrap", wrap)) tex.sampler.wrap_s = tex.sampler.wrap_t = wrap;
            read_enum(t, "wrap_s", tex.sampler.wrap_s);
            read_enum(t, "wrap_t", tex.sampler.wrap_t);
            read_enum(t, "min_filter", tex.sampler.min_filter);
            read_enum<scene::TextureFilter>(t, "mag_filter", tex.sampler.mag_filter,
                                            mag_filter_names);
            read_enum(t, "color_space", tex.color_space);
            if (const toml::node* scale = t.get("scale")) {
                Vec2 v = tex.scale;
                if (read_numbers(*scale, t.path("scale"), 2, true, &v.x)) tex.scale = v;
            }
            if (const toml::node* offset = t.get("offset")) {
                Vec2 v = tex.offset;
                if (read_numbers(*offset, t.path("offset"), 2, false, &v.x)) tex.offset = v;
            }
            read_float(t, "rotation", tex.rotation, Range::any());
        } else {
            error(n.source(), fmt::format("{}: expected a file name or a table ({{ file = ... }}), "
                                          "got {}",
                                          path, type_name(n)));
            return nullptr;
        }
        if (!file_node || !file_node->is_string()) return nullptr;  // reported above
        if (name.empty()) {
            error(file_node->source(), fmt::format("{}: empty file name", path));
            return nullptr;
        }
        tex.file = resolve_path(name).string();
        try {
            rules::check_confined(tex.file, "texture", file(), m_options.confine);
        } catch (const IoError& e) {
            error(file_node->source(), fmt::format("{}: {}", path, e.what()));
            tex.file.clear();  // never read
            return nullptr;
        }
        return file_node;
    }

    /// Decodes every material's texture file into scene.textures, each (file, colour space)
    /// once. A texture the scene file names must load (an error otherwise); one a model file
    /// names may be missing, as downloaded models' textures often are (a warning, and the
    /// material is drawn untextured).
    void load_textures(Scene& scene) {
        load_material_textures(scene, [&](size_t material, const IoError& e) {
            const std::string& name = scene.materials[material].name;
            auto origin = m_texture_origins.find(material);
            if (origin == m_texture_origins.end()) {  // cannot happen: every texture has one
                warning(Diagnostic{Severity::Warning, scene.materials[material].loc, e.what(), {}});
            } else if (origin->second.from_model) {
                warning(origin->second.where,
                        fmt::format("{}: material \"{}\": {}; drawn without its texture",
                                    origin->second.path, cut(name), e.what()));
            } else {
                error(origin->second.where, fmt::format("{}: {}", origin->second.path, e.what()));
            }
        });
    }

    // ---- overrides ------------------------------------------------------------------------

    void override_error(const KeyOverride& o, std::string message) {
        Diagnostic d;
        d.loc.file = o.origin;
        d.message = std::move(message);
        d.source_line = fmt::format("{}={}", o.key, o.value);
        error(std::move(d));
    }

    /// Sets `o` in `root`: at its path, or for a bare key at every place it applies.
    void apply_override(toml::table& root, const KeyOverride& o, size_t index) {
        if (std::string problem = check_override_key(o.key); !problem.empty()) {
            override_error(o, problem);
            return;
        }
        std::vector<std::vector<PathSegment>> targets;
        if (auto section = bare_key_section(o.key)) {
            std::vector<std::string> names;
            if (*section == "material") {
                if (const toml::table* all = root["material"].as_table()) {
                    for (auto&& [name, value] : *all) {
                        if (value.is_table()) names.emplace_back(name.str());
                    }
                }
                if (names.empty()) names.emplace_back("default");
            }
            if (names.empty()) {
                targets.push_back({{std::string(*section), {}}, {o.key, {}}});
            }
            for (const std::string& name : names) {
                targets.push_back({{"material", {}}, {name, {}}, {o.key, {}}});
            }
        } else {
            targets.push_back(std::get<std::vector<PathSegment>>(split_override_path(o.key)));
        }
        for (size_t t = 0; t < targets.size(); ++t) {
            apply_override_at(root, o, targets[t], fmt::format("override#{}.{}", index, t));
        }
    }

    void apply_override_at(toml::table& root, const KeyOverride& o,
                           const std::vector<PathSegment>& path, const std::string& source_id) {
        std::string shown;  // the path as messages name it: "material.gold.shininess"
        toml::table* table = &root;
        for (size_t i = 0; i + 1 < path.size(); ++i) {
            const PathSegment& seg = path[i];
            std::string here = shown.empty() ? seg.name : shown + "." + seg.name;
            toml::node* n = table->get(seg.name);
            if (seg.index) {
                toml::array* a = n ? n->as_array() : nullptr;
                size_t count = a ? a->size() : 0;
                if (*seg.index >= count) {
                    override_error(o, fmt::format("{}: {}[{}] does not exist; the scene has {} "
                                                  "[[{}]] table{}",
                                                  o.key, here, *seg.index, count, here,
                                                  count == 1 ? "" : "s"));
                    return;
                }
                n = a->get(*seg.index);
                here += fmt::format("[{}]", *seg.index);
            } else if (!n) {
                // Optional sections may be created (a material's back too); a named material
                // or a light may not, as a typo would then silently vary nothing.
                bool creatable = i == 0 ? seg.name == "camera" || seg.name == "image" ||
                                              seg.name == "render" || seg.name == "material"
                                 : i == 1
                                     ? path[0].name == "material" && seg.name == "default"
                                     : i == 2 && path[0].name == "material" && seg.name == "back";
                if (!creatable) {
                    std::vector<std::string_view> have;
                    for (auto&& [k, v] : *table) {
                        if (v.is_table() || v.is_array_of_tables()) have.push_back(k.str());
                    }
                    override_error(o,
                                   fmt::format("{}: \"{}\" is not in the scene{}{}{}", o.key, here,
                                               did_you_mean(seg.name, have),
                                               have.empty() ? "" : "; it has: ", join_names(have)));
                    return;
                }
                n = table->insert(seg.name, toml::table{}).first->second.as_table();
            }
            if (!n->is_table()) {
                override_error(
                    o, fmt::format("{}: {} is {}, not a table", o.key, here, type_name(*n)));
                return;
            }
            table = n->as_table();
            shown = here;
        }
        const std::string& key = path.back().name;
        shown = shown.empty() ? key : shown + "." + key;

        // Parsed as "<shown> = <value>" would read (padded so that columns match), so that a
        // message's caret points into the line it shows.
        std::string line = fmt::format("{} = {}", shown, o.value);
        std::string padding(shown.size() - 1, ' ');
        add_source(source_id, o.origin, line);
        toml::table parsed;
        try {
            parsed = toml::parse(padding + "v = " + o.value, std::string_view(source_id));
        } catch (const toml::parse_error& e) {
            std::string_view v = o.value;
            bool bare_word = !v.empty() && std::string_view("[{\"'").find(v[0]) == v.npos;
            if (!bare_word) {
                error(e.source(), fmt::format("{}: {} is not a TOML value: {}", shown, o.value,
                                              e.description()));
                return;
            }
            try {
                parsed =
                    toml::parse(padding + "v = " + toml_quoted(v), std::string_view(source_id));
            } catch (const toml::parse_error& e2) {
                error(e2.source(), fmt::format("{}: {} is not a TOML value: {}", shown, o.value,
                                               e2.description()));
                return;
            }
        }
        if (parsed.size() != 1 || !parsed.get("v")) {
            override_error(o, fmt::format("{}: \"{}\" is not one TOML value", shown, o.value));
            return;
        }
        toml::source_region key_region = parsed.get("v")->source();
        key_region.begin.column = static_cast<toml::source_index>(shown.size() - key.size() + 1);
        key_region.end = key_region.begin;
        // Moved, not copied: toml++ keeps a node's source region only on a move.
        table->insert_or_assign(toml::key(key, std::move(key_region)), std::move(*parsed.get("v")));
    }

    const toml::table* section(Table& top, std::string_view key) {
        const toml::node* n = top.get(key);
        if (!n) return nullptr;
        if (const auto* t = n->as_table()) return t;
        error(n->source(),
              fmt::format("{}: expected a table ([{}]), got {}", key, key, type_name(*n)));
        return nullptr;
    }

    std::vector<const toml::table*> array_of_tables(Table& top, std::string_view key) {
        std::vector<const toml::table*> out;
        const toml::node* n = top.get(key);
        if (!n) return out;
        const auto* a = n->as_array();
        if (!a) {
            error(n->source(), fmt::format("{}: expected an array of tables ([[{}]]), got {}", key,
                                           key, type_name(*n)));
            return out;
        }
        for (size_t i = 0; i < a->size(); ++i) {
            const toml::node& e = *a->get(i);
            if (const auto* t = e.as_table()) {
                out.push_back(t);
            } else {
                error(e.source(),
                      fmt::format("{}[{}]: expected a table, got {}", key, i, type_name(e)));
            }
        }
        return out;
    }

    void parse_camera(const toml::table& table, scene::Camera& cam) {
        Table t(*this, table, "camera", "camera");
        cam.loc = loc_of(table);
        bool ok = true;
        ok &= read_vec3(t, "eye", cam.eye);
        ok &= read_vec3(t, "target", cam.target);
        ok &= read_vec3(t, "up", cam.up, VecRule::NonZero);
        ok &= read_float(t, "fov", cam.fov, Range::open(0.0, 180.0));
        ok &= read_float(t, "near", cam.near, Range::above(0.0));
        ok &= read_float(t, "far", cam.far, Range::above(0.0));
        ok &= read_enum(t, "projection", cam.projection);
        ok &= read_float(t, "ortho_height", cam.ortho_height, Range::above(0.0));
        // The checks between keys only make sense once each key is valid on its own.
        if (!ok) return;
        if (cam.far <= cam.near) {
            if (const toml::node* far = t.get("far")) {
                error(far->source(), fmt::format("camera.far: {} must be greater than camera.near "
                                                 "({})",
                                                 format_number(*far), cam.near));
            } else {
                error(t.get("near")->source(),
                      fmt::format("camera.near: {} must be less than camera.far ({})",
                                  format_number(*t.get("near")), cam.far));
            }
        }
        Vec3 view = cam.target - cam.eye;
        if (view == Vec3(0.0f)) {
            const toml::node* n = t.get("target") ? t.get("target") : t.get("eye");
            error(n->source(), fmt::format("camera: eye and target are the same point {}; the "
                                           "view direction is undefined",
                                           to_string(cam.eye)));
            return;
        }
        // sin(angle) between up and the view direction; gluLookAt needs them apart.
        float sin_angle = glm::length(glm::cross(glm::normalize(cam.up), glm::normalize(view)));
        if (sin_angle < 1e-5f) {
            const toml::node* n = t.get("up");
            if (!n) n = t.get("target") ? t.get("target") : t.get("eye");
            error(n->source(), fmt::format("camera.up: {} is parallel to the view direction "
                                           "target - eye = {}",
                                           to_string(cam.up), to_string(view)));
        }
    }

    void parse_image(const toml::table& table, scene::ImageSettings& image) {
        Table t(*this, table, "image", "image");
        image.loc = loc_of(table);
        bool ok = read_int(t, "width", image.width, 1, max_image_side);
        ok &= read_int(t, "height", image.height, 1, max_image_side);
        int64_t pixels = int64_t{image.width} * int64_t{image.height};
        if (ok && pixels > max_image_pixels) {
            const toml::node* n = t.get("height") ? t.get("height") : t.get("width");
            error(n->source(), fmt::format("image: {} x {} = {} pixels is too large; at most {} "
                                           "(2^28) pixels are allowed",
                                           image.width, image.height, pixels, max_image_pixels));
        }
        read_color(t, "background", image.background);
        read_enum(t, "encoding", image.encoding);
    }

    void parse_render(const toml::table& table, scene::RenderSettings& render) {
        Table t(*this, table, "render", "render");
        render.loc = loc_of(table);
        read_enum(t, "shading", render.shading);
        read_enum(t, "model", render.model);
        read_color(t, "global_ambient", render.global_ambient);
        read_bool(t, "local_viewer", render.local_viewer);
        read_bool(t, "two_sided", render.two_sided);
        read_enum(t, "flat_rule", render.flat_rule);
        read_bool(t, "shadows", render.shadows);
        read_int(t, "shadow_map_size", render.shadow_map_size, 64, 8192);
        read_int(t, "shadow_filter", render.shadow_filter, 0, 4);
        read_int(t, "max_depth", render.max_depth, 1, 64);  // ray tracers only
        // The path tracer's.
        read_int(t, "spp", render.spp, 1, scene::max_spp);
        int64_t seed = render.seed;
        if (read_int64(t, "seed", seed, 0, std::numeric_limits<uint32_t>::max())) {
            render.seed = static_cast<uint32_t>(seed);
        }
        read_enum(t, "filter", render.filter);
        read_enum(t, "sampler", render.sampler);
        read_enum(t, "tonemap", render.tonemap);
        read_float(t, "exposure", render.exposure, Range::any());
        read_float(t, "target_error", render.target_error, Range::closed(0.0, 1.0));
        read_enum(t, "denoise", render.denoise);
    }

    scene::Light parse_light(const toml::table& table, size_t index) {
        Table t(*this, table, fmt::format("light[{}]", index), "light");
        scene::Light light;
        light.loc = loc_of(table);
        read_string(t, "name", light.name);
        if (const toml::node* n = t.get("position")) {
            std::string path = t.path("position");
            Vec4 pos;
            if (read_numbers(*n, path, 4, false, &pos.x)) {
                if (pos.w == 0.0f && Vec3(pos) == Vec3(0.0f)) {
                    error(n->source(), fmt::format("{}: {} is a directional light (w = 0) with "
                                                   "no direction",
                                                   path, to_string(pos)));
                } else {
                    light.position = pos;
                }
            }
        }
        read_color(t, "ambient", light.ambient);
        read_color(t, "diffuse", light.diffuse);
        read_color(t, "specular", light.specular);
        if (const toml::node* n = t.get("attenuation")) {
            std::string path = t.path("attenuation");
            Vec3 att;
            if (read_numbers(*n, path, 3, false, &att.x, Range::at_least(0.0))) {
                if (att == Vec3(0.0f)) {
                    error(n->source(), fmt::format("{}: [constant, linear, quadratic] must not "
                                                   "all be zero",
                                                   path));
                } else {
                    light.attenuation = att;
                }
            }
        }
        read_vec3(t, "spot_direction", light.spot_direction, VecRule::NonZero);
        read_float(t, "spot_exponent", light.spot_exponent, Range::closed(0.0, 128.0));
        if (const toml::node* n = t.get("spot_cutoff")) {
            std::string path = t.path("spot_cutoff");
            auto x = number(*n, path);
            if (x && !((*x >= 0.0 && *x <= 90.0) || *x == 180.0)) {
                error(n->source(), fmt::format("{}: {} is out of range; allowed [0, 90] or 180",
                                               path, format_number(*n)));
            } else if (x) {
                light.spot_cutoff = static_cast<float>(*x);
            }
        }
        if (const toml::node* n = t.get("spot_inner_cutoff")) {
            std::string path = t.path("spot_inner_cutoff");
            auto x = number(*n, path);
            const double outer = light.spot_cutoff == 180.0f ? 90.0 : light.spot_cutoff;
            if (x && !(*x >= 0.0 && *x <= outer)) {
                error(n->source(),
                      fmt::format("{}: {} is out of range; allowed [0, {}] (the spot_cutoff{})",
                                  path, format_number(*n), fmt::format("{:g}", outer),
                                  light.spot_cutoff == 180.0f ? "'s largest" : ""));
            } else if (x) {
                light.spot_inner_cutoff = static_cast<float>(*x);
            }
        }
        return light;
    }

    void parse_materials(const toml::table* all, std::vector<scene::Material>& materials) {
        materials.assign(1, scene::Material{});  // "default" with OpenGL's values
        if (!all) return;
        // toml++ sorts keys by name; keep the file's order so indices follow the file.
        std::vector<std::pair<std::string_view, const toml::node*>> entries;
        for (auto&& [key, value] : *all) entries.emplace_back(key.str(), &value);
        std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
            return file_order(*a.second) < file_order(*b.second);
        });
        for (const auto& [name, node] : entries) {
            std::string p = path_of("material", name);
            const toml::table* table = node->as_table();
            if (!table) {
                error(node->source(),
                      fmt::format("{}: expected a table ([{}]), got {}", p, p, type_name(*node)));
                continue;
            }
            Table t(*this, *table, p, "material");
            scene::Material m;
            m.name = std::string(name);
            m.loc = loc_of(*table);
            read_color(t, "ambient", m.ambient);
            read_color(t, "diffuse", m.diffuse);
            read_color(t, "specular", m.specular);
            read_color(t, "emission", m.emission);
            read_float(t, "shininess", m.shininess, Range::at_least(0.0));
            if (const toml::node* back = t.get("back")) parse_back(*back, t.path("back"), m);
            if (const toml::node* pbr = t.get("pbr")) {
                parse_pbr(*pbr, t.path("pbr"), m);
                // A pbr material's ambient reflectance is its base colour unless given.
                if (m.pbr && !t.get("ambient")) m.ambient = m.pbr->base_color;
            }
            const toml::node* texture = t.get("texture");
            // Read by the ray tracers only (the OpenGL equation has no such terms).
            read_unit_color(t, "reflectivity", m.reflectivity);
            read_unit_color(t, "transmission", m.transmission);
            read_float(t, "ior", m.ior, Range::above(0.0));
            const toml::node* file =
                texture ? parse_texture(*texture, t.path("texture"), m.texture) : nullptr;
            size_t index = name == "default" ? 0 : materials.size();
            // Messages about the file point at the value that named it (an override's, too).
            if (file) m_texture_origins[index] = {file->source(), t.path("texture")};
            if (name == "default") {
                materials[0] = std::move(m);
            } else {
                materials.push_back(std::move(m));
            }
        }
    }

    /// A material's table-valued key (`back`, `pbr`) as a table, or null after an error.
    const toml::table* sub_table(const toml::node& n, const std::string& path) {
        const toml::table* table = n.as_table();
        if (!table) {
            error(n.source(),
                  fmt::format("{}: expected a table ([{}]), got {}", path, path, type_name(n)));
        }
        return table;
    }

    /// `[material.NAME.back]`: OpenGL's GL_BACK colours. A key not given keeps the front's
    /// value, as if the front keys had set GL_FRONT_AND_BACK and these then GL_BACK.
    void parse_back(const toml::node& n, const std::string& path, scene::Material& m) {
        const toml::table* table = sub_table(n, path);
        if (!table) return;
        Table t(*this, *table, path, "material.back");
        scene::FaceColors back = m.front();
        read_color(t, "ambient", back.ambient);
        read_color(t, "diffuse", back.diffuse);
        read_color(t, "specular", back.specular);
        read_color(t, "emission", back.emission);
        read_float(t, "shininess", back.shininess, Range::at_least(0.0));
        m.back = back;
    }

    /// `[material.NAME.pbr]`: glTF's metallic-roughness parameters, with glTF's defaults.
    void parse_pbr(const toml::node& n, const std::string& path, scene::Material& m) {
        const toml::table* table = sub_table(n, path);
        if (!table) return;
        Table t(*this, *table, path, "material.pbr");
        scene::PbrMaterial pbr;
        read_unit_color(t, "base_color", pbr.base_color);
        read_float(t, "metallic", pbr.metallic, Range::closed(0.0, 1.0));
        read_float(t, "roughness", pbr.roughness, Range::closed(0.0, 1.0));
        m.pbr = pbr;
    }

    static std::optional<uint32_t> find_material(const std::vector<scene::Material>& materials,
                                                 std::string_view name) {
        for (size_t i = 0; i < materials.size(); ++i) {
            if (materials[i].name == name) return static_cast<uint32_t>(i);
        }
        return std::nullopt;
    }

    /// Warns about a key that the object's shape does not use.
    void warn_unused(Table& t, std::string_view key, std::string_view shape) {
        if (const toml::node* n = t.get(key)) {
            warning(n->source(), fmt::format("{}: ignored for shape \"{}\"", t.path(key), shape));
        }
    }

    scene::Object parse_object(const toml::table& table, size_t index,
                               std::vector<scene::Material>& materials) {
        Table t(*this, table, fmt::format("object[{}]", index), "object");
        const std::string& p = t.prefix();
        scene::Object obj;
        obj.loc = loc_of(table);
        read_string(t, "name", obj.name);
        bool shape_ok = false;
        if (!t.get("shape")) {
            error(table.source(), fmt::format("{}: missing key \"shape\"; expected one of: {}", p,
                                              enum_choices<scene::ShapeKind>()));
        } else {
            shape_ok = read_enum(t, "shape", obj.shape);
        }
        std::string_view shape_name = shape_ok ? enum_name(obj.shape) : std::string_view();
        bool sphere_ok = read_float(t, "radius", obj.radius, Range::above(0.0));
        sphere_ok &= read_int(t, "stacks", obj.stacks, 2, max_sphere_divisions);
        sphere_ok &= read_int(t, "slices", obj.slices, 3, max_sphere_divisions);
        bool file_ok = read_string(t, "file", obj.file);
        read_vec3(t, "translate", obj.translate);
        read_vec3(t, "rotate", obj.rotate);
        read_vec3(t, "scale", obj.scale, VecRule::NoZeroComponent, /*allow_scalar=*/true);
        read_bool(t, "infinite", obj.infinite);
        if (obj.infinite && shape_ok && obj.shape != scene::ShapeKind::Plane) {
            error(t.get("infinite")->source(),
                  fmt::format("{}: only a plane can be infinite; this object's shape is \"{}\"",
                              t.path("infinite"), shape_name));
            obj.infinite = false;
        }

        std::string material_name = "default";
        bool material_given = t.get("material") != nullptr;
        if (read_string(t, "material", material_name) && material_given) {
            if (auto i = find_material(materials, material_name)) {
                obj.material = *i;
            } else {
                std::vector<std::string_view> defined;
                for (const auto& m : materials) defined.push_back(m.name);
                error(t.get("material")->source(),
                      fmt::format("{}: unknown material \"{}\"{}; defined materials: {}",
                                  t.path("material"), cut(material_name),
                                  did_you_mean(material_name, defined),
                                  cut(join_names(defined), 2 * max_quoted_chars)));
            }
        }
        read_enum<std::optional<scene::NormalWeighting>>(t, "normals", obj.normals, normals_names);
        read_float(t, "crease_angle", obj.crease_angle, Range::closed(0.0, 180.0));
        read_int(t, "subdivide", obj.subdivide, 0, max_subdivide);
        read_enum(t, "scheme", obj.scheme);
        file_ok &= read_int(t, "part", obj.part, 0, std::numeric_limits<int>::max());
        if (!shape_ok) return obj;

        if (obj.shape != scene::ShapeKind::Sphere) {
            for (std::string_view key : {"radius", "stacks", "slices"}) {
                warn_unused(t, key, shape_name);
            }
        }
        if (obj.shape != scene::ShapeKind::Mesh) {
            warn_unused(t, "file", shape_name);
            warn_unused(t, "part", shape_name);
            obj.part = -1;
        }

        switch (obj.shape) {
            case scene::ShapeKind::Sphere:
                if (sphere_ok) obj.mesh = scene::make_sphere(obj.radius, obj.stacks, obj.slices);
                break;
            case scene::ShapeKind::Plane:
                obj.mesh = obj.infinite ? scene::infinite_plane_standin(obj, m_camera)
                                        : scene::make_plane();
                break;
            case scene::ShapeKind::Cube: obj.mesh = scene::make_cube(); break;
            case scene::ShapeKind::Mesh:
                if (!t.get("file")) {
                    error(t.get("shape")->source(),
                          fmt::format("{}: shape \"mesh\" needs a \"file\" key", p));
                } else if (file_ok) {
                    load_mesh(table, p, obj, material_given, materials);
                }
                break;
        }
        apply_geometry_options(table, p, obj);
        if (!obj.mesh.indices.empty() && !obj.mesh.has_uvs() &&
            materials[obj.material].texture.has_file()) {
            warning(table.source(),
                    fmt::format("{}: material \"{}\" has a texture, but this {} has no "
                                "texture coordinates; it is drawn untextured",
                                p, cut(materials[obj.material].name), shape_name));
        }
        return obj;
    }

    /// Normals, then subdivision (which recomputes or interpolates the normals it makes).
    void apply_geometry_options(const toml::table& t, const std::string& prefix,
                                scene::Object& obj) {
        if (obj.mesh.indices.empty()) return;
        const toml::node* where = t.get("subdivide") ? t.get("subdivide") : t.get("normals");
        try {
            if (obj.normals) {
                std::vector<uint32_t> copied =
                    scene::compute_normals(obj.mesh, *obj.normals, obj.crease_angle);
                // Vertices split at creases keep their texture coordinates.
                if (obj.mesh.has_uvs()) {
                    obj.mesh.uvs.reserve(obj.mesh.positions.size());
                    for (uint32_t from : copied) obj.mesh.uvs.push_back(Vec2(obj.mesh.uvs[from]));
                }
            }
            if (obj.subdivide > 0) {
                size_t triangles = obj.mesh.triangle_count() << (2 * obj.subdivide);
                if (triangles > static_cast<size_t>(max_subdivided_triangles)) {
                    error(t.get("subdivide")->source(),
                          fmt::format("{}: {} levels would make {} triangles; the most is {}",
                                      path_of(prefix, "subdivide"), obj.subdivide, triangles,
                                      max_subdivided_triangles));
                    return;
                }
                obj.mesh = scene::subdivide(obj.mesh, obj.scheme, obj.subdivide);
            }
        } catch (const std::exception& e) {
            // E.g. Loop subdivision of a non-manifold mesh.
            error(where ? where->source() : t.source(),
                  fmt::format("{}: {}",
                              path_of(prefix, where ? (t.get("subdivide") ? "subdivide" : "normals")
                                                    : "shape"),
                              e.what()));
        }
    }

    void load_mesh(const toml::table& t, const std::string& prefix, scene::Object& obj,
                   bool material_given, std::vector<scene::Material>& materials) {
        const toml::node& file_node = *t.get("file");
        const fs::path resolved = resolve_path(obj.file);
        MeshUses& uses = m_mesh_uses[resolved];
        auto cached = m_imports.find(resolved);
        if (cached == m_imports.end()) {
            MeshImportOptions options;
            options.merged = uses.merged;
            options.parts = uses.parts;
            options.file_normals = uses.file_normals;
            options.confine = m_options.confine;
            try {
                rules::check_confined(resolved, "mesh file", file(), m_options.confine);
                cached = m_imports.emplace(resolved, import_mesh(resolved, options)).first;
            } catch (const IoError& e) {
                error(file_node.source(), fmt::format("{}: {}", path_of(prefix, "file"), e.what()));
                return;
            } catch (const InputError& e) {  // the model file nests too deeply
                for (const Diagnostic& d : e.diagnostics()) {
                    error(file_node.source(), fmt::format("{}: {}: {}", path_of(prefix, "file"),
                                                          d.loc.to_string(), d.message));
                }
                return;
            }
            for (const std::string& w : cached->second.warnings) {
                warning(file_node.source(), fmt::format("{}: {}", path_of(prefix, "file"), w));
            }
        }
        ImportedMesh& imported = cached->second;
        // The last object to use the file takes its mesh; the import is then forgotten.
        bool last_use = --uses.left <= 0;
        if (obj.part >= 0) {
            if (static_cast<size_t>(obj.part) >= imported.parts.size()) {
                error(t.get("part")->source(),
                      fmt::format("{}: {} is out of range; \"{}\" has {} part{}, allowed [0, {}]",
                                  path_of(prefix, "part"), obj.part, resolved.string(),
                                  imported.parts.size(), imported.parts.size() == 1 ? "" : "s",
                                  imported.parts.size() - 1));
            } else {
                MeshPart& part = imported.parts[static_cast<size_t>(obj.part)];
                obj.mesh = last_use ? std::move(part.mesh) : part.mesh;
                if (!material_given && imported.is_file_material[part.material]) {
                    use_file_material(file_node, prefix, resolved, static_cast<int>(part.material),
                                      imported.materials[part.material], imported, obj, materials);
                }
            }
        } else {
            obj.mesh = last_use ? std::move(imported.mesh) : imported.mesh;
            if (!material_given && imported.material) {
                use_file_material(file_node, prefix, resolved, -1, *imported.material, imported,
                                  obj, materials);
            }
        }
        if (last_use) m_imports.erase(cached);
    }

    /// Gives `obj` a material of its mesh file (`file_index`: its index there, -1 for the merged
    /// mesh's): added once per file and index, named after the object or the file.
    void use_file_material(const toml::node& file_node, const std::string& prefix,
                           const fs::path& resolved, int file_index,
                           const scene::Material& file_material, const ImportedMesh& imported,
                           scene::Object& obj, std::vector<scene::Material>& materials) {
        auto added = m_import_materials.find({resolved, file_index});
        if (added == m_import_materials.end()) {
            scene::Material m = file_material;
            std::string base = obj.name.empty() ? obj.file : obj.name;
            m.name = base;
            for (int n = 2; find_material(materials, m.name); ++n) {
                m.name = fmt::format("{}#{}", base, n);
            }
            m.loc = loc_of(file_node);
            if (m.texture.loaded()) {  // embedded in the model file, decoded by import_mesh
                m_scene->textures.push_back(
                    imported.textures[static_cast<size_t>(m.texture.index)]);
                m.texture.index = static_cast<int32_t>(m_scene->textures.size() - 1);
            }
            if (m.texture.has_file()) {
                m_texture_origins[materials.size()] = {file_node.source(), path_of(prefix, "file"),
                                                       true};
            }
            materials.push_back(std::move(m));
            added = m_import_materials
                        .emplace(std::pair{resolved, file_index},
                                 static_cast<uint32_t>(materials.size() - 1))
                        .first;
        }
        obj.material = added->second;
    }
};

/// A scene with each kind of table once, read only for the keys its parsers ask for.
constexpr std::string_view vocabulary_skeleton = R"([camera]
[image]
[render]
[[light]]
[material.m]
back = {}
pbr = {}
texture = { file = "" }
[[object]]
shape = "plane"
)";

std::vector<std::string_view> keys_of(std::string_view kind) {
    std::vector<std::string_view> out;
    for (const auto& [k, keys] : scene_vocabulary()) {
        if (k == kind) out.assign(keys.begin(), keys.end());
    }
    return out;
}

}  // namespace

const TableKeys& scene_vocabulary() {
    static const TableKeys log = [] {
        KeyLog recorded;
        SceneLoadOptions options;
        options.memory.limit = 0;
        SceneParser parser(vocabulary_skeleton, "(vocabulary)", {}, {}, options);
        parser.record_keys(&recorded);
        try {
            parser.parse(nullptr);
        } catch (const InputError&) {  // the skeleton's empty texture file: only keys matter
        }
        return recorded;
    }();
    return log;
}

std::string read_scene_text(const fs::path& path) {
    std::error_code ec;
    fs::file_status status = fs::status(path, ec);
    if (!fs::exists(status)) {
        throw IoError(fmt::format("cannot open scene file \"{}\": no such file", path.string()));
    }
    if (fs::is_directory(status)) {
        throw IoError(fmt::format("cannot open scene file \"{}\": is a directory", path.string()));
    }
    // A FIFO or a device (/dev/zero, a terminal) could block or never end.
    if (!fs::is_regular_file(status)) {
        throw IoError(
            fmt::format("cannot open scene file \"{}\": not a regular file (a FIFO, "
                        "socket or device)",
                        path.string()));
    }
    auto too_large = [&](uint64_t bytes) {
        return IoError(
            fmt::format("scene file \"{}\" is {}; at most {} are allowed (meshes "
                        "belong in mesh files)",
                        path.string(), scene::format_bytes(bytes),
                        scene::format_bytes(scene::max_scene_file_bytes)));
    };
    uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > static_cast<uintmax_t>(scene::max_scene_file_bytes)) throw too_large(size);
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw IoError(
            fmt::format("cannot open scene file \"{}\": {}", path.string(), std::strerror(errno)));
    }
    // Read with the cap too: the file may grow while it is read.
    std::string text;
    char buffer[1 << 16];
    while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
        text.append(buffer, static_cast<size_t>(in.gcount()));
        if (text.size() > static_cast<size_t>(scene::max_scene_file_bytes)) {
            throw too_large(text.size());
        }
    }
    if (in.bad()) {
        throw IoError(
            fmt::format("cannot read scene file \"{}\": {}", path.string(), std::strerror(errno)));
    }
    return text;
}

std::vector<std::string> scene_format_keys() {
    std::vector<std::string> out;
    for (const auto& [kind, keys] : scene_vocabulary()) {
        if (kind.empty()) continue;  // the top level's keys are the tables
        for (const std::string& key : keys) out.push_back(fmt::format("{}.{}", kind, key));
    }
    return out;
}

std::string check_override_key(std::string_view key) {
    if (key.empty()) return "empty key";
    if (key.find_first_of(".[") != std::string_view::npos) {
        auto path = split_override_path(key);
        if (auto* problem = std::get_if<std::string>(&path)) return *problem;
        return {};
    }
    if (bare_key_section(key)) return {};
    std::vector<std::string_view> all;
    std::string list;
    for (std::string_view table : bare_key_tables) {
        std::vector<std::string_view> keys = keys_of(table);
        all.insert(all.end(), keys.begin(), keys.end());
        list += fmt::format("{}{} ([{}])", list.empty() ? "" : "; ", join_names(keys), table);
    }
    return fmt::format(
        "unknown key \"{}\"{}; a key without a table is one of: {}; or give a "
        "dotted path such as material.NAME.shininess or light[0].position",
        key, did_you_mean(key, all), list);
}

std::string override_table(std::string_view key) {
    size_t end = key.find_first_of(".[");
    if (end != std::string_view::npos) return std::string(key.substr(0, end));
    return std::string(bare_key_section(key).value_or(""));
}

scene::Scene parse_scene(std::string_view text, const std::string& source_name,
                         const std::filesystem::path& base_dir, std::vector<Diagnostic>* warnings,
                         const SceneLoadOptions& options) {
    return SceneParser(text, source_name, base_dir, {}, options).parse(warnings);
}

scene::Scene parse_scene_with(std::string_view text, const std::string& source_name,
                              const std::filesystem::path& base_dir,
                              const std::vector<KeyOverride>& overrides,
                              std::vector<Diagnostic>* warnings, const SceneLoadOptions& options) {
    return SceneParser(text, source_name, base_dir, overrides, options).parse(warnings);
}

scene::Scene load_scene(const std::filesystem::path& path, std::vector<Diagnostic>* warnings,
                        const SceneLoadOptions& options) {
    return parse_scene(read_scene_text(path), path.string(), path.parent_path(), warnings, options);
}

scene::Scene load_scene_with(const std::filesystem::path& path,
                             const std::vector<KeyOverride>& overrides,
                             std::vector<Diagnostic>* warnings, const SceneLoadOptions& options) {
    return parse_scene_with(read_scene_text(path), path.string(), path.parent_path(), overrides,
                            warnings, options);
}

}  // namespace illum::io
