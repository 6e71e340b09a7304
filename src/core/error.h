// Errors in user input: values or exceptions carrying a message and a source position.
// The library throws these; only apps/ print them and choose an exit code.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "core/source_loc.h"

namespace illum {

enum class Severity { Error, Warning };

/// One message about user input, formatted like a compiler's.
struct Diagnostic {
    Severity severity = Severity::Error;
    SourceLoc loc;
    std::string message;      ///< e.g. "light[0].spot_cutoff: 120 is out of range; allowed [0, 90] or 180"
    std::string source_line;  ///< the offending line of the file, for the excerpt; may be empty

    /// "file:line:col: error: message" followed, when known, by the source line and a caret.
    std::string to_string() const;
};

/// Every error found in one input, thrown together (pbrt's deferred errors).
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
