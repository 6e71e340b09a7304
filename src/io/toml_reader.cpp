#include "io/toml_reader.h"

#include "core/text.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <sstream>

namespace illum::io {

size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
    for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        for (size_t j = 1; j <= b.size(); ++j) {
            size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
            }
        }
    }
    return d[a.size()][b.size()];
}

namespace {

/// Longest word for which a typo is looked for: names are short, and the distance takes time
/// and memory in the product of the two lengths (a 10 MB key would need gigabytes).
constexpr size_t max_typo_length = 64;

/// The candidate closest to `word`, if it is close enough to be a plausible typo.
std::optional<std::string_view> closest_name(std::string_view word, Names candidates) {
    std::optional<std::string_view> best;
    size_t best_distance = 0;
    if (word.size() > max_typo_length) return best;
    for (std::string_view c : candidates) {
        if (c.size() > max_typo_length) continue;
        size_t dist = edit_distance(word, c);
        if (!best || dist < best_distance) {
            best = c;
            best_distance = dist;
        }
    }
    // Up to a third of the word may be wrong (at least 2 edits), but never all of it.
    size_t allowed = std::max<size_t>(2, word.size() / 3);
    if (best && best_distance <= allowed && best_distance < word.size()) return best;
    return std::nullopt;
}

}  // namespace

std::string did_you_mean(std::string_view word, Names candidates) {
    auto best = closest_name(word, candidates);
    return best ? fmt::format(" (did you mean \"{}\"?)", cut(*best)) : std::string();
}

std::string join_names(Names names) {
    std::string s;
    for (std::string_view n : names) {
        if (!s.empty()) s += ", ";
        s += n;
    }
    return s;
}

std::string type_name(const toml::node& n) {
    switch (n.type()) {
        case toml::node_type::table: return "a table";
        case toml::node_type::array: return "an array";
        case toml::node_type::string: return "a string";
        case toml::node_type::integer: return "an integer";
        case toml::node_type::floating_point: return "a floating-point number";
        case toml::node_type::boolean: return "a boolean";
        case toml::node_type::date: return "a date";
        case toml::node_type::time: return "a time";
        case toml::node_type::date_time: return "a date-time";
        case toml::node_type::none: break;
    }
    return "nothing";
}

std::string format_number(const toml::node& n) {
    if (const auto* i = n.as_integer()) return fmt::format("{}", i->get());
    if (const auto* f = n.as_floating_point()) return fmt::format("{}", f->get());
    return "?";
}

std::string key_text(std::string_view key) {
    bool bare = !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    return bare ? cut(key) : fmt::format("\"{}\"", cut(key));
}

std::string path_of(std::string_view prefix, std::string_view key) {
    return fmt::format("{}.{}", prefix, key_text(key));
}

std::pair<uint32_t, uint32_t> file_order(const toml::node& n) {
    return {n.source().begin.line, n.source().begin.column};
}

std::string Range::to_string() const {
    if (std::isinf(hi)) return fmt::format("{} {}", lo_open ? ">" : ">=", lo);
    return fmt::format("{}{}, {}{}", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
}

// ---- diagnostics ------------------------------------------------------------------------------

TomlReader::TomlReader(std::string_view text, std::string file) : m_file(std::move(file)) {
    std::string line;
    std::istringstream in{std::string(text)};
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        m_lines.push_back(line);
    }
}

Diagnostic TomlReader::make_diagnostic(Severity severity, const toml::source_region& where,
                                       std::string message) const {
    Diagnostic d;
    d.severity = severity;
    d.loc.file = m_file;
    d.loc.line = static_cast<int>(where.begin.line);
    d.loc.column = static_cast<int>(where.begin.column);
    d.message = std::move(message);
    if (where.path && *where.path != m_file) {
        // Set from outside the text: name its origin; a line number would mean nothing there.
        if (auto it = m_sources.find(*where.path); it != m_sources.end()) {
            d.loc.file = it->second.origin;
            d.loc.line = 0;
            d.set_source_line(it->second.line);
        }
        return d;
    }
    if (d.loc.line >= 1 && static_cast<size_t>(d.loc.line) <= m_lines.size()) {
        d.set_source_line(m_lines[static_cast<size_t>(d.loc.line - 1)]);
    }
    return d;
}

void TomlReader::error(const toml::source_region& where, std::string message) {
    m_errors.push_back(make_diagnostic(Severity::Error, where, std::move(message)));
}

void TomlReader::warning(const toml::source_region& where, std::string message) {
    m_warnings.push_back(make_diagnostic(Severity::Warning, where, std::move(message)));
}

