// Wavefront OBJ and MTL, read in two steps: the statements are parsed line by line into flat
// arrays (values, (v, vt, vn) index triples, triangles as triple ids, runs of parts), then the
// mesh is built from them: degenerate triangles dropped, one vertex per used triple, normals
// computed for the faces that give none (with their smoothing groups), parts carved out.
// Indices may refer to values defined later in the file (assimp accepts that too), so they are
// checked against the final counts once the file is read.
#include "io/obj.h"

#include "core/error.h"
#include "core/text.h"
#include "io/file_buffer.h"
#include "io/import_rules.h"
#include "scene/normals.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace illum::io {

namespace {

namespace fs = std::filesystem;

constexpr uint32_t none = UINT32_MAX;
/// Longer lines (joined continuation lines included) are taken as a broken file.
constexpr size_t max_line_bytes = size_t{64} << 20;

// ---- Lines ------------------------------------------------------------------------------

/// The logical lines of a text file (io/file_buffer.h): without their "\n" or "\r\n", and with
/// lines that end in a backslash joined to the next (the backslash read as a space), as the OBJ
/// and MTL specifications continue lines.
class LineReader {
public:
    /// `kind` names the file in errors: "OBJ", "MTL".
    LineReader(std::FILE* file, std::string_view kind, const std::string& shown)
        : m_in(file, kind, shown, max_line_bytes), m_kind(kind), m_shown(shown) {}
    /// All of the text at once (an OBJ file converted from UTF-16).
    LineReader(std::string text, std::string_view kind, const std::string& shown)
        : m_in(std::move(text), kind, shown, max_line_bytes), m_kind(kind), m_shown(shown) {}

    bool next(std::string_view& line) {
        std::string_view part;
        if (!m_in.next_line(part)) return false;
        m_first_line = ++m_line;
        if (!continues(part)) {
            line = part;
            return true;
        }
        // The views point into the buffer, which the next read moves: copy first.
        m_joined.assign(part);
        for (;;) {
            m_joined[m_joined.find_last_not_of(" \t")] = ' ';  // the backslash
            if (!m_in.next_line(part)) break;
            ++m_line;
            if (m_joined.size() + part.size() > max_line_bytes) too_long();
            m_joined += part;
            if (!continues(m_joined)) break;
        }
        line = m_joined;
        return true;
    }

    /// The line where the last logical line began.
    size_t line_number() const { return m_first_line; }

private:
    FileBuffer m_in;
    std::string_view m_kind;
    const std::string& m_shown;
    size_t m_line = 0, m_first_line = 0;
    std::string m_joined;

    /// Ends in a backslash, spaces and tabs after it allowed.
    static bool continues(std::string_view s) {
        size_t last = s.find_last_not_of(" \t");
        return last != std::string_view::npos && s[last] == '\\';
    }

    [[noreturn]] void too_long() const {
        throw IoError(fmt::format("{} file \"{}\": line {} is longer than {} MiB", m_kind, m_shown,
                                  m_line + 1, max_line_bytes >> 20));
    }
};

// ---- Words and numbers --------------------------------------------------------------------

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view s) {
    while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
    return s;
}

/// The next word of `rest` (split at spaces and tabs), removed from it; empty at the end.
std::string_view next_word(std::string_view& rest) {
    size_t begin = 0;
    while (begin < rest.size() && is_space(rest[begin])) ++begin;
    size_t end = begin;
    while (end < rest.size() && !is_space(rest[end])) ++end;
    std::string_view word = rest.substr(begin, end - begin);
    rest.remove_prefix(end);
    return word;
}

/// The line without its comment: '#' starts one anywhere (exporters write trailing ones).
std::string_view strip_comment(std::string_view line) {
    const void* hash = line.empty() ? nullptr : std::memchr(line.data(), '#', line.size());
    if (hash)
        line = line.substr(0, static_cast<size_t>(static_cast<const char*>(hash) - line.data()));
    return line;
}

/// std::from_chars for the whole word, which may start with '+'. No locale, no allocation.
template <class T>
std::optional<T> parse(std::string_view word) {
    if (word.size() > 1 && word.front() == '+' && word[1] != '-') word.remove_prefix(1);
    T value{};
    auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
    if (ec != std::errc() || end != word.data() + word.size()) return std::nullopt;
    return value;
}

bool iequals(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i) {
        if (std::tolower(static_cast<unsigned char>(a[i])) !=
            std::tolower(static_cast<unsigned char>(b[i]))) {
            return false;
        }
    }
    return true;
}

/// UTF-16 text (with its byte-order mark) as UTF-8; assimp reads such files too.
std::string utf8_from_utf16(std::string_view bytes, bool big_endian) {
    std::string out;
    out.reserve(bytes.size() / 2);
    auto unit = [&](size_t i) -> uint32_t {
        auto b0 = static_cast<unsigned char>(bytes[i]),
             b1 = static_cast<unsigned char>(bytes[i + 1]);
        return big_endian ? (uint32_t{b0} << 8 | b1) : (uint32_t{b1} << 8 | b0);
    };
    for (size_t i = 2; i + 1 < bytes.size(); i += 2) {
        uint32_t c = unit(i);
        if (c >= 0xD800 && c < 0xDC00 && i + 3 < bytes.size()) {
            uint32_t low = unit(i + 2);
            if (low >= 0xDC00 && low < 0xE000) {
                c = 0x10000 + ((c - 0xD800) << 10) + (low - 0xDC00);
                i += 2;
            }
        }
        if (c < 0x80) {
            out += static_cast<char>(c);
        } else if (c < 0x800) {
            out += static_cast<char>(0xC0 | c >> 6);
            out += static_cast<char>(0x80 | (c & 0x3F));
        } else if (c < 0x10000) {
            out += static_cast<char>(0xE0 | c >> 12);
            out += static_cast<char>(0x80 | (c >> 6 & 0x3F));
            out += static_cast<char>(0x80 | (c & 0x3F));
        } else {
            out += static_cast<char>(0xF0 | c >> 18);
            out += static_cast<char>(0x80 | (c >> 12 & 0x3F));
            out += static_cast<char>(0x80 | (c >> 6 & 0x3F));
            out += static_cast<char>(0x80 | (c & 0x3F));
        }
    }
    return out;
}

