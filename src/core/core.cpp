#include "core/error.h"
#include "core/math.h"
#include "core/source_loc.h"
#include "core/text.h"

#include <fmt/format.h>

#include <algorithm>

namespace illum {

std::string to_string(const Vec2& v) { return fmt::format("({:g}, {:g})", v.x, v.y); }
std::string to_string(const Vec3& v) { return fmt::format("({:g}, {:g}, {:g})", v.x, v.y, v.z); }
std::string to_string(const Vec4& v) {
    return fmt::format("({:g}, {:g}, {:g}, {:g})", v.x, v.y, v.z, v.w);
}
std::string to_string(const Mat4& m) {
    std::string s;
    for (int row = 0; row < 4; ++row) {
        s += fmt::format("[{:g} {:g} {:g} {:g}]\n", m[0][row], m[1][row], m[2][row], m[3][row]);
    }
    return s;
}

std::string SourceLoc::to_string() const {
    if (!known()) return file;
    return fmt::format("{}:{}:{}", file, line, column);
}

std::string Diagnostic::to_string() const {
    std::string where = loc.to_string();
    std::string s = fmt::format("{}{}{}: {}", where, where.empty() ? "" : ": ",
                                severity == Severity::Error ? "error" : "warning", message);
    if (!source_line.empty() && loc.column > 0) {
        int column = excerpt_column > 0 ? excerpt_column : loc.column;
        std::string shown = excerpt_column > 0 ? source_line : excerpt(source_line, column);
        s += "\n    " + shown + "\n    ";
        // One blank per character before the column (UTF-8 continuation bytes are not
        // characters); tabs are kept so the caret sits under the column on any tab width.
        int chars = 0;
        for (size_t i = 0; i < shown.size() && chars + 1 < column; ++i) {
            unsigned char c = static_cast<unsigned char>(shown[i]);
            if ((c & 0xC0) == 0x80) continue;
            s += c == '\t' ? '\t' : ' ';
            ++chars;
        }
        s += '^';
    }
    return s;
}

void Diagnostic::set_source_line(std::string_view line) {
    int column = loc.column > 0 ? loc.column : 1;
    std::string shown = excerpt(line, column);
    if (shown.size() == line.size()) {
        source_line = std::string(line);
        excerpt_column = 0;
    } else {
        source_line = std::move(shown);
        excerpt_column = column;
    }
}

std::string format_diagnostics(const std::vector<Diagnostic>& diagnostics) {
    std::string s;
    size_t listed = std::min(diagnostics.size(), max_listed_diagnostics);
    for (size_t i = 0; i < listed; ++i) {
        if (!s.empty()) s += '\n';
        s += diagnostics[i].to_string();
    }
    size_t errors = 0;
    size_t warnings = 0;
    for (size_t i = listed; i < diagnostics.size(); ++i) {
        ++(diagnostics[i].severity == Severity::Error ? errors : warnings);
    }
    auto more = [&](size_t n, std::string_view what) {
        if (n == 0) return;
        s += fmt::format("\n\u2026 and {} more {}{}", with_commas(n), what, n == 1 ? "" : "s");
    };
    more(errors, "error");
    more(warnings, "warning");
    return s;
}

InputError::InputError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(format_diagnostics(diagnostics)), m_diagnostics(std::move(diagnostics)) {}

InputError::InputError(Diagnostic diagnostic)
    : InputError(std::vector<Diagnostic>{std::move(diagnostic)}) {}

}  // namespace illum
