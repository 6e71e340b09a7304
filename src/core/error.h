// Errors in user input: values or exceptions carrying a message and a source position.
// The library throws these; only apps/ print them and choose an exit code.
#pragma once

#include "core/source_loc.h"

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace illum {

enum class Severity { Error, Warning };

/// One message about user input, formatted like a compiler's.
struct Diagnostic {
    Severity severity = Severity::Error;
    SourceLoc loc;
    std::string
        message;  ///< e.g. "light[0].spot_cutoff: 120 is out of range; allowed [0, 90] or 180"
    std::string source_line;  ///< the offending line of the file, for the excerpt; may be empty
    /// When set, source_line is only a window of the line (set_source_line) and this is the
    /// 1-based character of it that the caret marks; 0: source_line is the whole line.
    int excerpt_column = 0;

    /// Keeps `line` (the line at loc) for the excerpt: a long one only as the window that
    /// to_string shows, so that a diagnostic on a 10 MB line does not hold a copy of it.
    void set_source_line(std::string_view line);

    /// "file:line:col: error: message" followed, when known, by the source line and a caret.
    /// A long source line is shown as a window of about 80 characters around the column
    /// (core/text.h's excerpt), the caret still under the column's character.
    std::string to_string() const;
};

/// The most diagnostics that one message lists; the rest are counted ("… and 199,990 more
/// errors"), so that a file with 200,000 mistakes prints a screenful, not 600,000 lines.
inline constexpr size_t max_listed_diagnostics = 20;

/// Each diagnostic's to_string on its own line, at most max_listed_diagnostics of them, then
/// "… and N more errors" (or warnings) when there are more.
std::string format_diagnostics(const std::vector<Diagnostic>& diagnostics);

/// Every error found in one input, thrown together (pbrt's deferred errors).
/// what() is format_diagnostics(diagnostics()).
class InputError : public std::runtime_error {
public:
    explicit InputError(std::vector<Diagnostic> diagnostics);
    explicit InputError(Diagnostic diagnostic);
    const std::vector<Diagnostic>& diagnostics() const { return m_diagnostics; }

private:
    std::vector<Diagnostic> m_diagnostics;
};

/// An allocation failed although the memory estimate fit (scene/memory.h); what() says what was
/// being built, e.g. "out of memory while building the Embree scene (3 objects, ...)".
class OutOfMemory : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Failure writing or reading a file the user named (path and the system's reason in what()).
class IoError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace illum
