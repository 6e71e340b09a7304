#include "core/text.h"

namespace illum {

namespace {

bool is_continuation(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

/// Byte offset of the character `n` characters after byte `from` (or the end).
size_t advance(std::string_view s, size_t from, size_t n) {
    size_t i = from;
    while (i < s.size() && n > 0) {
        ++i;
        while (i < s.size() && is_continuation(s[i])) ++i;
        --n;
    }
    return i;
}

constexpr std::string_view ellipsis = "\u2026";

}  // namespace

std::string cut(std::string_view text, size_t max) {
    size_t end = advance(text, 0, max);
    if (end >= text.size()) return std::string(text);
    std::string out(text.substr(0, end));
    out += ellipsis;
    return out;
}

std::string excerpt(std::string_view line, int& column, size_t max) {
    if (advance(line, 0, max) >= line.size()) return std::string(line);
    // Keep the column's character near the middle of the window.
    size_t col = column > 0 ? static_cast<size_t>(column - 1) : 0;
    size_t skip = col > max / 2 ? col - max / 2 : 0;
    size_t begin = advance(line, 0, skip);
    size_t end = advance(line, begin, max);
    std::string out;
    if (begin > 0) out += ellipsis;
    out += line.substr(begin, end - begin);
    if (end < line.size()) out += ellipsis;
    if (column > 0) column = static_cast<int>(col - skip + (begin > 0 ? 1 : 0) + 1);
    return out;
}

std::string with_commas(size_t n) {
    std::string digits = std::to_string(n);
    std::string out;
    for (size_t i = 0; i < digits.size(); ++i) {
        if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
        out += digits[i];
    }
    return out;
}

std::string ascii_lower(std::string_view text) {
    std::string out(text);
    for (char& c : out) {
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    }
    return out;
}

}  // namespace illum