/// "1 line", "3 lines".
std::string count_of(size_t n, std::string_view singular, std::string_view plural) {
    return fmt::format("{} {}", n, n == 1 ? singular : plural);
}

// ---- MTL ----------------------------------------------------------------------------------

struct MtlMaterial {
    std::string name;
    rules::ClassicMaterialKeys keys;
};

/// The materials of every MTL library an OBJ file names, in the order they are defined. A
/// `newmtl` naming a material defined before continues that material (as assimp does).
class MtlLibraries {
public:
    std::vector<MtlMaterial> materials;

    std::optional<size_t> find(const std::string& name) const {
        auto it = m_index.find(name);
        if (it == m_index.end()) return std::nullopt;
        return it->second;
    }

    /// Reads one library; throws IoError naming its path and line for a malformed line.
    void read(std::FILE* file, const fs::path& path) {
        const std::string shown = path.string();
        LineReader in(file, "MTL", shown);
        MtlMaterial* current = nullptr;
        std::string_view line;
        auto fail = [&](const std::string& why) {
            throw IoError(
                fmt::format("MTL file \"{}\": line {}: {}", shown, in.line_number(), why));
        };
        while (in.next(line)) {
            if (in.line_number() == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);
            std::string_view rest = strip_comment(line);
            std::string_view key = next_word(rest);
            if (key.empty()) continue;
            if (key == "newmtl") {
                std::string name(trim(rest));
                auto [it, inserted] = m_index.try_emplace(name, materials.size());
                if (inserted) materials.push_back(MtlMaterial{name, {}});
                current = &materials[it->second];
                continue;
            }
            if (!current) continue;  // keys before the first newmtl belong to nothing
            rules::ClassicMaterialKeys& keys = current->keys;
            auto number = [&](std::string_view word) {
                auto v = parse<float>(word);
                if (!v) fail(fmt::format("{}: \"{}\" is not a number", cut(key), cut(word)));
                return *v;
            };
            // One number, alone on the line.
            auto one_number = [&](std::string_view args) {
                std::string_view word = next_word(args);
                if (word.empty()) fail(fmt::format("{}: a number is missing", key));
                float v = number(word);
                if (!next_word(args).empty()) fail(fmt::format("{}: expected one number", key));
                return v;
            };
            // "r g b" or "r" (g = b = r); "spectral file" and "xyz x y z" are not read.
            auto colour = [&](std::optional<Color>& into) {
                std::string_view args = rest;
                std::string_view first = next_word(args);
                if (first == "spectral" || first == "xyz") return;
                std::array<float, 3> c{};
                size_t n = 0;
                for (std::string_view w = first; !w.empty(); w = next_word(args)) {
                    if (n == 3) fail(fmt::format("{}: expected r g b, got more numbers", key));
                    c[n++] = number(w);
                }
                if (n == 0) fail(fmt::format("{}: the colour is missing", key));
                if (n == 2)
                    fail(fmt::format("{}: expected r g b (or one value for all three)", key));
                into = n == 1 ? Color(c[0]) : Color(c[0], c[1], c[2]);
            };
            if (iequals(key, "Ka")) {
                colour(keys.ambient);
            } else if (iequals(key, "Kd")) {
                colour(keys.diffuse);
            } else if (iequals(key, "Ks")) {
                colour(keys.specular);
            } else if (iequals(key, "Ke")) {
                colour(keys.emission);
            } else if (iequals(key, "Tf")) {
                colour(keys.transmission_filter);
            } else if (iequals(key, "Ns")) {
                keys.shininess = one_number(rest);
            } else if (iequals(key, "Ni")) {
                keys.ior = one_number(rest);
            } else if (iequals(key, "d")) {
                std::string_view args = rest;
                std::string_view first = next_word(args);
                keys.dissolve = one_number(first == "-halo" ? args : rest);  // halo: not read
            } else if (iequals(key, "Tr")) {
                keys.transparency = one_number(rest);
            } else if (iequals(key, "Pr")) {
                keys.roughness = one_number(rest);
            } else if (iequals(key, "Pm")) {
                keys.metallic = one_number(rest);
            } else if (iequals(key, "illum")) {
                std::string_view args = rest;
                std::string_view word = next_word(args);
                auto v = parse<int>(word);
                if (!v || !next_word(args).empty()) {
                    fail(fmt::format("illum: expected a whole number 0..10, got \"{}\"",
                                     cut(trim(rest))));
                }
                keys.illum = *v;
            } else if (iequals(key, "map_Kd")) {
                // Options (-s u v w, -o ..., -clamp on, ...) come first: the file is last.
                std::string_view args = trim(rest);
                size_t space = args.find_last_of(" \t");
                std::string_view file =
                    space == std::string_view::npos ? args : args.substr(space + 1);
                if (!file.empty())
                    keys.texture = rules::resolve_model_file(std::string(file), path);
            }
            // Other keys (map_Ks, bump, map_Pr, ...) are not read.
        }
    }

private:
    std::unordered_map<std::string, size_t> m_index;
};

