// The PLY reader (io/ply.h). The header becomes a list of elements; their counts are checked
// against the file's size before anything is allocated (a lying header must not make us reserve
// terabytes); then the data is read in one pass through a bounded buffer, straight into the
// mesh's arrays, with specialised loops for the layouts that big files use (fixed-size binary
// vertices, binary faces that are a single index list).
#include "io/ply.h"

#include "core/error.h"
#include "core/text.h"
#include "io/file_buffer.h"
#include "io/import_rules.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <optional>
#include <string_view>

namespace illum::io {

namespace {

namespace fs = std::filesystem;

// ---- Scalar types -------------------------------------------------------------------------

enum class Scalar : uint8_t { Int8, Uint8, Int16, Uint16, Int32, Uint32, Float32, Float64 };

constexpr size_t size_of(Scalar t) {
    switch (t) {
        case Scalar::Int8:
        case Scalar::Uint8: return 1;
        case Scalar::Int16:
        case Scalar::Uint16: return 2;
        case Scalar::Int32:
        case Scalar::Uint32:
        case Scalar::Float32: return 4;
        case Scalar::Float64: return 8;
    }
    return 0;
}

constexpr bool is_integer(Scalar t) { return t != Scalar::Float32 && t != Scalar::Float64; }

/// PLY 1.0's names and the sized ones that most writers use today.
std::optional<Scalar> scalar_named(std::string_view name) {
    static constexpr std::pair<std::string_view, Scalar> names[] = {
        {"char", Scalar::Int8},       {"int8", Scalar::Int8},       {"uchar", Scalar::Uint8},
        {"uint8", Scalar::Uint8},     {"short", Scalar::Int16},     {"int16", Scalar::Int16},
        {"ushort", Scalar::Uint16},   {"uint16", Scalar::Uint16},   {"int", Scalar::Int32},
        {"int32", Scalar::Int32},     {"uint", Scalar::Uint32},     {"uint32", Scalar::Uint32},
        {"float", Scalar::Float32},   {"float32", Scalar::Float32}, {"double", Scalar::Float64},
        {"float64", Scalar::Float64},
    };
    for (const auto& [n, t] : names) {
        if (n == name) return t;
    }
    return std::nullopt;
}

// Binary values: copied out (the data has no alignment), byte-swapped when the file's byte
// order is not the machine's.
template <class T, bool Swap>
T load(const char* p) {
    static_assert(sizeof(T) == 1 || sizeof(T) == 2 || sizeof(T) == 4 || sizeof(T) == 8);
    if constexpr (sizeof(T) == 1) {
        T v;
        std::memcpy(&v, p, 1);
        return v;
    } else {
        using Bits = std::conditional_t<sizeof(T) == 2, uint16_t,
                                        std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>>;
        Bits b;
        std::memcpy(&b, p, sizeof b);
        if constexpr (Swap) {
            if constexpr (sizeof(T) == 2) b = __builtin_bswap16(b);
            if constexpr (sizeof(T) == 4) b = __builtin_bswap32(b);
            if constexpr (sizeof(T) == 8) b = __builtin_bswap64(b);
        }
        return std::bit_cast<T>(b);
    }
}

template <Scalar T>
struct CppType;
template <>
struct CppType<Scalar::Int8> {
    using type = int8_t;
};
template <>
struct CppType<Scalar::Uint8> {
    using type = uint8_t;
};
template <>
struct CppType<Scalar::Int16> {
    using type = int16_t;
};
template <>
struct CppType<Scalar::Uint16> {
    using type = uint16_t;
};
template <>
struct CppType<Scalar::Int32> {
    using type = int32_t;
};
template <>
struct CppType<Scalar::Uint32> {
    using type = uint32_t;
};
template <>
struct CppType<Scalar::Float32> {
    using type = float;
};
template <>
struct CppType<Scalar::Float64> {
    using type = double;
};

template <bool Swap>
double load_number(const char* p, Scalar t) {
    switch (t) {
        case Scalar::Int8: return load<int8_t, Swap>(p);
        case Scalar::Uint8: return load<uint8_t, Swap>(p);
        case Scalar::Int16: return load<int16_t, Swap>(p);
        case Scalar::Uint16: return load<uint16_t, Swap>(p);
        case Scalar::Int32: return load<int32_t, Swap>(p);
        case Scalar::Uint32: return load<uint32_t, Swap>(p);
        case Scalar::Float32: return load<float, Swap>(p);
        case Scalar::Float64: return load<double, Swap>(p);
    }
    return 0.0;
}

/// Integer types only (the header check makes list counts and indices integers).
template <bool Swap>
int64_t load_integer(const char* p, Scalar t) {
    switch (t) {
        case Scalar::Int8: return load<int8_t, Swap>(p);
        case Scalar::Uint8: return load<uint8_t, Swap>(p);
        case Scalar::Int16: return load<int16_t, Swap>(p);
        case Scalar::Uint16: return load<uint16_t, Swap>(p);
        case Scalar::Int32: return load<int32_t, Swap>(p);
        case Scalar::Uint32: return load<uint32_t, Swap>(p);
        default: return 0;
    }
}

// ---- The header ---------------------------------------------------------------------------

enum class Encoding { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct Property {
    std::string name;
    Scalar type = Scalar::Float32;  ///< the value, or each item of a list
    bool is_list = false;
    Scalar count_type = Scalar::Uint8;  ///< lists only
};

struct Element {
    std::string name;
    uint64_t count = 0;
    size_t line = 0;  ///< of its `element` line
    std::vector<Property> properties;