SourceLoc TomlReader::loc_of(const toml::node& n) const {
    return make_diagnostic(Severity::Error, n.source(), {}).loc;
}

void TomlReader::add_source(std::string source_id, std::string origin, std::string line) {
    m_sources[std::move(source_id)] = {std::move(origin), std::move(line)};
}

void TomlReader::finish(std::vector<Diagnostic>* warnings) {
    auto by_position = [](const Diagnostic& a, const Diagnostic& b) {
        return std::pair(a.loc.line, a.loc.column) < std::pair(b.loc.line, b.loc.column);
    };
    std::stable_sort(m_errors.begin(), m_errors.end(), by_position);
    std::stable_sort(m_warnings.begin(), m_warnings.end(), by_position);
    if (warnings) warnings->insert(warnings->end(), m_warnings.begin(), m_warnings.end());
    if (!m_errors.empty()) throw InputError(std::move(m_errors));
}

// ---- tables -----------------------------------------------------------------------------------

TomlReader::Table::Table(TomlReader& reader, const toml::table& table, std::string prefix,
                         std::string kind)
    : m_reader(reader), m_table(table), m_prefix(std::move(prefix)), m_kind(std::move(kind)) {
    m_asked.reserve(16);  // the most keys a scene table has
}

const toml::node* TomlReader::Table::get(std::string_view key) {
    if (std::find(m_asked.begin(), m_asked.end(), key) == m_asked.end()) m_asked.push_back(key);
    return m_table.get(key);
}

void TomlReader::Table::finish() {
    if (m_finished) return;
    m_finished = true;
    m_reader.report_unasked(*this);
}

void TomlReader::report_unasked(const Table& t) {
    if (m_key_log) {
        auto kind = std::find_if(m_key_log->begin(), m_key_log->end(),
                                 [&](const auto& entry) { return entry.first == t.m_kind; });
        if (kind == m_key_log->end()) {
            m_key_log->emplace_back(t.m_kind,
                                    std::vector<std::string>(t.m_asked.begin(), t.m_asked.end()));
        }
    }
    const std::vector<std::string_view>& known = t.m_asked;
    for (auto&& [key, value] : t.m_table) {
        std::string_view k = key.str();
        if (std::find(known.begin(), known.end(), k) != known.end()) continue;
        std::string hint = did_you_mean(k, known);
        if (hint.empty()) hint = fmt::format("; expected one of: {}", join_names(known));
        if (t.m_prefix.empty()) {
            error(key.source(),
                  fmt::format("unknown {} \"{}\"{}",
                              value.is_table() || value.is_array_of_tables() ? "table" : "key",
                              cut(k), hint));
        } else {
            error(key.source(),
                  fmt::format("unknown key \"{}\" in {}{}", cut(k), t.m_prefix, hint));
        }
    }
}

// ---- values -----------------------------------------------------------------------------------

std::optional<double> TomlReader::number(const toml::node& n, const std::string& path) {
    double x = 0.0;
    if (const auto* i = n.as_integer()) {
        x = static_cast<double>(i->get());
    } else if (const auto* f = n.as_floating_point()) {
        x = f->get();
    } else {
        error(n.source(), fmt::format("{}: expected a number, got {}", path, type_name(n)));
        return std::nullopt;
    }
    if (!std::isfinite(x)) {
        error(n.source(), fmt::format("{}: {} is not a finite number", path, format_number(n)));
        return std::nullopt;
    }
    if (std::abs(x) > static_cast<double>(std::numeric_limits<float>::max())) {
        error(n.source(), fmt::format("{}: {} is too large", path, format_number(n)));
        return std::nullopt;
    }
    return x;
}

std::optional<double> TomlReader::number_in(const toml::node& n, const std::string& path,
                                            const Range& range) {
    auto x = number(n, path);
    if (x && !range.contains(*x)) {
        error(n.source(), fmt::format("{}: {} is out of range; allowed {}", path, format_number(n),
                                      range.to_string()));
        return std::nullopt;
    }
    return x;
}