// ---- OBJ ----------------------------------------------------------------------------------

using Triple = std::array<uint32_t, 3>;  // v, vt, vn (0-based; none = not given)

/// Ids of triples in an open-addressing table (linear probing): std::unordered_map costs a node
/// per entry and is several times slower for the millions of corners of a large file.
class TripleTable {
public:
    /// The id of `key` among `triples`, appending it first when it is new.
    uint32_t find_or_add(const Triple& key, std::vector<Triple>& triples) {
        if (2 * (m_count + 1) > m_slots.size()) grow(triples);
        size_t mask = m_slots.size() - 1;
        for (size_t s = hash(key) & mask;; s = (s + 1) & mask) {
            uint32_t id = m_slots[s];
            if (id == none) {
                id = add(key, triples);
                m_slots[s] = id;
                ++m_count;
                return id;
            }
            if (triples[id] == key) return id;
        }
    }

    static uint32_t add(const Triple& key, std::vector<Triple>& triples) {
        if (triples.size() >= none) throw std::length_error("more than 2^32 - 1 vertices");
        triples.push_back(key);
        return static_cast<uint32_t>(triples.size() - 1);
    }

private:
    std::vector<uint32_t> m_slots;
    size_t m_count = 0;

    static size_t hash(const Triple& t) {
        uint64_t h = uint64_t{t[0]} * 0x9E3779B97F4A7C15ull;
        h ^= (uint64_t{t[1]} + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
        h ^= (uint64_t{t[2]} + 0x85EBCA77C2B2AE63ull) * 0x165667B19E3779F9ull;
        return static_cast<size_t>(h ^ (h >> 31));
    }

    void grow(const std::vector<Triple>& triples) {
        std::vector<uint32_t> old = std::move(m_slots);
        m_slots.assign(std::max<size_t>(64, 2 * old.size()), none);
        size_t mask = m_slots.size() - 1;
        for (uint32_t id : old) {
            if (id == none) continue;
            size_t s = hash(triples[id]) & mask;
            while (m_slots[s] != none) s = (s + 1) & mask;
            m_slots[s] = id;
        }
    }
};

enum Kind { Position, TexCoord, Normal };
constexpr std::string_view kind_name[] = {"vertex", "texture coordinate", "normal"};
constexpr std::string_view kind_plural[] = {"vertices", "texture coordinates", "normals"};

class ObjReader {
public:
    ObjReader(const fs::path& path, const std::string& shown, const MeshImportOptions& options)
        : m_path(path), m_shown(shown), m_options(options) {}

    ImportedMesh read(LineReader& in) {
        std::string_view line;
        while (in.next(line)) {
            m_line = in.line_number();
            if (m_line == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);
            statement(strip_comment(line));
        }
        return finish();
    }

private:
    const fs::path& m_path;
    const std::string& m_shown;
    const MeshImportOptions& m_options;
    size_t m_line = 0;

    std::vector<Vec3> m_positions;
    std::vector<Vec2> m_uvs;
    std::vector<Vec3> m_normals;

    // Corners: one triple per distinct (v, vt, vn); the first triple of each position is found
    // through m_first_triple (most positions have one), the others through m_table.
    std::vector<Triple> m_triples;
    std::vector<uint32_t> m_first_triple;  // per position
    TripleTable m_table;
    std::vector<uint32_t> m_face;     // triple ids of the face being read
    std::vector<uint32_t> m_corners;  // three triple ids per triangle

    /// Indices beyond the values read so far, each larger than the ones before it (so the
    /// first that the final counts do not reach is the first bad line).
    struct ForwardReference {
        size_t line;
        uint64_t index;  // 0-based
        Kind kind;
    };
    std::vector<ForwardReference> m_forward;
    std::array<uint64_t, 3> m_forward_max{};  // 1 + the largest forward index, per kind

    // Parts: one per (o/g name, usemtl name), in the order of their first face.
    struct Part {
        std::string object;    // the o or g name; "" before any
        std::string material;  // the usemtl name as written
        bool has_material = false;
        size_t material_line = 0;
    };
    struct Run {
        size_t first_triangle;
        uint32_t part;
    };
    std::vector<Part> m_parts;
    std::map<std::pair<std::string, std::string>, uint32_t> m_part_of;
    std::vector<Run> m_runs;
    std::string m_object, m_material;
    bool m_has_material = false;
    size_t m_material_line = 0;
    uint32_t m_part = none;  // none: the next face looks its part up

    // Smoothing groups: ids for scene::compute_normals, one per (o object, s number), and one
    // per face under `s off` and before the first `s` line (flat, as Blender's importer and
    // tinyobjloader read them: a box written as one object keeps its 90-degree edges).
    // Group numbers are scoped by `o`: separate objects never share a normal.
    std::unordered_map<std::string, uint32_t> m_scope_of;  // o name -> scope (0: before any o)
    std::unordered_map<uint64_t, uint32_t> m_group_of;     // (scope, s number) -> group
    uint32_t m_scope = 0;
    enum class Smoothing { Numbered, Off } m_smoothing = Smoothing::Off;
    uint32_t m_group_number = 0;
    uint32_t m_group = 1;       // of the next face (when not Off)
    uint32_t m_next_group = 2;  // 0 stays unused: compute_normals makes group 0 flat per triangle
    std::vector<uint32_t> m_groups;  // per triangle, once a face is in a group other than 1
    bool m_grouped = false;

