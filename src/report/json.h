// The one JSON writer of the reports (`illum explain --json`, raster and Whitted): values
// rendered to text, joined into objects and arrays in the order given.
#pragma once

#include "core/math.h"

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace illum::report {

/// The shortest text that reads back as the same float; null for NaN and infinities, which
/// JSON lacks.
std::string json_number(float x);
std::string json_bool(bool b);
/// A JSON string: quotes, backslashes and control characters escaped.
std::string json_string(std::string_view s);
std::string json_vec(const Vec3& v);
std::string json_vec(const Vec2& v);

using JsonFields = std::vector<std::pair<std::string, std::string>>;
/// `{"k": v, ...}` from rendered values, in order; `multiline` puts each field on its own line
/// indented by `indent` plus two spaces.
std::string json_object(const JsonFields& fields, const std::string& indent = "",
                        bool multiline = false);

}  // namespace illum::report
