#include "report/json.h"

#include <fmt/format.h>

#include <cmath>

namespace illum::report {

std::string json_number(float x) {
    if (!std::isfinite(x)) return "null";
    return fmt::format("{}", x);
}

std::string json_bool(bool b) { return b ? "true" : "false"; }

std::string json_string(std::string_view s) {
    std::string out = "\"";
    for (unsigned char ch : s) {
        switch (ch) {
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            case '\n': out += "\\n"; break;
            case '\t': out += "\\t"; break;
            case '\r': out += "\\r"; break;
            default:
                if (ch < 0x20) {
                    out += fmt::format("\\u{:04x}", ch);
                } else {
                    out += static_cast<char>(ch);
                }
        }
    }
    return out + "\"";
}

std::string json_vec(const Vec3& v) {
    return fmt::format("[{}, {}, {}]", json_number(v.x), json_number(v.y), json_number(v.z));
}

std::string json_vec(const Vec2& v) {
    return fmt::format("[{}, {}]", json_number(v.x), json_number(v.y));
}

std::string json_object(const JsonFields& fields, const std::string& indent, bool multiline) {
    std::string out = "{";
    for (size_t i = 0; i < fields.size(); ++i) {
        if (i > 0) out += ",";
        if (multiline) {
            out += "\n" + indent + "  ";
        } else if (i > 0) {
            out += " ";
        }
        out += json_string(fields[i].first) + ": " + fields[i].second;
    }
    if (multiline && !fields.empty()) out += "\n" + indent;
    return out + "}";
}

}  // namespace illum::report