    struct Library {
        std::string name;
        size_t line;
    };
    std::vector<Library> m_libraries;

    // Warnings, counted.
    size_t m_unknown_lines = 0, m_first_unknown_line = 0;
    std::vector<std::string> m_unknown_keywords;  // the first few distinct ones
    size_t m_short_faces = 0, m_first_short_face_line = 0;
    size_t m_zero_w = 0, m_first_zero_w_line = 0;

    // -- Messages

    template <class... Args>
    [[noreturn]] void fail(fmt::format_string<Args...> format, Args&&... args) const {
        fail_at(m_line, format, std::forward<Args>(args)...);
    }
    template <class... Args>
    [[noreturn]] void fail_at(size_t line, fmt::format_string<Args...> format,
                              Args&&... args) const {
        throw IoError(fmt::format("OBJ file \"{}\": line {}: {}", m_shown, line,
                                  fmt::format(format, std::forward<Args>(args)...)));
    }

    // -- Statements

    void statement(std::string_view line) {
        std::string_view rest = line;
        std::string_view keyword = next_word(rest);
        if (keyword.empty()) return;
        switch (keyword[0]) {
            case 'v':
                if (keyword.size() == 1) return vertex(rest);
                if (keyword == "vt") return texture_coordinate(rest);
                if (keyword == "vn") return normal(rest);
                break;
            case 'f':
                if (keyword.size() == 1) return face(rest);
                break;
            case 'l':
            case 'p':
                if (keyword.size() == 1) return;  // lines and points: nothing to shade
                break;
            case 's':
                if (keyword.size() == 1) return smoothing(rest);
                break;
            case 'o':
                if (keyword.size() == 1) return object(trim(rest), true);
                break;
            case 'g':
                if (keyword.size() == 1) return object(trim(rest), false);
                break;
            case 'u':
                if (keyword == "usemtl") return use_material(trim(rest));
                break;
            case 'm':
                if (keyword == "mtllib") return material_library(trim(rest));
                break;
            default: break;
        }
        // vp, cstype, curv, surf, ... (free-form geometry), maplib, usemap, lod, ...
        if (m_unknown_lines++ == 0) m_first_unknown_line = m_line;
        if (m_unknown_keywords.size() < 5 &&
            std::find(m_unknown_keywords.begin(), m_unknown_keywords.end(), keyword) ==
                m_unknown_keywords.end()) {
            m_unknown_keywords.emplace_back(cut(keyword));  // a 10 MB "keyword" is quoted cut
        }
    }

    /// Up to out.size() numbers of a statement; fails on anything that is not one, or more.
    size_t numbers(std::string_view keyword, std::string_view rest, std::span<float> out) {
        size_t n = 0;
        for (std::string_view w = next_word(rest); !w.empty(); w = next_word(rest)) {
            auto v = parse<float>(w);
            if (!v) fail("{}: \"{}\" is not a number", cut(keyword), cut(w));
            if (n == out.size()) fail("{}: more than {} numbers", keyword, out.size());
            out[n++] = *v;
        }
        return n;
    }

    void vertex(std::string_view rest) {
        std::array<float, 7> v{};
        size_t n = numbers("v", rest, v);
        // x y z, x y z w (w divides, as assimp does: a rational weight of 1 is the rule),
        // x y z r g b [a] (vertex colours, which illum does not use).
        if (n != 3 && n != 4 && n != 6 && n != 7) {
            fail("v: expected x y z [w] (or x y z r g b), got {}",
                 count_of(n, "number", "numbers"));
        }
        Vec3 p(v[0], v[1], v[2]);
        if (n == 4 && v[3] != 1.0f) {
            if (v[3] == 0.0f) {
                if (m_zero_w++ == 0) m_first_zero_w_line = m_line;
            } else {
                p /= v[3];
            }
        }
        m_positions.push_back(p);
        m_first_triple.push_back(none);
    }

    void texture_coordinate(std::string_view rest) {
        std::array<float, 3> t{};
        size_t n = numbers("vt", rest, t);
        if (n == 0) fail("vt: expected u [v [w]], got no numbers");
        m_uvs.emplace_back(t[0], t[1]);  // w (3D textures) is not used
    }

    void normal(std::string_view rest) {
        std::array<float, 3> n{};
        if (numbers("vn", rest, n) != 3) fail("vn: expected x y z");
        m_normals.emplace_back(n[0], n[1], n[2]);
    }

    size_t count(Kind kind) const {
        switch (kind) {
            case Position: return m_positions.size();
            case TexCoord: return m_uvs.size();
            case Normal: return m_normals.size();
        }
        return 0;
    }

    /// A 1-based or negative (relative: -1 is the last value so far) index, 0-based.
    uint32_t resolve(std::string_view word, Kind kind, std::string_view corner) {
        auto raw = parse<int64_t>(word);
        if (!raw) {
            fail("f: \"{}\" is not a valid corner (v, v/vt, v//vn or v/vt/vn, whole numbers)",
                 cut(corner));
        }
        const size_t n = count(kind);
        if (*raw < 0) {
            if (*raw < -static_cast<int64_t>(n)) {
                fail("{} index {} is out of range: {} so far", kind_name[kind], *raw,
                     count_of(n, kind_name[kind], kind_plural[kind]));
            }
            return static_cast<uint32_t>(static_cast<int64_t>(n) + *raw);
        }
        if (*raw == 0) fail("{} index 0 is invalid: OBJ indices start at 1", kind_name[kind]);
        uint64_t index = static_cast<uint64_t>(*raw) - 1;
        if (index >= none) {
            fail("{} index {} is out of range: illum reads at most 2^32 - 1 {}", kind_name[kind],
                 *raw, kind_plural[kind]);
        }
        if (index >= n && index >= m_forward_max[kind]) {
            m_forward.push_back({m_line, index, kind});
            m_forward_max[kind] = index + 1;
        }
        return static_cast<uint32_t>(index);
    }