    bool has_lists() const {
        return std::any_of(properties.begin(), properties.end(),
                           [](const Property& p) { return p.is_list; });
    }
    /// Bytes of one binary instance; for elements with lists, with every list empty.
    uint64_t binary_size() const {
        uint64_t size = 0;
        for (const Property& p : properties) size += size_of(p.is_list ? p.count_type : p.type);
        return size;
    }
    /// The fewest bytes one instance can take: in ascii each value is at least one character
    /// and a separator (an empty list is its count, "0").
    uint64_t min_size(Encoding encoding) const {
        return encoding == Encoding::Ascii ? 2 * properties.size() : binary_size();
    }
    int find(std::string_view property) const {
        for (size_t i = 0; i < properties.size(); ++i) {
            if (properties[i].name == property) return static_cast<int>(i);
        }
        return -1;
    }
};

/// Longer lines (ascii data or header) and elements are taken as a broken file, not buffered.
constexpr size_t max_line_bytes = size_t{16} << 20;
/// Binary vertices are read in batches of about this many bytes.
constexpr size_t block_size = size_t{1} << 20;

/// Splits a line at spaces and tabs.
class Words {
public:
    explicit Words(std::string_view line) : m_rest(line) {}
    bool next(std::string_view& word) {
        size_t begin = 0;
        while (begin < m_rest.size() && (m_rest[begin] == ' ' || m_rest[begin] == '\t')) ++begin;
        if (begin == m_rest.size()) return false;
        size_t end = begin;
        while (end < m_rest.size() && m_rest[end] != ' ' && m_rest[end] != '\t') ++end;
        word = m_rest.substr(begin, end - begin);
        m_rest.remove_prefix(end);
        return true;
    }
    bool empty() {
        std::string_view w;
        Words copy = *this;
        return !copy.next(w);
    }

private:
    std::string_view m_rest;
};

bool is_blank(std::string_view line) {
    return line.find_first_not_of(" \t\r") == std::string_view::npos;
}

template <class T>
std::optional<T> parse(std::string_view word) {
    if (!word.empty() && word.front() == '+') word.remove_prefix(1);
    T value{};
    auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
    if (ec != std::errc() || end != word.data() + word.size()) return std::nullopt;
    return value;
}

/// "10 vertices", "1 face", "3 tristrips elements".
std::string count_of(uint64_t count, const std::string& element) {
    if (element == "vertex") return fmt::format("{} {}", count, count == 1 ? "vertex" : "vertices");
    if (element == "face") return fmt::format("{} face{}", count, count == 1 ? "" : "s");
    return fmt::format("{} \"{}\" element{}", count, cut(element), count == 1 ? "" : "s");
}

// The vertex attributes that are read, as slots.
enum Slot { X, Y, Z, NX, NY, NZ, U, V, slot_count };

/// Names of texture coordinates, in the order they are looked for.
constexpr std::pair<std::string_view, std::string_view> uv_names[] = {
    {"s", "t"}, {"u", "v"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};

// ---- The reader ---------------------------------------------------------------------------

class PlyReader {
public:
    PlyReader(std::FILE* file, uint64_t file_size, const std::string& shown)
        : m_shown(shown), m_in(file, "PLY", shown, max_line_bytes, file_size) {}

    PlyMesh read() {
        read_header();
        check_counts();
        for (size_t e = 0; e < m_elements.size(); ++e) {
            const Element& element = m_elements[e];
            if (static_cast<int>(e) == m_vertex_element) {
                read_vertices(element);
            } else if (static_cast<int>(e) == m_face_element) {
                read_faces(element);
            } else {
                skip_element(element);
            }
        }
        finish();
        return std::move(m_out);
    }

private:
    const std::string& m_shown;
    FileBuffer m_in;
    size_t m_line = 0;  // of the last line read (ascii and header)
    Encoding m_encoding = Encoding::Ascii;
    std::vector<Element> m_elements;
    int m_vertex_element = -1, m_face_element = -1;
    uint64_t m_vertex_count = 0;
    std::array<int, slot_count> m_slot_property{};  // property index per slot, -1 = none
    bool m_has_normals = false, m_has_uvs = false;
    int m_index_property = -1;  // of the face element
    bool m_vertices_read = false;
    bool m_faces_before_vertices = false;
    size_t m_short_faces = 0;  // fewer than 3 indices
    size_t m_zero_normals = 0;
    size_t m_lines_with_extra_values = 0, m_first_line_with_extra_values = 0;
    bool m_reserved_for_polygons = false;
    PlyMesh m_out;

    // -- Messages

    template <class... Args>
    [[noreturn]] void fail(fmt::format_string<Args...> format, Args&&... args) const {
        throw IoError(fmt::format("PLY file \"{}\": {}", m_shown,
                                  fmt::format(format, std::forward<Args>(args)...)));
    }
    /// Errors in the data name the line for ascii files.
    template <class... Args>
    [[noreturn]] void fail_at_line(fmt::format_string<Args...> format, Args&&... args) const {
        throw IoError(fmt::format("PLY file \"{}\": line {}: {}", m_shown, m_line,
                                  fmt::format(format, std::forward<Args>(args)...)));
    }
    template <class... Args>
    [[noreturn]] void fail_in_data(fmt::format_string<Args...> format, Args&&... args) const {
        if (m_encoding == Encoding::Ascii) {
            fail_at_line(format, std::forward<Args>(args)...);
        }
        fail(format, std::forward<Args>(args)...);
    }
    [[noreturn]] void truncated(const Element& e, uint64_t index) const {
        if (m_encoding == Encoding::Ascii) {
            fail("the file ends after line {}, in {} {} of {} (truncated?)", m_line, e.name, index,
                 e.count);
        }
        fail("the file ends in {} {} of {} (truncated?)", e.name, index, e.count);
    }

    // -- Header

    bool header_line(std::string_view& line) {
        if (!m_in.next_line(line)) return false;
        ++m_line;
        return true;
    }

    void read_header() {
        std::string_view line;
        if (!header_line(line)) fail("not a PLY file (it is empty)");
        while (!line.empty() && (line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
        if (line != "ply") fail("not a PLY file (it does not begin with a line \"ply\")");
        bool have_format = false;
        constexpr int max_unknown_header_lines = 16;
        int unknown_lines = 0;
        for (;;) {
            if (!header_line(line)) fail("the header has no end_header line");
            Words words(line);
            std::string_view keyword;
            if (!words.next(keyword)) continue;  // blank
            if (keyword == "comment" || keyword == "obj_info") continue;
            if (keyword == "end_header") break;
            if (keyword == "format") {
                std::string_view encoding, version;
                if (!words.next(encoding) || !words.next(version) || !words.empty()) {
                    fail_at_line(
                        "expected \"format <ascii|binary_little_endian|binary_big_endian> "
                        "1.0\"");
                }
                if (encoding == "ascii") {
                    m_encoding = Encoding::Ascii;
                } else if (encoding == "binary_little_endian") {
                    m_encoding = Encoding::BinaryLittleEndian;
                } else if (encoding == "binary_big_endian") {
                    m_encoding = Encoding::BinaryBigEndian;
                } else {
                    fail_at_line(
                        "unknown format \"{}\"; expected ascii, binary_little_endian "
                        "or binary_big_endian",
                        cut(encoding));
                }
                if (version != "1.0" && version != "1") {
                    fail_at_line("unsupported PLY version \"{}\"; this reader knows 1.0",
                                 cut(version));
                }
                m_out.format = fmt::format("PLY {} 1.0", encoding);
                have_format = true;
            } else if (keyword == "element") {
                std::string_view name, count;
                if (!words.next(name) || !words.next(count) || !words.empty()) {
                    fail_at_line("expected \"element <name> <count>\"");
                }
                auto n = parse<uint64_t>(count);
                if (!n)
                    fail_at_line("element \"{}\": \"{}\" is not a count", cut(name), cut(count));
                Element e;
                e.name = cut(name);  // only ever quoted in messages, compared with short names
                e.count = *n;
                e.line = m_line;
                m_elements.push_back(std::move(e));
            } else if (keyword == "property") {
                if (m_elements.empty()) fail_at_line("a property before any element");
                m_elements.back().properties.push_back(read_property(words));
            } else {
                // Some writers put a bare line of text in the header (Blender 2.47: "Created by
                // Blender3D..."); other readers pass over it, so this one does too. Many such
                // lines are binary data after a missing end_header, not a header.
                if (++unknown_lines > max_unknown_header_lines) {
                    fail_at_line(
                        "more than {} header lines are not PLY keywords: the header "
                        "has no end_header line, or this is not a PLY file",
                        max_unknown_header_lines);
                }
                m_out.warnings.push_back(
                    fmt::format("header line {} (\"{}\") is not a PLY keyword; it is ignored",
                                m_line, cut(line, 60)));
            }
        }
        if (!have_format) fail("the header has no format line");
        choose_elements();
    }

    Property read_property(Words& words) {
        Property p;
        std::string_view type, name;
        if (!words.next(type)) fail_at_line("expected \"property <type> <name>\"");
        auto scalar = [&](std::string_view t) {
            auto s = scalar_named(t);
            if (!s) {
                fail_at_line(
                    "unknown property type \"{}\"; expected one of char uchar short "
                    "ushort int uint float double int8 uint8 int16 uint16 int32 uint32 "
                    "float32 float64",
                    cut(t));
            }
            return *s;
        };
        if (type == "list") {
            std::string_view count_type, item_type;
            if (!words.next(count_type) || !words.next(item_type) || !words.next(name) ||
                !words.empty()) {
                fail_at_line("expected \"property list <count type> <item type> <name>\"");
            }
            p.is_list = true;
            p.count_type = scalar(count_type);
            p.type = scalar(item_type);
            if (!is_integer(p.count_type)) {
                fail_at_line("list \"{}\" has count type {}; a count must be an integer type",
                             cut(name), count_type);
            }
        } else {
            if (!words.next(name) || !words.empty()) {
                fail_at_line("expected \"property <type> <name>\"");
            }
            p.type = scalar(type);
        }
        p.name = cut(name);  // as element names
        return p;
    }

    /// Which element holds the vertices and which the faces, and where their values are.
    void choose_elements() {
        for (size_t e = 0; e < m_elements.size(); ++e) {
            const std::string& name = m_elements[e].name;
            if (name != "vertex" && name != "face") {
                if (name == "tristrips") {
                    m_out.warnings.push_back(fmt::format(
                        "element \"tristrips\" (line {}) is skipped: triangle strips are not "
                        "read",
                        m_elements[e].line));
                }
                continue;
            }
            int& chosen = name == "vertex" ? m_vertex_element : m_face_element;
            if (chosen >= 0) {
                m_out.warnings.push_back(fmt::format("a second \"{}\" element (line {}) is skipped",
                                                     cut(name), m_elements[e].line));
                continue;
            }
            chosen = static_cast<int>(e);
        }
        if (m_vertex_element < 0) fail("the header declares no \"vertex\" element");
        const Element& vertex = m_elements[static_cast<size_t>(m_vertex_element)];
        m_vertex_count = vertex.count;
        if (m_vertex_count > std::numeric_limits<uint32_t>::max()) {
            fail("{}: more than 2^32 - 1, the most that 32-bit indices can address",
                 count_of(m_vertex_count, "vertex"));
        }
        constexpr std::string_view slot_names[] = {"x", "y", "z", "nx", "ny", "nz"};
        m_slot_property.fill(-1);
        for (int s = X; s <= NZ; ++s) m_slot_property[s] = vertex.find(slot_names[s]);
        for (int s = X; s <= Z; ++s) {
            if (m_slot_property[s] < 0) {
                fail("the vertex element (line {}) has no property \"{}\"", vertex.line,
                     slot_names[s]);
            }
        }
        int normal_parts = 0;
        for (int s = NX; s <= NZ; ++s) normal_parts += m_slot_property[s] >= 0;
        m_has_normals = normal_parts == 3;
        if (normal_parts > 0 && normal_parts < 3) {
            m_out.warnings.push_back(
                "the vertex element has only some of nx, ny, nz: its normals are not read");
            for (int s = NX; s <= NZ; ++s) m_slot_property[s] = -1;
        }
        for (const auto& [u, v] : uv_names) {
            int iu = vertex.find(u), iv = vertex.find(v);
            if (iu >= 0 && iv >= 0) {
                m_slot_property[U] = iu;
                m_slot_property[V] = iv;
                m_has_uvs = true;
                break;
            }
        }
        for (int s = 0; s < slot_count; ++s) {
            int p = m_slot_property[s];
            if (p >= 0 && vertex.properties[static_cast<size_t>(p)].is_list) {
                fail("vertex property \"{}\" is a list, not a number",
                     cut(vertex.properties[static_cast<size_t>(p)].name));
            }
        }

        if (m_face_element < 0) return;
        const Element& face = m_elements[static_cast<size_t>(m_face_element)];
        m_index_property = face.find("vertex_indices");
        if (m_index_property < 0) m_index_property = face.find("vertex_index");
        if (m_index_property < 0) {
            fail(
                "the face element (line {}) has no list \"vertex_indices\" (or "
                "\"vertex_index\")",
                face.line);
        }
        const Property& indices = face.properties[static_cast<size_t>(m_index_property)];
        if (!indices.is_list) {
            fail("face property \"{}\" is a single number, not a list", cut(indices.name));
        }
        if (!is_integer(indices.type)) {
            fail("face property \"{}\" holds {} values; vertex indices must be integers",
                 cut(indices.name), indices.type == Scalar::Float32 ? "float" : "double");
        }
        m_faces_before_vertices = m_face_element < m_vertex_element;
    }

    /// A header that promises more than the file holds is rejected before anything is
    /// allocated for it.
    void check_counts() {
        const uint64_t data = m_in.remaining();
        // In ascii the last value needs no separator after it.
        const uint64_t budget = data + (m_encoding == Encoding::Ascii ? 1 : 0);
        uint64_t needed = 0;  // <= budget
        for (const Element& e : m_elements) {
            uint64_t size = e.min_size(m_encoding);
            if (size == 0) continue;
            uint64_t left = budget - needed;
            if (e.count > left / size) {
                fail(
                    "the header declares {} (line {}) of at least {} bytes each, but only {} "
                    "bytes of data follow the header{}",
                    count_of(e.count, e.name), e.line, size, data,
                    needed > 0 ? fmt::format(", {} of them for the elements before", needed)
                               : std::string());
            }
            needed += e.count * size;
        }
    }

    // -- Vertices

    void read_vertices(const Element& e) {
        scene::Mesh& mesh = m_out.mesh;
        const size_t n = static_cast<size_t>(e.count);
        mesh.positions.resize(n);
        if (m_has_normals) mesh.normals.resize(n);
        if (m_has_uvs) mesh.uvs.resize(n);
        if (m_encoding == Encoding::Ascii) {
            read_ascii_vertices(e);
        } else if (!e.has_lists()) {
            bool all_float = true;
            for (int p : m_slot_property) {
                if (p >= 0)
                    all_float &= e.properties[static_cast<size_t>(p)].type == Scalar::Float32;
            }
            bool swap = (m_encoding == Encoding::BinaryBigEndian) ==
                        (std::endian::native == std::endian::little);
            if (all_float) {
                swap ? read_fixed_vertices<true, true>(e) : read_fixed_vertices<false, true>(e);
            } else {
                swap ? read_fixed_vertices<true, false>(e) : read_fixed_vertices<false, false>(e);
            }
        } else {
            m_encoding == Encoding::BinaryBigEndian ? read_listed_vertices<true>(e)
                                                    : read_listed_vertices<false>(e);
        }
        m_vertices_read = true;
    }

    /// Checks and stores vertex v from its slots' values.
    void store_vertex(size_t v, const std::array<float, slot_count>& value) {
        scene::Mesh& mesh = m_out.mesh;
        Vec3 p(value[X], value[Y], value[Z]);
        if (!is_finite(p)) {
            fail_in_data("vertex {} has a non-finite position ({}, {}, {})", v, p.x, p.y, p.z);
        }
        mesh.positions[v] = p;
        if (m_has_normals) {
            Vec3 nrm(value[NX], value[NY], value[NZ]);
            if (!is_finite(nrm)) {
                fail_in_data("vertex {} has a non-finite normal ({}, {}, {})", v, nrm.x, nrm.y,
                             nrm.z);
            }
            m_zero_normals += nrm == Vec3(0.0f);
            mesh.normals[v] = nrm;
        }
        if (m_has_uvs) {
            Vec2 uv(value[U], value[V]);
            if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) {
                fail_in_data("vertex {} has a non-finite texture coordinate ({}, {})", v, uv.x,
                             uv.y);
            }
            mesh.uvs[v] = uv;
        }
    }

    /// Binary vertices without lists: a fixed stride, read a block of vertices at a time. With
    /// every attribute a float (what scanners and exporters write) each value is one load.
    template <bool Swap, bool AllFloat>
    void read_fixed_vertices(const Element& e) {
        const size_t stride = static_cast<size_t>(e.binary_size());
        std::array<size_t, slot_count> offset{};
        std::array<Scalar, slot_count> type{};
        std::array<int, slot_count> used{};
        {
            std::vector<size_t> property_offset;
            size_t at = 0;
            for (const Property& p : e.properties) {
                property_offset.push_back(at);
                at += size_of(p.type);
            }
            for (int s = 0; s < slot_count; ++s) {
                int p = m_slot_property[s];
                used[s] = p >= 0;
                if (p < 0) continue;
                offset[s] = property_offset[static_cast<size_t>(p)];
                type[s] = e.properties[static_cast<size_t>(p)].type;
            }
        }
        const int slots = m_has_uvs ? slot_count : m_has_normals ? NZ + 1 : Z + 1;
        auto value_at = [&](const char* p, int s) -> float {
            if constexpr (AllFloat) {
                return load<float, Swap>(p + offset[s]);
            } else {
                return static_cast<float>(load_number<Swap>(p + offset[s], type[s]));
            }
        };
        const size_t per_block = std::max<size_t>(1, block_size / stride);
        scene::Mesh& mesh = m_out.mesh;
        const size_t n = static_cast<size_t>(e.count);
        for (size_t done = 0; done < n;) {
            size_t batch = std::min(per_block, n - done);
            if (!m_in.ensure(batch * stride)) truncated(e, done + m_in.available() / stride);
            const char* p = m_in.pos();
            if (slots == Z + 1) {
                // Positions only: the common case of scans without normals, kept tight.
                for (size_t i = 0; i < batch; ++i, p += stride) {
                    Vec3 v(value_at(p, X), value_at(p, Y), value_at(p, Z));
                    if (!is_finite(v)) {
                        fail("vertex {} has a non-finite position ({}, {}, {})", done + i, v.x, v.y,
                             v.z);
                    }
                    mesh.positions[done + i] = v;
                }
            } else {
                std::array<float, slot_count> value{};
                for (size_t i = 0; i < batch; ++i, p += stride) {
                    for (int s = 0; s < slots; ++s) {
                        if (used[s]) value[s] = value_at(p, s);
                    }
                    store_vertex(done + i, value);
                }
            }
            m_in.advance(batch * stride);
            done += batch;
        }
    }

    /// Binary vertices with list properties (rare): one value at a time.
    template <bool Swap>
    void read_listed_vertices(const Element& e) {
        std::vector<int> slot_of_property(e.properties.size(), -1);
        for (int s = 0; s < slot_count; ++s) {
            if (m_slot_property[s] >= 0)
                slot_of_property[static_cast<size_t>(m_slot_property[s])] = s;
        }
        std::array<float, slot_count> value{};
        for (uint64_t v = 0; v < e.count; ++v) {
            for (size_t i = 0; i < e.properties.size(); ++i) {
                const Property& p = e.properties[i];
                if (p.is_list) {
                    skip_binary_list<Swap>(p, e, v);
                    continue;
                }
                size_t size = size_of(p.type);
                if (!m_in.ensure(size)) truncated(e, v);
                if (slot_of_property[i] >= 0) {
                    value[static_cast<size_t>(slot_of_property[i])] =
                        static_cast<float>(load_number<Swap>(m_in.pos(), p.type));
                }
                m_in.advance(size);
            }
            store_vertex(static_cast<size_t>(v), value);
        }
    }

    void read_ascii_vertices(const Element& e) {
        std::vector<int> slot_of_property(e.properties.size(), -1);
        for (int s = 0; s < slot_count; ++s) {
            if (m_slot_property[s] >= 0)
                slot_of_property[static_cast<size_t>(m_slot_property[s])] = s;
        }
        std::array<float, slot_count> value{};
        std::string_view line, word;
        for (uint64_t v = 0; v < e.count; ++v) {
            if (!next_data_line(line)) truncated(e, v);
            Words words(line);
            for (size_t i = 0; i < e.properties.size(); ++i) {
                const Property& p = e.properties[i];
                if (p.is_list) {
                    skip_ascii_list(words, p, e, v);
                    continue;
                }
                if (!words.next(word)) missing_value(e, v, p);
                if (slot_of_property[i] >= 0) {
                    value[static_cast<size_t>(slot_of_property[i])] = ascii_number(word, p, e, v);
                }
            }
            note_extra_values(words);
            store_vertex(static_cast<size_t>(v), value);
        }
    }

    // -- Faces

    /// Triangles go into the mesh through here: degenerate ones are dropped and counted (when
    /// the faces come first, after the vertices are read).
    void add_triangle(uint32_t a, uint32_t b, uint32_t c) {
        if (m_vertices_read) {
            const auto& pos = m_out.mesh.positions;
            if (rules::is_degenerate(pos[a], pos[b], pos[c])) {
                ++m_out.degenerate_triangles;
                return;
            }
        }
        auto& indices = m_out.mesh.indices;
        indices.push_back(a);
        indices.push_back(b);
        indices.push_back(c);
    }

    uint32_t checked_index(int64_t index, uint64_t face) const {
        // Negative indices wrap to huge ones: one comparison for both.
        if (static_cast<uint64_t>(index) >= m_vertex_count) [[unlikely]] {
            index_out_of_range(index, face);
        }
        return static_cast<uint32_t>(index);
    }
    [[noreturn, gnu::noinline, gnu::cold]] void index_out_of_range(int64_t index,
                                                                   uint64_t face) const {
        fail_in_data("face {} uses vertex {}, but the file has {}", face, index,
                     count_of(m_vertex_count, "vertex"));
    }

    uint64_t checked_count(int64_t count, const Element& e, uint64_t index,
                           const Property& p) const {
        if (count < 0)
            fail_in_data("{} {}: list \"{}\" has {} items", cut(e.name), index, cut(p.name), count);
        return static_cast<uint64_t>(count);
    }

    /// Room for the triangles of the faces still to come, assuming they are like this one
    /// (n corners), but no more than the rest of the file can hold: exact for files of
    /// triangles only or quads only, and never more than the file's size allows.
    void reserve_triangles(uint64_t faces_left, uint64_t corners, uint64_t min_face_bytes,
                           uint64_t bytes_per_index) {
        if (corners < 3) return;
        uint64_t by_count = faces_left * (corners - 2);
        uint64_t by_size = m_in.remaining() /
                           std::max<uint64_t>(1, min_face_bytes + (corners - 3) * bytes_per_index);
        auto& indices = m_out.mesh.indices;
        indices.reserve(indices.size() + 3 * static_cast<size_t>(std::min(by_count, by_size) + 1));
    }

    /// A polygon's corners arrive one at a time; it is cut into the fan (0, i, i + 1).
    struct Fan {
        uint32_t first = 0, previous = 0;
        uint64_t corners = 0;
    };
    void add_corner(Fan& fan, uint32_t index) {
        if (fan.corners == 0) {
            fan.first = index;
        } else if (fan.corners >= 2) {
            add_triangle(fan.first, fan.previous, index);
        }
        fan.previous = index;
        ++fan.corners;
    }
    void end_polygon(const Fan& fan) { m_short_faces += fan.corners < 3; }

    void read_faces(const Element& e) {
        const Property& list = e.properties[static_cast<size_t>(m_index_property)];
        const uint64_t min_face_bytes = m_encoding == Encoding::Ascii
                                            ? e.min_size(m_encoding) + 6
                                            : e.binary_size() + 3 * size_of(list.type);
        reserve_triangles(e.count, 3, min_face_bytes, size_of(list.type));
        if (m_encoding == Encoding::Ascii) {
            read_ascii_faces(e, min_face_bytes);
        } else if (m_encoding == Encoding::BinaryBigEndian) {
            read_binary_faces<true>(e, min_face_bytes);
        } else {
            read_binary_faces<false>(e, min_face_bytes);
        }
    }

    template <bool Swap>
    void read_binary_faces(const Element& e, uint64_t min_face_bytes) {
        const Property& list = e.properties[static_cast<size_t>(m_index_property)];
        if (e.properties.size() == 1) {
            // The layout of nearly every file: the index list alone, counts uchar or int,
            // indices int or uint.
            using S = Scalar;
            auto fast = [&]<S C>(std::integral_constant<S, C>) {
                if (list.type == S::Int32)
                    return read_list_faces<C, S::Int32, Swap>(e, min_face_bytes);
                if (list.type == S::Uint32)
                    return read_list_faces<C, S::Uint32, Swap>(e, min_face_bytes);
                read_any_binary_faces<Swap>(e, min_face_bytes);
            };
            switch (list.count_type) {
                case S::Uint8: return fast(std::integral_constant<S, S::Uint8>());
                case S::Int8: return fast(std::integral_constant<S, S::Int8>());
                case S::Uint16: return fast(std::integral_constant<S, S::Uint16>());
                case S::Int16: return fast(std::integral_constant<S, S::Int16>());
                case S::Int32: return fast(std::integral_constant<S, S::Int32>());
                case S::Uint32: return fast(std::integral_constant<S, S::Uint32>());
                default: break;
            }
        }
        read_any_binary_faces<Swap>(e, min_face_bytes);
    }

    /// Faces that are a count of type C and indices of type I: triangles take one load each.
    template <Scalar C, Scalar I, bool Swap>
    void read_list_faces(const Element& e, uint64_t min_face_bytes) {
        using Count = typename CppType<C>::type;
        using Index = typename CppType<I>::type;
        constexpr size_t cs = sizeof(Count), is = sizeof(Index), triangle = cs + 3 * is;
        const Property& list = e.properties[static_cast<size_t>(m_index_property)];
        for (uint64_t f = 0; f < e.count; ++f) {
            if (m_in.ensure(triangle)) {
                const char* p = m_in.pos();
                if (load<Count, Swap>(p) == 3) {
                    uint32_t a = checked_index(load<Index, Swap>(p + cs), f);
                    uint32_t b = checked_index(load<Index, Swap>(p + cs + is), f);
                    uint32_t c = checked_index(load<Index, Swap>(p + cs + 2 * is), f);
                    m_in.advance(triangle);
                    add_triangle(a, b, c);
                    continue;
                }
            }
            if (!m_in.ensure(cs)) truncated(e, f);
            uint64_t n = checked_count(load<Count, Swap>(m_in.pos()), e, f, list);
            m_in.advance(cs);
            read_binary_polygon<Swap>(e, f, n, list.type, min_face_bytes);
        }
    }

    template <bool Swap>
    void read_binary_polygon(const Element& e, uint64_t f, uint64_t n, Scalar index_type,
                             uint64_t min_face_bytes) {
        if (n > 3 && !m_reserved_for_polygons) {
            m_reserved_for_polygons = true;
            reserve_triangles(e.count - f, n, min_face_bytes, size_of(index_type));
        }
        const size_t is = size_of(index_type);
        Fan fan;
        for (uint64_t k = 0; k < n; ++k) {
            if (!m_in.ensure(is)) truncated(e, f);
            add_corner(fan, checked_index(load_integer<Swap>(m_in.pos(), index_type), f));
            m_in.advance(is);
        }
        end_polygon(fan);
    }

    /// Any other binary face layout: property by property.
    template <bool Swap>
    void read_any_binary_faces(const Element& e, uint64_t min_face_bytes) {
        for (uint64_t f = 0; f < e.count; ++f) {
            for (size_t i = 0; i < e.properties.size(); ++i) {
                const Property& p = e.properties[i];
                if (static_cast<int>(i) == m_index_property) {
                    if (!m_in.ensure(size_of(p.count_type))) truncated(e, f);
                    uint64_t n =
                        checked_count(load_integer<Swap>(m_in.pos(), p.count_type), e, f, p);
                    m_in.advance(size_of(p.count_type));
                    read_binary_polygon<Swap>(e, f, n, p.type, min_face_bytes);
                } else if (p.is_list) {
                    skip_binary_list<Swap>(p, e, f);
                } else if (!m_in.skip(size_of(p.type))) {
                    truncated(e, f);
                }
            }
        }
    }

    void read_ascii_faces(const Element& e, uint64_t min_face_bytes) {
        std::string_view line, word;
        for (uint64_t f = 0; f < e.count; ++f) {
            if (!next_data_line(line)) truncated(e, f);
            Words words(line);
            for (size_t i = 0; i < e.properties.size(); ++i) {
                const Property& p = e.properties[i];
                if (static_cast<int>(i) != m_index_property) {
                    if (p.is_list) {
                        skip_ascii_list(words, p, e, f);
                    } else if (!words.next(word)) {
                        missing_value(e, f, p);
                    }
                    continue;
                }
                uint64_t n = ascii_count(words, p, e, f);
                if (n > 3 && !m_reserved_for_polygons) {
                    m_reserved_for_polygons = true;
                    reserve_triangles(e.count - f, n, min_face_bytes, 2);
                }
                Fan fan;
                for (uint64_t k = 0; k < n; ++k) {
                    if (!words.next(word)) missing_value(e, f, p);
                    auto index = parse<int64_t>(word);
                    if (!index) fail_at_line("face {}: \"{}\" is not a vertex index", f, cut(word));
                    add_corner(fan, checked_index(*index, f));
                }
                end_polygon(fan);
            }
            note_extra_values(words);
        }
    }

    // -- Other elements and values

    void skip_element(const Element& e) {
        if (m_encoding == Encoding::Ascii) {
            if (e.properties.empty()) return;  // instances without values take no line
            std::string_view line;
            for (uint64_t i = 0; i < e.count; ++i) {
                if (!next_data_line(line)) truncated(e, i);
            }
            return;
        }
        if (!e.has_lists()) {
            uint64_t size = e.binary_size();
            if (!m_in.skip(e.count * size))
                truncated(e, m_in.remaining() / std::max<uint64_t>(1, size));
            return;
        }
        bool swap = m_encoding == Encoding::BinaryBigEndian;
        for (uint64_t i = 0; i < e.count; ++i) {
            for (const Property& p : e.properties) {
                if (!p.is_list) {
                    if (!m_in.skip(size_of(p.type))) truncated(e, i);
                } else {
                    swap ? skip_binary_list<true>(p, e, i) : skip_binary_list<false>(p, e, i);
                }
            }
        }
    }

    template <bool Swap>
    void skip_binary_list(const Property& p, const Element& e, uint64_t index) {
        if (!m_in.ensure(size_of(p.count_type))) truncated(e, index);
        uint64_t n = checked_count(load_integer<Swap>(m_in.pos(), p.count_type), e, index, p);
        m_in.advance(size_of(p.count_type));
        if (!m_in.skip(n * size_of(p.type))) truncated(e, index);
    }

    /// The next line that is not blank, counting lines.
    bool next_data_line(std::string_view& line) {
        while (m_in.next_line(line)) {
            ++m_line;
            if (!is_blank(line)) return true;
        }
        return false;
    }

    [[noreturn]] void missing_value(const Element& e, uint64_t index, const Property& p) const {
        fail_at_line("{} {} ends before its property \"{}\"", cut(e.name), index, cut(p.name));
    }

    float ascii_number(std::string_view word, const Property& p, const Element& e,
                       uint64_t index) const {
        std::optional<double> value;
        if (p.type == Scalar::Float32) {
            if (auto f = parse<float>(word)) value = *f;
        } else if (p.type == Scalar::Float64) {
            value = parse<double>(word);
        } else if (auto i = parse<int64_t>(word)) {
            value = static_cast<double>(*i);
        }
        if (!value) {
            fail_at_line("{} {}: \"{}\" is not a{} number (property \"{}\")", cut(e.name), index,
                         cut(word), is_integer(p.type) ? "n integer" : "", cut(p.name));
        }
        return static_cast<float>(*value);
    }

    uint64_t ascii_count(Words& words, const Property& p, const Element& e, uint64_t index) const {
        std::string_view word;
        if (!words.next(word)) missing_value(e, index, p);
        auto n = parse<int64_t>(word);
        if (!n)
            fail_at_line("{} {}: \"{}\" is not a count (list \"{}\")", cut(e.name), index,
                         cut(word), cut(p.name));
        return checked_count(*n, e, index, p);
    }

    void skip_ascii_list(Words& words, const Property& p, const Element& e, uint64_t index) {
        uint64_t n = ascii_count(words, p, e, index);
        std::string_view word;
        for (uint64_t k = 0; k < n; ++k) {
            if (!words.next(word)) missing_value(e, index, p);
        }
    }

    void note_extra_values(Words& words) {
        if (words.empty()) return;
        if (m_lines_with_extra_values++ == 0) m_first_line_with_extra_values = m_line;
    }

    // -- The end

    void finish() {
        scene::Mesh& mesh = m_out.mesh;
        if (m_faces_before_vertices && m_vertices_read) drop_degenerate_triangles();
        if (m_encoding == Encoding::Ascii) {
            std::string_view line;
            if (next_data_line(line)) {
                m_out.warnings.push_back(fmt::format(
                    "the data goes on after the last element (line {} and on); it is ignored",
                    m_line));
            }
        } else if (uint64_t extra = m_in.remaining(); extra > 0) {
            m_out.warnings.push_back(fmt::format("{} byte{} after the last element {} ignored",
                                                 extra, extra == 1 ? "" : "s",
                                                 extra == 1 ? "is" : "are"));
        }
        if (m_lines_with_extra_values > 0) {
            m_out.warnings.push_back(fmt::format(
                "{} line{} (the first: line {}) {} more values than the header declares; the "
                "extra values are ignored",
                m_lines_with_extra_values, m_lines_with_extra_values == 1 ? "" : "s",
                m_first_line_with_extra_values, m_lines_with_extra_values == 1 ? "has" : "have"));
        }
        if (m_short_faces > 0) {
            m_out.warnings.push_back(fmt::format("{} face{} with fewer than 3 vertices {} dropped",
                                                 m_short_faces, m_short_faces == 1 ? "" : "s",
                                                 m_short_faces == 1 ? "was" : "were"));
        }
        if (m_zero_normals > 0) {
            m_out.warnings.push_back(fmt::format("{} {} a zero normal",
                                                 count_of(m_zero_normals, "vertex"),
                                                 m_zero_normals == 1 ? "has" : "have"));
        }
        if (mesh.indices.empty()) {
            std::string why;
            if (m_out.degenerate_triangles > 0) {
                why = fmt::format(" ({} degenerate triangle{} dropped)", m_out.degenerate_triangles,
                                  m_out.degenerate_triangles == 1 ? "" : "s");
            } else if (m_face_element < 0) {
                why = " (it has no face element: a point cloud?)";
            }
            throw IoError(fmt::format("mesh file \"{}\" has no triangles{}", m_shown, why));
        }
    }

    /// For files whose faces come before their vertices: the degenerate test, afterwards.
    void drop_degenerate_triangles() {
        scene::Mesh& mesh = m_out.mesh;
        size_t kept = 0;
        for (size_t t = 0; t < mesh.indices.size(); t += 3) {
            uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
            if (rules::is_degenerate(mesh.positions[a], mesh.positions[b], mesh.positions[c])) {
                ++m_out.degenerate_triangles;
                continue;
            }
            mesh.indices[kept++] = a;
            mesh.indices[kept++] = b;
            mesh.indices[kept++] = c;
        }
        mesh.indices.resize(kept);
    }
};

}  // namespace

PlyMesh read_ply(const std::filesystem::path& path) {
    const std::string shown = path.string();
    rules::File file = rules::open_mesh_file(path);
    std::error_code ec;
    uint64_t size = fs::file_size(path, ec);
    if (ec) throw IoError(fmt::format("cannot read mesh file \"{}\": {}", shown, ec.message()));
    try {
        return PlyReader(file.get(), size, shown).read();
    } catch (const std::bad_alloc&) {
        throw IoError(fmt::format("PLY file \"{}\": not enough memory to read it", shown));
    }
}

}  // namespace illum::io
