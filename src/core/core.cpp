#include <fmt/format.h>

#include "core/error.h"
#include "core/math.h"
#include "core/source_loc.h"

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
        s += "\n    " + source_line + "\n    ";
        // Keep tabs in the caret line so the caret sits under the column on any tab width.
        for (int i = 0; i + 1 < loc.column && i < static_cast<int>(source_line.size()); ++i) {
            s += source_line[static_cast<size_t>(i)] == '\t' ? '\t' : ' ';
        }
        s += '^';
    }
    return s;
}

static std::string join_diagnostics(const std::vector<Diagnostic>& diagnostics) {
    std::string s;
    for (const Diagnostic& d : diagnostics) {
        if (!s.empty()) s += '\n';
        s += d.to_string();
    }
    return s;
}

InputError::InputError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(join_diagnostics(diagnostics)), m_diagnostics(std::move(diagnostics)) {}

InputError::InputError(Diagnostic diagnostic)
    : InputError(std::vector<Diagnostic>{std::move(diagnostic)}) {}

}  // namespace illum