    uint32_t triple_id(const Triple& t) {
        if (t[0] < m_first_triple.size()) {
            uint32_t& first = m_first_triple[t[0]];
            if (first == none) return first = TripleTable::add(t, m_triples);
            if (m_triples[first] == t) return first;
        }
        return m_table.find_or_add(t, m_triples);
    }

    void face(std::string_view rest) {
        m_face.clear();
        for (std::string_view corner = next_word(rest); !corner.empty(); corner = next_word(rest)) {
            Triple t{none, none, none};
            std::string_view fields = corner;
            size_t slash = fields.find('/');
            t[0] = resolve(fields.substr(0, slash), Position, corner);
            if (slash != std::string_view::npos) {
                fields.remove_prefix(slash + 1);
                slash = fields.find('/');
                std::string_view vt = fields.substr(0, slash);
                if (!vt.empty()) t[1] = resolve(vt, TexCoord, corner);
                if (slash != std::string_view::npos) {
                    std::string_view vn = fields.substr(slash + 1);
                    if (!vn.empty()) t[2] = resolve(vn, Normal, corner);
                }
            }
            m_face.push_back(triple_id(t));
        }
        if (m_face.size() < 3) {
            if (m_short_faces++ == 0) m_first_short_face_line = m_line;
            return;
        }
        if (m_part == none) m_part = find_part();
        size_t triangles = m_corners.size() / 3;
        if (m_runs.empty() || m_runs.back().part != m_part) m_runs.push_back({triangles, m_part});
        uint32_t group = m_smoothing == Smoothing::Off ? m_next_group++ : m_group;
        if (group != 1 && !m_grouped) {
            m_groups.assign(triangles, 1);
            m_grouped = true;
        }
        // A fan (0, i, i + 1): the polygon's orientation, and its first corner in every triangle.
        for (size_t i = 1; i + 1 < m_face.size(); ++i) {
            m_corners.insert(m_corners.end(), {m_face[0], m_face[i], m_face[i + 1]});
            if (m_grouped) m_groups.push_back(group);
        }
    }

    uint32_t find_part() {
        auto [it, inserted] = m_part_of.try_emplace(std::pair(m_object, m_material),
                                                    static_cast<uint32_t>(m_parts.size()));
        if (inserted) m_parts.push_back({m_object, m_material, m_has_material, m_material_line});
        return it->second;
    }

    void object(std::string_view name, bool is_object) {
        if (name != m_object) {
            m_object = std::string(name);
            m_part = none;
        }
        if (!is_object) return;
        // A new smoothing scope: group numbers of different objects are different groups.
        auto [it, inserted] =
            m_scope_of.try_emplace(std::string(name), static_cast<uint32_t>(m_scope_of.size() + 1));
        m_scope = it->second;
        update_group();
    }

    void use_material(std::string_view name) {
        if (m_has_material && name == m_material) return;
        m_material = std::string(name);
        m_has_material = true;
        m_material_line = m_line;
        m_part = none;
    }

    void material_library(std::string_view names) {
        if (names.empty()) return;
        // Several names may follow; a name with spaces in it is taken whole when a file of
        // that name exists.
        std::error_code ec;
        if (names.find_first_of(" \t") == std::string_view::npos ||
            fs::is_regular_file(rules::resolve_model_file(std::string(names), m_path), ec)) {
            m_libraries.push_back({std::string(names), m_line});
            return;
        }
        for (std::string_view w = next_word(names); !w.empty(); w = next_word(names)) {
            m_libraries.push_back({std::string(w), m_line});
        }
    }

    void smoothing(std::string_view rest) {
        std::string_view args = rest;
        std::string_view word = next_word(args);
        if (word.empty() || !next_word(args).empty()) {
            fail("s: expected a smoothing group number or off, got \"{}\"", cut(trim(rest)));
        }
        if (word == "off") {
            m_smoothing = Smoothing::Off;
        } else if (auto n = parse<uint32_t>(word)) {
            m_smoothing = *n == 0 ? Smoothing::Off : Smoothing::Numbered;
            m_group_number = *n;
        } else {
            fail("s: expected a smoothing group number or off, got \"{}\"", cut(word));
        }
        update_group();
    }

    void update_group() {
        switch (m_smoothing) {
            case Smoothing::Numbered: {
                auto [it, inserted] =
                    m_group_of.try_emplace(uint64_t{m_scope} << 32 | m_group_number, m_next_group);
                if (inserted) ++m_next_group;
                m_group = it->second;
                break;
            }
            case Smoothing::Off: break;  // a group per face
        }
    }

    // -- Building the mesh

