#include "core/text.h"

#include "core/error.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace illum {
namespace {

TEST(Cut, ShortTextIsKeptLongTextIsCutWithAnEllipsis) {
    EXPECT_EQ(cut("radius"), "radius");
    EXPECT_EQ(cut(std::string(80, 'k')), std::string(80, 'k'));
    EXPECT_EQ(cut(std::string(81, 'k')), std::string(80, 'k') + "\u2026");
    EXPECT_EQ(cut(std::string(10'000'000, 'k')).size(), 80u + 3u);
    EXPECT_EQ(cut("abcdef", 3), "abc\u2026");
}

TEST(Cut, NeverSplitsAUtf8Sequence) {
    std::string e_acute = "\u00e9";  // two bytes
    std::string s;
    for (int i = 0; i < 100; ++i) s += e_acute;
    std::string expected;
    for (int i = 0; i < 10; ++i) expected += e_acute;
    EXPECT_EQ(cut(s, 10), expected + "\u2026");
}

TEST(Excerpt, KeepsAWindowAroundTheColumn) {
    std::string line = std::string(1000, 'a') + "X" + std::string(1000, 'b');
    int column = 1001;  // the X
    std::string e = excerpt(line, column);
    ASSERT_LT(e.size(), 100u);
    // The column now indexes the X in the window (counting the leading "…" as one).
    std::vector<std::string> chars;
    for (size_t i = 0; i < e.size();) {
        size_t len = (static_cast<unsigned char>(e[i]) & 0x80) == 0 ? 1 : 3;
        chars.push_back(e.substr(i, len));
        i += len;
    }
    ASSERT_GE(static_cast<int>(chars.size()), column);
    EXPECT_EQ(chars[static_cast<size_t>(column - 1)], "X");
    EXPECT_EQ(chars.front(), "\u2026");
    EXPECT_EQ(chars.back(), "\u2026");
    // Short lines are left alone.
    int c = 3;
    EXPECT_EQ(excerpt("abc", c), "abc");
    EXPECT_EQ(c, 3);
}

TEST(Diagnostic, CaretStaysUnderTheColumnOfALongLine) {
    Diagnostic d;
    d.loc = {"f.toml", 1, 5001};
    d.message = "here";
    d.source_line = std::string(5000, ' ') + "X" + std::string(5000, ' ');
    std::string s = d.to_string();
    EXPECT_EQ(s.find("f.toml:1:5001: error: here"), 0u);
    EXPECT_LT(s.size(), 300u);
    size_t first = s.find('\n');
    size_t second = s.find('\n', first + 1);
    std::string shown = s.substr(first + 1, second - first - 1);
    std::string caret = s.substr(second + 1);
    // The caret's character position in its line is the X's in the shown line.
    size_t x_chars = 0;
    for (size_t i = 0; i < shown.find('X'); ++i) {
        if ((static_cast<unsigned char>(shown[i]) & 0xC0) != 0x80) ++x_chars;
    }
    EXPECT_EQ(caret.find('^'), x_chars);

    // set_source_line keeps only the window, with the same result.
    Diagnostic kept = d;
    kept.set_source_line(d.source_line);
    EXPECT_LT(kept.source_line.size(), 100u);
    EXPECT_EQ(kept.to_string(), s);
}

TEST(Diagnostic, AtMostTwentyAreListedTheRestCounted) {
    std::vector<Diagnostic> many(200'000);
    for (size_t i = 0; i < many.size(); ++i) {
        many[i].loc = {"f.toml", static_cast<int>(i + 1), 1};
        many[i].message = "unknown key";
    }
    InputError e(many);
    std::string what = e.what();
    size_t lines = 1;
    for (char c : what) lines += c == '\n';
    EXPECT_EQ(lines, max_listed_diagnostics + 1);
    EXPECT_NE(what.find("\n\u2026 and 199,980 more errors"), std::string::npos);
    EXPECT_EQ(e.diagnostics().size(), 200'000u);  // all still there for the caller
    many.resize(21);
    many[20].severity = Severity::Warning;
    EXPECT_NE(format_diagnostics(many).find("\u2026 and 1 more warning"), std::string::npos);
    EXPECT_EQ(with_commas(1234567), "1,234,567");
    EXPECT_EQ(with_commas(999), "999");
}

}  // namespace
}  // namespace illum
