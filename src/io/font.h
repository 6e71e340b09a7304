// Font files for the labels of comparison sheets (report/sheet.h draws with the bytes).
#pragma once

#include <filesystem>
#include <vector>

namespace illum::io {

/// DejaVu Sans from Debian's fonts-dejavu-core (scripts/install-deps.sh installs it).
inline constexpr const char* default_font_path = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// The bytes of a TrueType (.ttf) or OpenType (.otf, TrueType outlines) font file. Throws
/// IoError naming the path when it cannot be read or holds no font that stb_truetype can use.
std::vector<unsigned char> load_font(const std::filesystem::path& path = default_font_path);

}  // namespace illum::io