    ImportedMesh finish();
    void read_materials(ImportedMesh& out, std::vector<uint32_t>& part_material);
    void build(ImportedMesh& out, std::vector<Run>& runs, std::vector<uint8_t>& has_uv);
    void compute_missing_normals(scene::Mesh& mesh, std::vector<uint8_t>& has_normal,
                                 std::vector<uint8_t>& has_uv, const std::vector<uint32_t>& groups);
    void carve_parts(ImportedMesh& out, const std::vector<Run>& runs,
                     const std::vector<uint8_t>& has_uv,
                     const std::vector<uint32_t>& part_material);
};

/// Every group the same: compute_normals's faster path (no groups) gives the same normals.
bool one_group(const std::vector<uint32_t>& groups) {
    return std::adjacent_find(groups.begin(), groups.end(), std::not_equal_to<>()) == groups.end();
}

ImportedMesh ObjReader::finish() {
    for (const ForwardReference& f : m_forward) {
        size_t n = count(f.kind);
        if (f.index >= n) {
            fail_at(f.line, "{} index {} is out of range: the file has {}", kind_name[f.kind],
                    f.index + 1, count_of(n, kind_name[f.kind], kind_plural[f.kind]));
        }
    }

    ImportedMesh out;
    out.format = "Wavefront Object (illum)";
    std::vector<uint32_t> part_material;
    read_materials(out, part_material);

    std::vector<Run> runs;
    std::vector<uint8_t> has_uv;
    build(out, runs, has_uv);

    // The first file material a kept triangle uses.
    for (const Run& r : runs) {
        if (out.is_file_material[part_material[r.part]]) {
            out.material = out.materials[part_material[r.part]];
            break;
        }
    }
    if (m_options.merged && out.materials.size() > 1) {
        out.triangle_material.resize(out.mesh.triangle_count());
        for (size_t i = 0; i < runs.size(); ++i) {
            size_t end =
                i + 1 < runs.size() ? runs[i + 1].first_triangle : out.mesh.triangle_count();
            std::fill(
                out.triangle_material.begin() + static_cast<ptrdiff_t>(runs[i].first_triangle),
                out.triangle_material.begin() + static_cast<ptrdiff_t>(end),
                part_material[runs[i].part]);
        }
    }
    if (m_options.parts) carve_parts(out, runs, has_uv, part_material);
    if (!m_options.merged) out.mesh = {};

    if (m_unknown_lines > 0) {
        std::string keywords;
        for (const std::string& k : m_unknown_keywords)
            keywords += (keywords.empty() ? "" : ", ") + k;
        out.warnings.push_back(fmt::format(
            "{} with statements illum does not read ({}{}) ignored, the first at line {}",
            count_of(m_unknown_lines, "line", "lines"), keywords,
            m_unknown_keywords.size() == 5 ? ", ..." : "", m_first_unknown_line));
    }
    if (m_short_faces > 0) {
        out.warnings.push_back(
            fmt::format("{} with fewer than 3 vertices skipped, the first at line {}",
                        count_of(m_short_faces, "face", "faces"), m_first_short_face_line));
    }
    if (m_zero_w > 0) {
        out.warnings.push_back(fmt::format("{} with w = 0 read as x y z, the first at line {}",
                                           count_of(m_zero_w, "vertex", "vertices"),
                                           m_first_zero_w_line));
    }
    return out;
}

void ObjReader::read_materials(ImportedMesh& out, std::vector<uint32_t>& part_material) {
    out.materials.emplace_back();  // [0]: illum's default
    out.is_file_material.push_back(false);
    MtlLibraries libraries;
    std::unordered_set<std::string> read;
    for (const Library& library : m_libraries) {
        fs::path file = rules::resolve_model_file(library.name, m_path);
        if (!read.insert(file.string()).second) continue;
        rules::check_confined(file, fmt::format("material library (mtllib, line {})", library.line),
                              m_path.string(), m_options.confine);
        std::error_code ec;
        std::string why;
        rules::File f;
        if (!fs::exists(file, ec)) {
            why = "no such file";
        } else if (fs::is_directory(file, ec)) {
            why = "is a directory";
        } else {
            f.reset(std::fopen(file.c_str(), "rb"));
            if (!f) why = std::strerror(errno);
        }
        if (!f) {
            out.warnings.push_back(fmt::format(
                "material library \"{}\" (mtllib, line {}) cannot be read: {}; faces that use "
                "its materials get the default material",
                file.string(), library.line, why));
            continue;
        }
        libraries.read(f.get(), file);
    }
    for (MtlMaterial& m : libraries.materials) {
        scene::Material material;  // OpenGL's defaults for anything the file leaves out
        // An unnamed material (`newmtl` alone) is named as glTF's unnamed ones are.
        material.name = m.name.empty() ? fmt::format("material{}", out.materials.size()) : m.name;
        rules::apply_classic_material(m.keys, material);
        out.materials.push_back(std::move(material));
        out.is_file_material.push_back(true);
    }
    std::unordered_set<std::string> warned;
    for (const Part& p : m_parts) {
        uint32_t material = 0;
        if (p.has_material) {
            if (auto i = libraries.find(p.material)) {
                material = static_cast<uint32_t>(*i + 1);
            } else if (warned.insert(p.material).second) {
                out.warnings.push_back(fmt::format(
                    "material \"{}\" (usemtl, line {}) is in none of the file's material "
                    "libraries; its faces get the default material",
                    cut(p.material), p.material_line));
            }
        }
        part_material.push_back(material);
    }
}

void ObjReader::build(ImportedMesh& out, std::vector<Run>& runs, std::vector<uint8_t>& has_uv) {
    scene::Mesh& mesh = out.mesh;
    std::vector<uint32_t> vertex_of(m_triples.size(), none);
    std::vector<uint8_t> has_normal;
    bool any_uv = false;
    const size_t triangles = m_corners.size() / 3;
    size_t kept = 0, run = 0;
    mesh.positions.reserve(m_triples.size());
    mesh.normals.reserve(m_triples.size());
    mesh.uvs.reserve(m_triples.size());
    has_normal.reserve(m_triples.size());
    has_uv.reserve(m_triples.size());

    auto check = [&](const Vec3& v, const char* what) {
        if (!is_finite(v)) {
            throw IoError(fmt::format("mesh file \"{}\": a vertex {} is not finite: ({}, {}, {})",
                                      m_shown, what, v.x, v.y, v.z));
        }
    };
    auto vertex = [&](uint32_t triple) {
        uint32_t& id = vertex_of[triple];
        if (id != none) return id;
        const Triple& t = m_triples[triple];
        id = static_cast<uint32_t>(mesh.positions.size());
        mesh.positions.push_back(m_positions[t[0]]);
        Vec3 n(0.0f);
        if (t[2] != none) {
            n = m_normals[t[2]];
            check(n, "normal");
        }
        mesh.normals.push_back(n);
        has_normal.push_back(t[2] != none);
        Vec2 uv(0.0f);
        if (t[1] != none) {
            uv = m_uvs[t[1]];
            if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) {
                throw IoError(
                    fmt::format("mesh file \"{}\": a texture coordinate is not finite: ({}, {})",
                                m_shown, uv.x, uv.y));
            }
            any_uv = true;
        }
        mesh.uvs.push_back(uv);
        has_uv.push_back(t[1] != none);
        return id;
    };

