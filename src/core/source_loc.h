// Where a value came from in a scene file, kept by every parsed entity so that a later check
// can still name file:line:column (pbrt's SceneEntity::loc).
#pragma once

#include <string>

namespace illum {

struct SourceLoc {
    std::string file;  ///< path as the user gave it; empty when the value was not read from a file
    int line = 0;      ///< 1-based; 0 = unknown
    int column = 0;    ///< 1-based; 0 = unknown

    bool known() const { return line > 0; }
    /// "file:line:column", or "file" when the position is unknown.
    std::string to_string() const;
};

}  // namespace illum