bool TomlReader::read_numbers(const toml::node& n, const std::string& path, size_t count,
                              bool allow_scalar, float* out, const Range& range) {
    std::string expected = allow_scalar ? fmt::format("a number or an array of {} numbers", count)
                                        : fmt::format("an array of {} numbers", count);
    if (allow_scalar && n.is_number()) {
        auto x = number_in(n, path, range);
        if (!x) return false;
        std::fill(out, out + count, static_cast<float>(*x));
        return true;
    }
    const auto* a = n.as_array();
    if (!a) {
        error(n.source(), fmt::format("{}: expected {}, got {}", path, expected, type_name(n)));
        return false;
    }
    if (a->size() != count) {
        error(n.source(), fmt::format("{}: expected {}, got {} value{}", path, expected, a->size(),
                                      a->size() == 1 ? "" : "s"));
        return false;
    }
    bool ok = true;
    for (size_t i = 0; i < count; ++i) {
        auto x = number_in(*a->get(i), fmt::format("{}[{}]", path, i), range);
        if (x) {
            out[i] = static_cast<float>(*x);
        } else {
            ok = false;
        }
    }
    return ok;
}

bool TomlReader::read_float(Table& t, std::string_view key, float& out, const Range& range) {
    const toml::node* n = t.get(key);
    if (!n) return true;
    auto x = number_in(*n, t.path(key), range);
    if (x) out = static_cast<float>(*x);
    return x.has_value();
}

bool TomlReader::read_int(Table& t, std::string_view key, int& out, int64_t lo, int64_t hi) {
    int64_t x = out;
    if (!read_int64(t, key, x, lo, hi)) return false;
    out = static_cast<int>(x);
    return true;
}

bool TomlReader::read_int64(Table& t, std::string_view key, int64_t& out, int64_t lo, int64_t hi) {
    const toml::node* n = t.get(key);
    if (!n) return true;
    std::string path = t.path(key);
    const auto* i = n->as_integer();
    if (!i) {
        error(n->source(), fmt::format("{}: expected an integer, got {}", path, type_name(*n)));
        return false;
    }
    if (i->get() < lo || i->get() > hi) {
        error(n->source(),
              fmt::format("{}: {} is out of range; allowed [{}, {}]", path, i->get(), lo, hi));
        return false;
    }
    out = i->get();
    return true;
}

bool TomlReader::read_bool(Table& t, std::string_view key, bool& out) {
    const toml::node* n = t.get(key);
    if (!n) return true;
    if (const auto* b = n->as_boolean()) {
        out = b->get();
        return true;
    }
    error(n->source(), fmt::format("{}: expected a boolean (true or false), got {}", t.path(key),
                                   type_name(*n)));
    return false;
}

bool TomlReader::read_string(Table& t, std::string_view key, std::string& out) {
    const toml::node* n = t.get(key);
    if (!n) return true;
    if (const auto* s = n->as_string()) {
        out = s->get();
        return true;
    }
    error(n->source(), fmt::format("{}: expected a string, got {}", t.path(key), type_name(*n)));
    return false;
}

bool TomlReader::enum_error(const toml::node& n, const std::string& path, std::string_view value,
                            const std::vector<std::string_view>& valid, bool not_a_string) {
    if (not_a_string) {
        error(n.source(), fmt::format("{}: expected a string (one of: {}), got {}", path,
                                      join_names(valid), type_name(n)));
    } else {
        error(n.source(), fmt::format("{}: unknown value \"{}\"{}; expected one of: {}", path,
                                      cut(value), did_you_mean(value, valid), join_names(valid)));
    }
    return false;
}

bool TomlReader::read_vec3(Table& t, std::string_view key, Vec3& out, VecRule rule,
                           bool allow_scalar) {
    const toml::node* n = t.get(key);
    if (!n) return true;
    std::string path = t.path(key);
    Vec3 v;
    if (!read_numbers(*n, path, 3, allow_scalar, &v.x)) return false;
    if (rule == VecRule::NonZero && v == Vec3(0.0f)) {
        error(n->source(), fmt::format("{}: {} has zero length", path, to_string(v)));
        return false;
    }
    if (rule == VecRule::NoZeroComponent && (v.x == 0.0f || v.y == 0.0f || v.z == 0.0f)) {
        error(n->source(), fmt::format("{}: {} has a zero component", path, to_string(v)));
        return false;
    }
    out = v;
    return true;
}

bool TomlReader::read_color(Table& t, std::string_view key, Color& out) {
    return read_vec3(t, key, out, VecRule::Any, /*allow_scalar=*/true);
}

bool TomlReader::read_unit_color(Table& t, std::string_view key, Color& out) {
    Color c = out;
    if (!read_color(t, key, c)) return false;
    for (int i = 0; i < 3; ++i) {
        if (!(c[i] >= 0.0f && c[i] <= 1.0f)) {
            error(t.get(key)->source(),
                  fmt::format("{}: {} is out of range; allowed [0, 1] in each channel", t.path(key),
                              to_string(c)));
            return false;
        }
    }
    out = c;
    return true;
}

}  // namespace illum::io