    for (size_t t = 0; t < triangles; ++t) {
        while (run + 1 < m_runs.size() && m_runs[run + 1].first_triangle <= t) ++run;
        std::array<Vec3, 3> p;
        for (size_t k = 0; k < 3; ++k) {
            p[k] = m_positions[m_triples[m_corners[3 * t + k]][0]];
            check(p[k], "position");
        }
        if (rules::is_degenerate(p[0], p[1], p[2])) {
            ++out.degenerate_triangles;
            continue;
        }
        // In place: kept <= t, so the corners of later triangles are still to be read.
        for (size_t k = 0; k < 3; ++k) m_corners[3 * kept + k] = vertex(m_corners[3 * t + k]);
        if (!m_groups.empty()) m_groups[kept] = m_groups[t];
        if (runs.empty() || runs.back().part != m_runs[run].part)
            runs.push_back({kept, m_runs[run].part});
        ++kept;
    }
    if (kept == 0) {
        throw IoError(fmt::format("mesh file \"{}\" has no triangles{}", m_shown,
                                  rules::dropped_note(out.degenerate_triangles)));
    }
    m_corners.resize(3 * kept);
    mesh.indices = std::move(m_corners);
    if (!m_groups.empty()) m_groups.resize(kept);
    // What the mesh has now, the parse no longer needs.
    m_triples = {};
    m_first_triple = {};
    m_table = {};
    m_positions = {};
    m_normals = {};
    m_uvs = {};
    vertex_of = {};

    if (!m_options.file_normals) m_groups.clear();  // recomputed by the caller: no splits
    compute_missing_normals(mesh, has_normal, has_uv, m_groups);
    // Without any vt the mesh has no texture coordinates; vertices without one among vertices
    // with one get (0, 0), OpenGL's default texture coordinate.
    if (!any_uv) {
        mesh.uvs = {};
        has_uv = {};
    }
}

/// Normals for the vertices whose faces gave none, from the faces around them:
/// scene::compute_normals (average of unit face normals, positions welded, smoothing groups
/// split) on the triangles that have such a vertex. Vertices it splits are appended, with the
/// texture coordinate of the vertex they copy.
void ObjReader::compute_missing_normals(scene::Mesh& mesh, std::vector<uint8_t>& has_normal,
                                        std::vector<uint8_t>& has_uv,
                                        const std::vector<uint32_t>& groups) {
    const size_t n = mesh.positions.size();
    const size_t missing = static_cast<size_t>(std::count(has_normal.begin(), has_normal.end(), 0));
    if (missing == 0) return;
    auto copy_vertex_attributes = [&](uint32_t from) {
        mesh.uvs.push_back(mesh.uvs[from]);
        has_uv.push_back(has_uv[from]);
        has_normal.push_back(0);
    };
    if (missing == n) {  // the usual case: no vn at all; in place
        mesh.normals.clear();
        std::span<const uint32_t> g;
        if (!one_group(groups)) g = groups;
        for (uint32_t from :
             scene::compute_normals(mesh, scene::NormalWeighting::Average, 180.0f, g)) {
            copy_vertex_attributes(from);
        }
        return;
    }
    // Some faces with vn, some without: the triangles with a vertex lacking one, on their own.
    scene::Mesh sub;
    std::vector<uint32_t> local_of(n, none), final_of, sub_triangles, sub_groups;
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
        const uint32_t* c = &mesh.indices[3 * t];
        if (has_normal[c[0]] && has_normal[c[1]] && has_normal[c[2]]) continue;
        sub_triangles.push_back(static_cast<uint32_t>(t));
        if (!groups.empty()) sub_groups.push_back(groups[t]);
        for (size_t k = 0; k < 3; ++k) {
            if (local_of[c[k]] == none) {
                local_of[c[k]] = static_cast<uint32_t>(sub.positions.size());
                sub.positions.push_back(mesh.positions[c[k]]);
                final_of.push_back(c[k]);
            }
            sub.indices.push_back(local_of[c[k]]);
        }
    }
    std::span<const uint32_t> g;
    if (!one_group(sub_groups)) g = sub_groups;
    std::vector<uint32_t> copied =
        scene::compute_normals(sub, scene::NormalWeighting::Average, 180.0f, g);
    const size_t local = final_of.size();
    for (size_t l = 0; l < local; ++l) {
        if (!has_normal[final_of[l]]) mesh.normals[final_of[l]] = sub.normals[l];
    }
    // Split vertices: a new vertex where the original lacks a normal; one with a normal from
    // the file keeps it, whatever its neighbours' groups.
    std::vector<uint32_t> final_of_copy(copied.size(), none);
    for (size_t i = 0; i < sub_triangles.size(); ++i) {
        for (size_t k = 0; k < 3; ++k) {
            uint32_t s = sub.indices[3 * i + k];
            if (s < local) continue;
            uint32_t original = final_of[copied[s - local]];
            if (has_normal[original]) continue;
            uint32_t& id = final_of_copy[s - local];
            if (id == none) {
                id = static_cast<uint32_t>(mesh.positions.size());
                Vec3 p = mesh.positions[original];
                mesh.positions.push_back(p);
                mesh.normals.push_back(sub.normals[s]);
                copy_vertex_attributes(original);
            }
            mesh.indices[3 * size_t{sub_triangles[i]} + k] = id;
        }
    }
}

