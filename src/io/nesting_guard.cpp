#include "io/nesting_guard.h"

#include "core/error.h"
#include "core/text.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <map>
#include <optional>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <unordered_set>
#include <vector>

namespace illum::io {

namespace {

namespace fs = std::filesystem;

/// The InputError for the place at byte `offset` of `text`: its line, its column (in
/// characters) and the line for the excerpt (already cut: the line may be megabytes long).
[[noreturn]] void fail_at(std::string_view text, size_t offset, const std::string& file,
                          std::string message) {
    offset = std::min(offset, text.size());
    size_t line_begin = 0;
    int line = 1;
    for (size_t i = 0; i < offset; ++i) {
        if (text[i] == '\n') {
            ++line;
            line_begin = i + 1;
        }
    }
    int column = 1;
    for (size_t i = line_begin; i < offset; ++i) {
        if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) ++column;
    }
    size_t line_end = text.find('\n', line_begin);
    if (line_end == std::string_view::npos) line_end = text.size();
    std::string_view whole = text.substr(line_begin, line_end - line_begin);
    if (!whole.empty() && whole.back() == '\r') whole.remove_suffix(1);
    Diagnostic d;
    d.loc = {file, line, column};
    d.message = std::move(message);
    d.set_source_line(whole);
    throw InputError(std::move(d));
}

std::string too_deep(std::string_view what, int limit) {
    return fmt::format(
        "{} nested deeper than {} levels; the most illum reads is {} (a limit "
        "that keeps the parser's stack bounded)",
        what, limit, limit);
}

// ---- TOML ---------------------------------------------------------------------------------

/// TOML's bare-key characters, and any non-ASCII byte (counting too many parts is harmless;
/// missing one that a parser with Unicode bare keys reads would not be).
bool is_bare_key_char(char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || static_cast<unsigned char>(c) >= 0x80;
}

/// Index just past the TOML string that starts at `i` (basic, literal, or either multi-line);
/// an unterminated one-line string ends at the line's end, as the TOML parser will say.
size_t skip_toml_string(std::string_view t, size_t i) {
    const char q = t[i];
    const std::string_view triple = q == '"' ? std::string_view("\"\"\"") : "'''";
    if (t.substr(i, 3) == triple) {
        for (size_t j = i + 3; j < t.size();) {
            if (q == '"' && t[j] == '\\') {
                j += 2;
            } else if (t.substr(j, 3) == triple) {
                j += 3;
                // Up to two quotes may end the content just before the closing delimiter.
                for (int extra = 0; extra < 2 && j < t.size() && t[j] == q; ++extra) ++j;
                return j;
            } else {
                ++j;
            }
        }
        return t.size();
    }
    for (size_t j = i + 1; j < t.size();) {
        char c = t[j];
        if (c == '\n') return j;
        if (q == '"' && c == '\\') {
            j += 2;
            continue;
        }
        if (c == q) return j + 1;
        ++j;
    }
    return t.size();
}

}  // namespace

