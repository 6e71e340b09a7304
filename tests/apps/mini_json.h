// A minimal JSON reader for the CLI tests: enough to check that `illum explain --json` prints
// one well-formed object and to read its fields. Strict: trailing garbage, bad escapes, NaN
// and unquoted keys are errors (std::runtime_error with the offset).
#pragma once

#include <cctype>
#include <cstdlib>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace illum::test {

struct Json {
    using Object = std::map<std::string, Json>;
    using Array = std::vector<Json>;
    std::variant<std::nullptr_t, bool, double, std::string, Array, Object> value;

    bool is_object() const { return std::holds_alternative<Object>(value); }
    bool is_array() const { return std::holds_alternative<Array>(value); }
    bool is_number() const { return std::holds_alternative<double>(value); }
    bool has(const std::string& key) const {
        return is_object() && std::get<Object>(value).count(key) > 0;
    }
    const Json& operator[](const std::string& key) const {
        const Object& o = std::get<Object>(value);
        auto it = o.find(key);
        if (it == o.end()) throw std::runtime_error("no key \"" + key + "\"");
        return it->second;
    }
    const Json& operator[](size_t i) const { return std::get<Array>(value).at(i); }
    size_t size() const {
        return is_array() ? std::get<Array>(value).size() : std::get<Object>(value).size();
    }
    double number() const { return std::get<double>(value); }
    bool boolean() const { return std::get<bool>(value); }
    const std::string& string() const { return std::get<std::string>(value); }
};

class JsonParser {
public:
    static Json parse(const std::string& text) {
        JsonParser p(text);
        Json j = p.value();
        p.skip_ws();
        if (p.m_pos != text.size()) p.fail("trailing characters");
        return j;
    }

private:
    explicit JsonParser(const std::string& text) : m_text(text) {}

    [[noreturn]] void fail(const std::string& what) const {
        throw std::runtime_error("JSON: " + what + " at offset " + std::to_string(m_pos));
    }
    void skip_ws() {
        while (m_pos < m_text.size() && std::isspace(static_cast<unsigned char>(m_text[m_pos]))) {
            ++m_pos;
        }
    }
    char peek() {
        skip_ws();
        if (m_pos >= m_text.size()) fail("unexpected end");
        return m_text[m_pos];
    }
    void expect(char c) {
        if (peek() != c) fail(std::string("expected '") + c + "'");
        ++m_pos;
    }
    bool literal(const char* word) {
        size_t n = std::char_traits<char>::length(word);
        if (m_text.compare(m_pos, n, word) != 0) return false;
        m_pos += n;
        return true;
    }
    Json value() {
        char c = peek();
        if (c == '{') return object();
        if (c == '[') return array();
        if (c == '"') return Json{string()};
        if (literal("true")) return Json{true};
        if (literal("false")) return Json{false};
        if (literal("null")) return Json{nullptr};
        return Json{number()};
    }
    Json object() {
        expect('{');
        Json::Object o;
        if (peek() == '}') {
            ++m_pos;
            return Json{o};
        }
        while (true) {
            if (peek() != '"') fail("expected a key");
            std::string key = string();
            expect(':');
            if (!o.emplace(key, value()).second) fail("duplicate key \"" + key + "\"");
            if (peek() == ',') {
                ++m_pos;
                continue;
            }
            expect('}');
            return Json{o};
        }
    }
    Json array() {
        expect('[');
        Json::Array a;
        if (peek() == ']') {
            ++m_pos;
            return Json{a};
        }
        while (true) {
            a.push_back(value());
            if (peek() == ',') {
                ++m_pos;
                continue;
            }
            expect(']');
            return Json{a};
        }
    }
    std::string string() {
        expect('"');
        std::string s;
        while (m_pos < m_text.size() && m_text[m_pos] != '"') {
            char c = m_text[m_pos++];
            if (static_cast<unsigned char>(c) < 0x20) fail("control character in string");
            if (c != '\\') {
                s += c;
                continue;
            }
            if (m_pos >= m_text.size()) fail("bad escape");
            char e = m_text[m_pos++];
            switch (e) {
                case '"': s += '"'; break;
                case '\\': s += '\\'; break;
                case '/': s += '/'; break;
                case 'n': s += '\n'; break;
                case 't': s += '\t'; break;
                case 'r': s += '\r'; break;
                case 'b': s += '\b'; break;
                case 'f': s += '\f'; break;
                case 'u':
                    if (m_pos + 4 > m_text.size()) fail("bad \\u escape");
                    s += static_cast<char>(std::stoi(m_text.substr(m_pos, 4), nullptr, 16));
                    m_pos += 4;
                    break;
                default: fail("bad escape");
            }
        }
        if (m_pos >= m_text.size()) fail("unterminated string");
        ++m_pos;
        return s;
    }
    double number() {
        // JSON's grammar: -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?
        size_t start = m_pos;
        auto digits = [&] {
            size_t d = m_pos;
            auto is_digit = [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); };
            while (m_pos < m_text.size() && is_digit(m_text[m_pos])) ++m_pos;
            if (m_pos == d) fail("expected a digit");
        };
        if (m_text[m_pos] == '-') ++m_pos;
        if (m_pos < m_text.size() && m_text[m_pos] == '0') {
            ++m_pos;
        } else {
            digits();
        }
        if (m_pos < m_text.size() && m_text[m_pos] == '.') {
            ++m_pos;
            digits();
        }
        if (m_pos < m_text.size() && (m_text[m_pos] == 'e' || m_text[m_pos] == 'E')) {
            ++m_pos;
            if (m_pos < m_text.size() && (m_text[m_pos] == '+' || m_text[m_pos] == '-')) ++m_pos;
            digits();
        }
        return std::strtod(m_text.substr(start, m_pos - start).c_str(), nullptr);
    }

    const std::string& m_text;
    size_t m_pos = 0;
};

}  // namespace illum::test