/// One MeshPart per (o/g name, material) with kept triangles, in the order of their first
/// face; each has its own vertices, copied from the merged mesh (so normals are the same in
/// both layouts). Names as assimp gives them: the o/g name (the file's stem before any), and
/// "name/label" where one name has several parts, the label being the name for its first part
/// and the material for the others.
void ObjReader::carve_parts(ImportedMesh& out, const std::vector<Run>& runs,
                            const std::vector<uint8_t>& has_uv,
                            const std::vector<uint32_t>& part_material) {
    const scene::Mesh& mesh = out.mesh;
    std::vector<std::vector<uint32_t>> runs_of(m_parts.size());
    for (size_t r = 0; r < runs.size(); ++r)
        runs_of[runs[r].part].push_back(static_cast<uint32_t>(r));
    std::map<std::string, size_t> parts_named;
    for (size_t p = 0; p < m_parts.size(); ++p) {
        if (!runs_of[p].empty()) ++parts_named[m_parts[p].object];
    }
    std::map<std::string, bool> named_first;
    std::vector<uint32_t> local_of(mesh.positions.size(), none);
    for (size_t p = 0; p < m_parts.size(); ++p) {
        if (runs_of[p].empty()) continue;  // only degenerate triangles
        const Part& info = m_parts[p];
        MeshPart part;
        std::string object = info.object.empty() ? m_path.stem().string() : info.object;
        part.name = object;
        if (parts_named[info.object] > 1) {
            bool first = !named_first[info.object];
            named_first[info.object] = true;
            std::string label = first ? object : info.material;
            part.name += "/" + (label.empty() ? std::string("default") : label);
        }
        part.material = part_material[p];
        scene::Mesh& m = part.mesh;
        bool any_uv = false;
        std::vector<uint32_t> taken;  // the merged mesh's vertices this part copied
        for (uint32_t r : runs_of[p]) {
            size_t end = r + 1 < runs.size() ? runs[r + 1].first_triangle : mesh.triangle_count();
            for (size_t c = 3 * runs[r].first_triangle; c < 3 * end; ++c) {
                uint32_t v = mesh.indices[c];
                if (local_of[v] == none) {
                    local_of[v] = static_cast<uint32_t>(m.positions.size());
                    taken.push_back(v);
                    m.positions.push_back(mesh.positions[v]);
                    m.normals.push_back(mesh.normals[v]);
                    if (!has_uv.empty()) {
                        m.uvs.push_back(mesh.uvs[v]);
                        any_uv = any_uv || has_uv[v];
                    }
                }
                m.indices.push_back(local_of[v]);
            }
        }
        if (!any_uv) m.uvs = {};
        for (uint32_t v : taken) local_of[v] = none;  // the next part starts afresh
        out.parts.push_back(std::move(part));
    }
}

}  // namespace

ImportedMesh read_obj(const std::filesystem::path& path, const MeshImportOptions& options) {
    const std::string shown = path.string();
    rules::File file = rules::open_mesh_file(path);
    try {
        ObjReader reader(path, shown, options);
        // UTF-16 (with its byte-order mark) is converted whole; everything else streams.
        unsigned char bom[2] = {0, 0};
        size_t got = std::fread(bom, 1, 2, file.get());
        bool utf16 =
            got == 2 && ((bom[0] == 0xFE && bom[1] == 0xFF) || (bom[0] == 0xFF && bom[1] == 0xFE));
        if (utf16) {
            std::string bytes(reinterpret_cast<char*>(bom), 2);
            std::vector<char> block(size_t{64} << 10);
            for (size_t n; (n = std::fread(block.data(), 1, block.size(), file.get())) > 0;) {
                bytes.append(block.data(), n);
            }
            LineReader in(utf8_from_utf16(bytes, bom[0] == 0xFE), "OBJ", shown);
            return reader.read(in);
        }
        std::rewind(file.get());
        LineReader in(file.get(), "OBJ", shown);
        return reader.read(in);
    } catch (const std::bad_alloc&) {
        throw IoError(fmt::format("OBJ file \"{}\": not enough memory to read it", shown));
    } catch (const std::length_error& e) {
        throw IoError(fmt::format("OBJ file \"{}\": {}", shown, e.what()));
    }
}

}  // namespace illum::io