void check_toml_nesting(std::string_view t, const std::string& file) {
    // The level of a node: the root table is 0, [a] is 1, [a.b] and a.b = 1 under the root are
    // 2 (b), an array or inline table is one level below its key, and its elements one more.
    struct Open {
        char kind;  // '[' array, '{' inline table
        int level;
    };
    std::vector<Open> open;
    int header_level = 0;    // level of the table the last [header] opened
    bool expect_key = true;  // at the start of a top-level line, or after { or , in an inline table
    int key_base = 0;        // level of the table that the key being read belongs to
    int key_parts = 0;       // parts of that key read so far
    int value_level = 0;     // level of a value that starts here
    const int limit = max_nesting_depth;

    auto start_key = [&](int base) {
        expect_key = true;
        key_base = base;
        key_parts = 0;
    };
    auto after_close = [&] {
        if (open.empty()) return;  // the rest of the line ends the top-level value
        if (open.back().kind == '[') value_level = open.back().level + 1;
    };

    const size_t n = t.size();
    for (size_t i = 0; i < n;) {
        const char c = t[i];
        if (c == '#') {  // a comment, to the end of the line
            while (i < n && t[i] != '\n') ++i;
            continue;
        }
        if (c == '\n') {
            if (open.empty()) start_key(header_level);
            ++i;
            continue;
        }
        if (c == ' ' || c == '\t' || c == '\r') {
            ++i;
            continue;
        }
        if (expect_key) {
            if (c == '[' && open.empty() && key_parts == 0) {
                // A table header [a.b.c] or an array-of-tables header [[a.b.c]].
                bool array = i + 1 < n && t[i + 1] == '[';
                size_t j = i + (array ? 2 : 1);
                int parts = 0;
                while (j < n && t[j] != ']' && t[j] != '\n') {
                    char h = t[j];
                    if (h == '"' || h == '\'' || is_bare_key_char(h)) {
                        ++parts;
                        // [[a.b]]: b is an array, its element table one level further.
                        if (parts + (array ? 1 : 0) > limit) {
                            fail_at(
                                t, j, file,
                                too_deep(array ? "array-of-tables header" : "table header", limit));
                        }
                        if (h == '"' || h == '\'') {
                            j = skip_toml_string(t, j);
                        } else {
                            while (j < n && is_bare_key_char(t[j])) ++j;
                        }
                    } else {
                        ++j;
                    }
                }
                header_level = parts + (array ? 1 : 0);
                while (j < n && t[j] == ']') ++j;
                i = j;
                start_key(header_level);
                continue;
            }
            if (c == '"' || c == '\'' || is_bare_key_char(c)) {
                ++key_parts;
                if (key_base + key_parts > limit) {
                    fail_at(t, i, file, too_deep(key_parts > 1 ? "dotted key" : "key", limit));
                }
                if (c == '"' || c == '\'') {
                    i = skip_toml_string(t, i);
                } else {
                    while (i < n && is_bare_key_char(t[i])) ++i;
                }
                continue;
            }
            if (c == '=') {
                value_level = key_base + key_parts;
                expect_key = false;
                ++i;
                continue;
            }
            if (c == '}' && !open.empty()) {  // {} or a trailing comma
                open.pop_back();
                expect_key = false;
                after_close();
            }
            ++i;  // '.', or text that the TOML parser will reject
            continue;
        }
        // A value.
        if (c == '"' || c == '\'') {
            i = skip_toml_string(t, i);
            continue;
        }
        if (c == '[' || c == '{') {
            if (value_level > limit) {
                fail_at(t, i, file, too_deep(c == '[' ? "array" : "inline table", limit));
            }
            open.push_back({c, value_level});
            if (c == '[') {
                value_level = open.back().level + 1;
            } else {
                start_key(open.back().level);
            }
            ++i;
            continue;
        }
        if ((c == ']' || c == '}') && !open.empty()) {
            open.pop_back();
            after_close();
            ++i;
            continue;
        }
        if (c == ',' && !open.empty() && open.back().kind == '{') {
            start_key(open.back().level);
        }
        ++i;
    }
}

// ---- Model files --------------------------------------------------------------------------

namespace {

/// A read-only view of a whole file (mmap: a 1 GB Collada file is scanned without a copy).
class MappedFile {
public:
    explicit MappedFile(const fs::path& path) {
        int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) return;
        struct stat st {};
        if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
            void* p =
                ::mmap(nullptr, static_cast<size_t>(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
            if (p != MAP_FAILED) {
                m_data = p;
                m_size = static_cast<size_t>(st.st_size);
            }
        }
        ::close(fd);
    }
    ~MappedFile() {
        if (m_data) ::munmap(m_data, m_size);
    }
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;

