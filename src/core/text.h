// Quoting user input in messages without echoing all of it: a 10 MB key or token is shown as
// its first 80 characters and "…", so that a message stays one readable line. One place for
// the rule; every message that quotes input (and Diagnostic's source-line excerpt) uses it.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace illum {

/// The most characters of quoted input that a message shows.
inline constexpr size_t max_quoted_chars = 80;

/// `text` itself when it has at most `max` characters (UTF-8 code points), else its first
/// `max` characters followed by "…". Never splits a UTF-8 sequence.
std::string cut(std::string_view text, size_t max = max_quoted_chars);

/// A window of at most about `max` characters of `line` around byte `column` (1-based), for a
/// source-line excerpt: "…" marks each cut end. `column` is set to the same character's
/// 1-based byte position in the returned text, so that a caret under it still points at it.
std::string excerpt(std::string_view line, int& column, size_t max = max_quoted_chars);

/// "12,345,678": counts in messages that may be large.
std::string with_commas(size_t n);

/// `text` with A-Z made a-z (locale-independent): file extensions, case-insensitive names.
std::string ascii_lower(std::string_view text);

}  // namespace illum
