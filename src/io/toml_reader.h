// A typed reader of TOML tables with deferred diagnostics, in the spirit of pbrt-v4's
// ParameterDictionary and Mitsuba 3's Properties. Each value is checked where it is read, and
// each problem becomes a Diagnostic (file:line:column, the key, the source line); all of them
// are thrown together at the end, so a user fixes a file in one round. A table's reader
// records every key it asks for; the keys nobody asked for are the unknown ones, reported
// with a "did you mean" among those asked for. So the keys a table allows are the keys its
// parser reads, and no list of them is kept beside the code.
#pragma once

#include "core/color.h"
#include "core/enum_names.h"
#include "core/error.h"
#include "core/math.h"

#include <toml++/toml.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace illum::io {

using Names = std::span<const std::string_view>;

/// Optimal-string-alignment distance: Levenshtein plus adjacent transpositions, so that the
/// common typo "raidus" is one edit from "radius".
size_t edit_distance(std::string_view a, std::string_view b);
/// " (did you mean \"X\"?)" for the candidate closest to `word` when it is a plausible typo,
/// else empty.
std::string did_you_mean(std::string_view word, Names candidates);
/// "a, b, c".
std::string join_names(Names names);
/// "a table", "an integer", ...: what a message says a node is.
std::string type_name(const toml::node& n);
/// A number as the user would have written it: "120", "0.5", "nan", "-inf".
std::string format_number(const toml::node& n);
/// A TOML key as it would be written in a dotted path: bare when it can be, quoted otherwise.
std::string key_text(std::string_view key);
/// "prefix.key" (the key as key_text writes it).
std::string path_of(std::string_view prefix, std::string_view key);
/// Position of a node in file order, for keeping tables in the order they were written
/// (toml++ keeps a table's keys sorted by name).
std::pair<uint32_t, uint32_t> file_order(const toml::node& n);

/// An allowed interval for a number; either end may be open or absent (infinite).
struct Range {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool lo_open = false;
    bool hi_open = false;

    static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
    static Range open(double lo, double hi) { return {lo, hi, true, true}; }
    static Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }
    static Range above(double lo) {
        return {lo, std::numeric_limits<double>::infinity(), true, true};
    }
    static Range any() { return {}; }

    bool contains(double x) const {
        bool lo_ok = lo_open ? x > lo : x >= lo;
        bool hi_ok = hi_open ? x < hi : x <= hi;
        return lo_ok && hi_ok;
    }
    /// "[0, 128]", "(0, 180)", "> 0", ">= 1".
    std::string to_string() const;
};

/// Which vectors a key accepts beyond "finite".
enum class VecRule { Any, NonZero, NoZeroComponent };

/// The keys that each kind of table was asked for, in the order they were first asked, by
/// kind ("camera", "light", "material.texture", ...; "" for the top level) in the order the
/// kinds were first read.
using KeyLog = std::vector<std::pair<std::string, std::vector<std::string>>>;

class TomlReader {
public:
    /// `text` is kept (as lines) for the source lines of messages; `file` names it in them.
    TomlReader(std::string_view text, std::string file);

    class Table;

    // ---- diagnostics ----------------------------------------------------------------------

    void error(const toml::source_region& where, std::string message);
    void warning(const toml::source_region& where, std::string message);
    /// Diagnostics made elsewhere (with no place in the text).
    void error(Diagnostic d) { m_errors.push_back(std::move(d)); }
    void warning(Diagnostic d) { m_warnings.push_back(std::move(d)); }
    bool has_errors() const { return !m_errors.empty(); }
    /// Where `n` is, as messages name it.
    SourceLoc loc_of(const toml::node& n) const;
    const std::string& file() const { return m_file; }
    /// Nodes parsed from a TOML "file" named `source_id` (a value set from outside the text,
    /// such as a command-line override) are reported as from `origin`, with `line` as the
    /// source line and no line number.
    void add_source(std::string source_id, std::string origin, std::string line);
    /// Throws InputError with every error, in the file's order (sections may be read in
    /// another); appends the warnings, in the file's order, to `warnings` when it is given.
    void finish(std::vector<Diagnostic>* warnings);
    /// While set, every table's asked-for keys are added to `log`.
    void record_keys(KeyLog* log) { m_key_log = log; }

    // ---- values ---------------------------------------------------------------------------
    // Each read_* reads `key` of `t` into `out` when it is present and returns false (leaving
    // `out` as it was, an error reported) when the value is wrong. An absent key is not an
    // error: `out` keeps its default.