    /// Empty when the file could not be mapped (not a regular file, empty): left to assimp.
    std::string_view text() const {
        return m_data ? std::string_view(static_cast<const char*>(m_data), m_size)
                      : std::string_view();
    }

private:
    void* m_data = nullptr;
    size_t m_size = 0;
};

uint32_t le32(std::string_view s, size_t at) {
    auto b = [&](size_t k) { return uint32_t{static_cast<unsigned char>(s[at + k])}; };
    return b(0) | b(1) << 8 | b(2) << 16 | b(3) << 24;
}

/// Index just past the JSON string that starts at `i`.
size_t skip_json_string(std::string_view t, size_t i) {
    for (size_t j = i + 1; j < t.size(); ++j) {
        if (t[j] == '\\') {
            ++j;
        } else if (t[j] == '"') {
            return j + 1;
        }
    }
    return t.size();
}

/// The value of the JSON string from `i` (its opening quote) to `end` (just past its closing
/// one), escapes decoded ("node\u0073" is "nodes" to assimp too), at most `max` bytes kept;
/// a non-ASCII \u escape becomes '?', which no name compared here holds.
std::string json_string(std::string_view t, size_t i, size_t end, size_t max) {
    std::string out;
    size_t last = end > i + 1 ? end - 1 : i + 1;  // the closing quote
    for (size_t j = i + 1; j < last && out.size() < max; ++j) {
        if (t[j] != '\\' || j + 1 >= last) {
            out += t[j];
            continue;
        }
        char e = t[++j];
        switch (e) {
            case 'b': out += '\b'; break;
            case 'f': out += '\f'; break;
            case 'n': out += '\n'; break;
            case 'r': out += '\r'; break;
            case 't': out += '\t'; break;
            case 'u': {
                unsigned code = 0;
                size_t k = 0;
                for (; k < 4 && j + 1 < last && std::isxdigit(static_cast<unsigned char>(t[j + 1]));
                     ++k) {
                    char h = t[++j];
                    code = code * 16 +
                           static_cast<unsigned>(h <= '9' ? h - '0' : (h | 0x20) - 'a' + 10);
                }
                out += code < 0x80 ? static_cast<char>(code) : '?';
                break;
            }
            default: out += e; break;  // \" \\ \/
        }
    }
    return out;
}

/// A node index as written ("3", "3.0", "3e0" are all node 3 to a JSON reader that reads
/// numbers as numbers), as the decimal integer; other text as it is.
std::string node_index(std::string_view number) {
    std::string text(number);
    char* end = nullptr;
    double d = std::strtod(text.c_str(), &end);
    if (end == text.c_str() + text.size() && d >= 0 && d < 9007199254740992.0 &&
        d == std::floor(d)) {
        return std::to_string(static_cast<uint64_t>(d));
    }
    return text;
}

/// One node of a glTF file's node hierarchy: its children as written (glTF 2: indices, glTF 1:
/// ids) and where each is written.
struct GltfNode {
    std::vector<std::pair<std::string, size_t>> children;  // (id, offset)
};

/// Checks the node hierarchy that the JSON names: one parent at most per node, no cycle, at
/// most max_node_depth levels.
void check_gltf_nodes(std::string_view t, const std::string& file,
                      const std::map<std::string, GltfNode>& nodes) {
    std::map<std::string_view, std::pair<std::string_view, size_t>> parent_of;  // child -> parent
    for (const auto& [id, node] : nodes) {
        for (const auto& [child, offset] : node.children) {
            auto [it, inserted] =
                parent_of.try_emplace(child, std::pair{std::string_view(id), offset});
            if (!inserted && it->second.first == id) {
                fail_at(t, offset, file,
                        fmt::format("glTF node {} is listed twice among node {}'s children; "
                                    "importing it would copy it once per path",
                                    cut(child), cut(id)));
            }
            if (!inserted) {
                fail_at(t, offset, file,
                        fmt::format("glTF node {} is a child of more than one node ({} and {}); "
                                    "glTF allows one parent, and importing it would copy it "
                                    "once per path",
                                    cut(child), cut(it->second.first), cut(id)));
            }
        }
    }
    // Each node's depth, found by walking up its parents (each node is walked once: the depths
    // found are kept); a walk that comes back is a cycle, and one longer than the limit is too
    // deep whatever lies above, so no walk takes more than max_node_depth + 1 steps.
    auto too_deep = [&](std::string_view node) {
        fail_at(t, parent_of.at(node).second, file,
                fmt::format("the glTF node hierarchy is deeper than {} levels; the most illum "
                            "reads is {}",
                            max_node_depth, max_node_depth));
    };
    std::map<std::string_view, int> depth;
    std::unordered_set<std::string_view> on_path;
    for (const auto& [id, node] : nodes) {
        std::vector<std::string_view> path;
        on_path.clear();
        std::string_view at = id;
        int base = 0;
        for (;;) {
            if (auto d = depth.find(at); d != depth.end()) {
                base = d->second;
                break;
            }
            if (!on_path.insert(at).second) {
                fail_at(
                    t, parent_of.at(at).second, file,
                    fmt::format("the glTF node hierarchy has a cycle through node {}", cut(at)));
            }
            if (path.size() > static_cast<size_t>(max_node_depth)) too_deep(path.back());
            path.push_back(at);
            auto p = parent_of.find(at);
            if (p == parent_of.end()) {
                base = -1;  // `at` is a root: depth 0
                break;
            }
            at = p->second.first;
        }
        for (size_t k = path.size(); k-- > 0;) {
            depth[path[k]] = ++base;
            if (base > max_node_depth) too_deep(path[k]);
        }
    }
}

/// One accessor, buffer view or buffer of a glTF file: where it starts and its scalar properties
/// as written (numbers as node_index writes them, strings decoded, at most 256 bytes).
struct GltfItem {
    size_t offset = 0;
    std::map<std::string, std::string> values;
    size_t data_bytes = 0;  ///< a buffer's base64 data URI: the bytes it decodes to
    bool data_uri = false;
};

struct GltfData {
    std::map<std::string, GltfItem> accessors, views, buffers;
};

/// A non-negative integer property (below 2^53), nullopt when missing; `bad` when present but
/// something else.
std::optional<uint64_t> gltf_count(const GltfItem& item, const std::string& key, bool& bad) {
    auto it = item.values.find(key);
    if (it == item.values.end()) return std::nullopt;
    const std::string& text = it->second;
    if (text.empty() ||
        !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
        text.size() > 15) {
        bad = true;
        return std::nullopt;
    }
    return std::stoull(text);
}

/// The accessors' and buffer views' ranges, checked against what they read from (glTF 1 and 2):
/// assimp 5.2 trusts them, and an accessor past its buffer view or a view past its buffer makes
/// it abort (ai_assert), dereference NULL or copy past the buffer (docs/fuzzing.md). Accessors
/// without a buffer view (sparse, Draco-compressed) are left to assimp.
void check_gltf_data(std::string_view t, const std::string& file, const GltfData& data) {
    auto fail = [&](const GltfItem& item, const std::string& message) {
        fail_at(t, item.offset, file, message);
    };
    auto count = [&](const GltfItem& item, const char* what, const std::string& id,
                     const std::string& key, std::optional<uint64_t> fallback) -> uint64_t {
        bool bad = false;
        std::optional<uint64_t> v = gltf_count(item, key, bad);
        if (bad || (!v && !fallback)) {
            fail(item, fmt::format("glTF {} {}: \"{}\" must be a non-negative integer{}", what,
                                   cut(id), key, bad ? "" : " (it is missing)"));
        }
        return v ? *v : *fallback;
    };
    for (const auto& [id, buffer] : data.buffers) {
        uint64_t length = count(buffer, "buffer", id, "byteLength", std::nullopt);
        if (buffer.data_uri && buffer.data_bytes < length) {
            fail(buffer, fmt::format("glTF buffer {}: its data URI holds {} bytes, less than its "
                                     "byteLength {}",
                                     cut(id), buffer.data_bytes, length));
        }
    }
    for (const auto& [id, view] : data.views) {
        auto name = view.values.find("buffer");
        auto buffer =
            name == view.values.end() ? data.buffers.end() : data.buffers.find(name->second);
        if (buffer == data.buffers.end()) {
            fail(view, fmt::format("glTF buffer view {} names no buffer of the file", cut(id)));
        }
        uint64_t offset = count(view, "buffer view", id, "byteOffset", 0);
        uint64_t length = count(view, "buffer view", id, "byteLength", std::nullopt);
        uint64_t size = count(buffer->second, "buffer", buffer->first, "byteLength", 0);
        if (offset + length > size) {
            fail(view, fmt::format("glTF buffer view {}: bytes {} to {} are past the end of "
                                   "buffer {} ({} bytes)",
                                   cut(id), offset, offset + length, cut(buffer->first), size));
        }
    }
    for (const auto& [id, accessor] : data.accessors) {
        auto name = accessor.values.find("bufferView");
        if (name == accessor.values.end()) continue;
        auto view = data.views.find(name->second);
        if (view == data.views.end()) {
            fail(accessor, fmt::format("glTF accessor {} names buffer view {}, which the file does "
                                       "not have",
                                       cut(id), cut(name->second)));
        }
        uint64_t component = 0;
        switch (count(accessor, "accessor", id, "componentType", std::nullopt)) {
            case 5120:
            case 5121: component = 1; break;
            case 5122:
            case 5123: component = 2; break;
            case 5125:
            case 5126: component = 4; break;
            default:
                fail(accessor, fmt::format("glTF accessor {}: componentType {} is not one of 5120, "
                                           "5121, 5122, 5123, 5125, 5126",
                                           cut(id), accessor.values.at("componentType")));
        }
        static const std::map<std::string, uint64_t> components = {
            {"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
            {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
        auto type = accessor.values.find("type");
        auto n = type == accessor.values.end() ? components.end() : components.find(type->second);
        if (n == components.end()) {
            fail(accessor, fmt::format("glTF accessor {}: \"type\" must be one of SCALAR, VEC2, "
                                       "VEC3, VEC4, MAT2, MAT3, MAT4",
                                       cut(id)));
        }
        uint64_t element = component * n->second;
        uint64_t elements = count(accessor, "accessor", id, "count", std::nullopt);
        uint64_t offset = count(accessor, "accessor", id, "byteOffset", 0);
        // glTF 2 puts the stride on the view, glTF 1 on the accessor; 0 means packed.
        uint64_t stride = count(view->second, "buffer view", view->first, "byteStride", 0);
        if (stride == 0) stride = count(accessor, "accessor", id, "byteStride", 0);
        if (stride == 0) stride = element;
        uint64_t length = count(view->second, "buffer view", view->first, "byteLength", 0);
        // In 64 bits: count and stride are below 2^53 and 2^8 in any file that fits a view.
        long double end =
            static_cast<long double>(offset) +
            (elements > 0 ? static_cast<long double>(elements - 1) * stride + element : 0.0L);
        if (end > static_cast<long double>(length)) {
            fail(accessor, fmt::format("glTF accessor {}: {} elements of {} bytes from byte {} "
                                       "need {} bytes, more than buffer view {} holds ({})",
                                       cut(id), elements, element, offset,
                                       static_cast<uint64_t>(end), cut(view->first), length));
        }
    }
}

/// JSON nesting, and for glTF (a root object with "nodes") the node hierarchy.
void check_json(std::string_view t, const std::string& file) {
    struct Open {
        bool object;
        std::string key;   // object: the last key read
        size_t index = 0;  // array: the element being read
        bool expect_key = false;
    };
    std::vector<Open> open;
    std::map<std::string, GltfNode> nodes;
    // The glTF node that a value at this place belongs to: nodes[i] (glTF 2) or nodes.id (1).
    auto node_id = [&]() -> std::optional<std::string> {
        if (open.size() < 2 || !open[0].object || open[0].key != "nodes") return std::nullopt;
        return open[1].object ? open[1].key : std::to_string(open[1].index);
    };
    GltfData data;
    // The accessor, buffer view or buffer that an object opened (open.size() == 2) or a value
    // read (open.size() == 3) at this place belongs to, or nullptr.
    auto data_item = [&](bool create, size_t offset) -> GltfItem* {
        size_t depth = create ? 2 : 3;
        if (open.size() != depth || !open[0].object || (!create && !open[2].object)) {
            return nullptr;
        }
        auto* section = open[0].key == "accessors"     ? &data.accessors
                        : open[0].key == "bufferViews" ? &data.views
                        : open[0].key == "buffers"     ? &data.buffers
                                                       : nullptr;
        if (!section) return nullptr;
        std::string id = open[1].object ? open[1].key : std::to_string(open[1].index);
        if (create) {
            GltfItem& item = (*section)[id];
            item = GltfItem{};  // a repeated id: the last one counts, as for a JSON reader
            item.offset = offset;
            return &item;
        }
        auto it = section->find(id);
        return it == section->end() ? nullptr : &it->second;
    };
    auto in_children = [&] {
        return open.size() == 4 && node_id() && open[2].object && open[2].key == "children" &&
               !open[3].object;
    };

    const size_t n = t.size();
    for (size_t i = 0; i < n;) {
        const char c = t[i];
        if (c == '"') {
            size_t end = skip_json_string(t, i);
            if (!open.empty() && open.back().object && open.back().expect_key) {
                open.back().key = json_string(t, i, end, 256);
                open.back().expect_key = false;
            } else if (in_children()) {  // glTF 1: children by id
                nodes[*node_id()].children.emplace_back(json_string(t, i, end, 256), i);
            } else if (GltfItem* item = data_item(false, i)) {
                const std::string& key = open.back().key;
                std::string value = json_string(t, i, end, 256);
                if (key == "uri" && value.starts_with("data:")) {
                    std::string_view raw = t.substr(i + 1, end - i - 2);
                    size_t comma = raw.find(',');
                    item->data_uri = comma != std::string_view::npos &&
                                     raw.substr(0, comma).ends_with(";base64");
                    if (item->data_uri) {
                        std::string_view payload = raw.substr(comma + 1);
                        while (payload.ends_with('=')) payload.remove_suffix(1);
                        item->data_bytes = payload.size() * 3 / 4;  // 4 characters: 3 bytes
                    }
                }
                item->values[key] = std::move(value);
            }
            i = end;
            continue;
        }
        if (c == '[' || c == '{') {
            if (open.size() >= static_cast<size_t>(max_nesting_depth)) {
                fail_at(t, i, file,
                        too_deep(c == '[' ? "JSON array" : "JSON object", max_nesting_depth));
            }
            if (open.size() == 2 && c == '{') {
                if (auto id = node_id()) nodes[*id];  // a node without children is a node
                data_item(true, i);
            }
            open.push_back({c == '{', {}, 0, c == '{'});
            ++i;
            continue;
        }
        if (c == ']' || c == '}') {
            if (!open.empty()) open.pop_back();
            ++i;
            continue;
        }
        if (c == ',') {
            if (!open.empty()) {
                if (open.back().object) {
                    open.back().expect_key = true;
                } else {
                    ++open.back().index;
                }
            }
            ++i;
            continue;
        }
        if ((c >= '0' && c <= '9') || c == '-') {
            size_t end = i;
            while (end < n && std::strchr("0123456789+-.eE", t[end]) && t[end] != '\0') ++end;
            if (in_children()) {
                nodes[*node_id()].children.emplace_back(node_index(t.substr(i, end - i)), i);
            } else if (GltfItem* item = data_item(false, i)) {
                item->values[open.back().key] = node_index(t.substr(i, end - i));
            }
            i = end;
            continue;
        }
        ++i;
    }
    if (!nodes.empty()) check_gltf_nodes(t, file, nodes);
    check_gltf_data(t, file, data);
}

/// XML element nesting (Collada, and assimp's other XML formats).
void check_xml(std::string_view t, const std::string& file) {
    int depth = 0;
    const size_t n = t.size();
    auto skip_past = [&](size_t from, std::string_view end) {
        size_t at = t.find(end, from);
        return at == std::string_view::npos ? n : at + end.size();
    };
    for (size_t i = t.find('<'); i < n; i = t.find('<', i)) {
        std::string_view rest = t.substr(i);
        if (rest.starts_with("<!--")) {
            i = skip_past(i + 4, "-->");
        } else if (rest.starts_with("<![CDATA[")) {
            i = skip_past(i + 9, "]]>");
        } else if (rest.starts_with("<?")) {
            i = skip_past(i + 2, "?>");
        } else if (rest.starts_with("<!")) {  // <!DOCTYPE ... [ internal subset ]>
            size_t j = i + 2;
            int brackets = 0;
            while (j < n && !(t[j] == '>' && brackets == 0)) {
                if (t[j] == '[') ++brackets;
                if (t[j] == ']') --brackets;
                ++j;
            }
            i = j + 1;
        } else {
            bool end_tag = rest.starts_with("</");
            size_t j = i + 1;
            char quote = 0;
            for (; j < n; ++j) {  // to the tag's '>', skipping quoted attribute values
                if (quote) {
                    if (t[j] == quote) quote = 0;
                } else if (t[j] == '"' || t[j] == '\'') {
                    quote = t[j];
                } else if (t[j] == '>') {
                    break;
                }
            }
            bool self_closing = j < n && t[j - 1] == '/';
            if (end_tag) {
                depth = std::max(0, depth - 1);
            } else if (!self_closing) {
                if (++depth > max_nesting_depth) {
                    fail_at(t, i, file, too_deep("XML element", max_nesting_depth));
                }
            }
            i = j + 1;
        }
    }
}

/// { } block nesting of text FBX (';' comments) and text DirectX .x ('//' and '#' comments).
void check_braces(std::string_view t, const std::string& file, bool fbx) {
    int depth = 0;
    const size_t n = t.size();
    for (size_t i = 0; i < n; ++i) {
        const char c = t[i];
        bool comment = fbx ? c == ';' : c == '#' || (c == '/' && i + 1 < n && t[i + 1] == '/');
        if (comment) {
            while (i < n && t[i] != '\n') ++i;
        } else if (c == '"') {
            ++i;
            while (i < n && t[i] != '"' && t[i] != '\n') ++i;
        } else if (c == '{') {
            if (++depth > max_nesting_depth) {
                fail_at(t, i, file,
                        too_deep(fbx ? "FBX block" : "DirectX block", max_nesting_depth));
            }
        } else if (c == '}') {
            depth = std::max(0, depth - 1);
        }
    }
}

}  // namespace

void check_model_nesting(const fs::path& path) {
    MappedFile mapped(path);
    std::string_view t = mapped.text();
    const std::string file = path.string();
    if (t.size() >= 20 && t.starts_with("glTF")) {
        // Binary glTF: version 2 holds its JSON in the first chunk (length, "JSON", bytes),
        // version 1 right after the 20-byte header (content length, format 0).
        uint32_t length = le32(t, 12);
        bool json = le32(t, 4) == 1 || t.substr(16, 4) == "JSON";
        if (json) {
            check_json(t.substr(20, std::min<size_t>(length, t.size() - 20)),
                       file + " (JSON chunk)");
        }
        return;
    }
    size_t first = 0;
    if (t.starts_with("\xEF\xBB\xBF")) first = 3;  // UTF-8 byte order mark
    while (first < t.size() && std::strchr(" \t\r\n", t[first]) && t[first] != '\0') ++first;
    if (first == t.size()) return;
    char c = t[first];
    if (c == '{' || c == '[') return check_json(t, file);
    if (c == '<') return check_xml(t, file);
    std::string extension = ascii_lower(path.extension().string());
    if (extension == ".fbx" && !t.starts_with("Kaydara FBX Binary")) {
        return check_braces(t, file, /*fbx=*/true);
    }
    if (t.starts_with("xof ") && t.substr(8, 4) == "txt ") check_braces(t, file, false);
}

}  // namespace illum::io