    /// A finite number that fits a float, from an integer or a float node.
    std::optional<double> number(const toml::node& n, const std::string& path);
    std::optional<double> number_in(const toml::node& n, const std::string& path,
                                    const Range& range);
    /// Exactly `count` numbers, or with `allow_scalar` one number for all of them.
    bool read_numbers(const toml::node& n, const std::string& path, size_t count, bool allow_scalar,
                      float* out, const Range& range = Range::any());

    bool read_float(Table& t, std::string_view key, float& out, const Range& range);
    bool read_int(Table& t, std::string_view key, int& out, int64_t lo, int64_t hi);
    bool read_int64(Table& t, std::string_view key, int64_t& out, int64_t lo, int64_t hi);
    bool read_bool(Table& t, std::string_view key, bool& out);
    bool read_string(Table& t, std::string_view key, std::string& out);
    bool read_vec3(Table& t, std::string_view key, Vec3& out, VecRule rule = VecRule::Any,
                   bool allow_scalar = false);
    /// A colour: three numbers, or one number meaning grey. Any finite values, as in OpenGL.
    bool read_color(Table& t, std::string_view key, Color& out);
    /// A colour whose every channel is a fraction in [0, 1] (reflectivity, transmission).
    bool read_unit_color(Table& t, std::string_view key, Color& out);
    /// One of `names`' names.
    template <class E>
    bool read_enum(Table& t, std::string_view key, E& out, std::span<const EnumName<E>> names);
    /// The same with E's own name table.
    template <NamedEnum E>
    bool read_enum(Table& t, std::string_view key, E& out) {
        return read_enum<E>(t, key, out, enum_table<E>());
    }

private:
    Diagnostic make_diagnostic(Severity severity, const toml::source_region& where,
                               std::string message) const;
    /// Reports `t`'s keys that it was not asked for (Table::finish).
    void report_unasked(const Table& t);
    bool enum_error(const toml::node& n, const std::string& path, std::string_view value,
                    const std::vector<std::string_view>& valid, bool not_a_string);

    std::string m_file;
    std::vector<std::string> m_lines;
    std::vector<Diagnostic> m_errors;
    std::vector<Diagnostic> m_warnings;
    struct Source {
        std::string origin;
        std::string line;
    };
    std::map<std::string, Source, std::less<>> m_sources;
    KeyLog* m_key_log = nullptr;
};

/// One TOML table as its section parser reads it: `get` asks for a key and records that it
/// was asked for. When the parser is done with it (finish(), or at the latest the end of its
/// scope), every key of the table that was never asked for is reported as unknown.
class TomlReader::Table {
public:
    /// `prefix` names the table in messages ("light[2]", "material.gold"); `kind` is what
    /// kind of table it is ("light", "material"; "" for the top level, whose unknown keys are
    /// "unknown table" or "unknown key" without a prefix).
    Table(TomlReader& reader, const toml::table& table, std::string prefix, std::string kind);
    /// Normally the end of the parser's scope: the report is made there. A destructor may not
    /// throw, so a failure to allocate a message is dropped (the parse fails elsewhere then).
    ~Table() {
        try {
            finish();
        } catch (...) {
        }
    }
    Table(const Table&) = delete;
    Table& operator=(const Table&) = delete;

    /// The value of `key`, or null; either way `key` is a key this table may have. `key` must
    /// outlive the table (the parsers pass literals): it is recorded as a view.
    const toml::node* get(std::string_view key);
    const toml::table& toml() const { return m_table; }
    const std::string& prefix() const { return m_prefix; }
    /// "prefix.key", as messages name a key of this table.
    std::string path(std::string_view key) const { return path_of(m_prefix, key); }
    /// Reports the keys never asked for; only the first call does anything.
    void finish();

private:
    friend class TomlReader;
    TomlReader& m_reader;
    const toml::table& m_table;
    std::string m_prefix;
    std::string m_kind;
    std::vector<std::string_view> m_asked;  ///< in the order first asked
    bool m_finished = false;
};

template <class E>
bool TomlReader::read_enum(Table& t, std::string_view key, E& out,
                           std::span<const EnumName<E>> names) {
    const toml::node* n = t.get(key);
    if (!n) return true;
    const auto* s = n->as_string();
    if (s) {
        for (const auto& entry : names) {
            if (entry.name == s->get()) {
                out = entry.value;
                return true;
            }
        }
    }
    std::vector<std::string_view> valid;
    for (const auto& entry : names) valid.push_back(entry.name);
    return enum_error(*n, t.path(key), s ? std::string_view(s->get()) : std::string_view(), valid,
                      s == nullptr);
}

}  // namespace illum::io
