#include "io/font.h"

#include "core/error.h"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stb_truetype.h>

namespace illum::io {

std::vector<unsigned char> load_font(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        throw IoError(
            fmt::format("cannot open font \"{}\": {}", path.string(),
                        std::filesystem::exists(path, ec) ? "not a regular file" : "no such file"));
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw IoError(
            fmt::format("cannot open font \"{}\": {}", path.string(), std::strerror(errno)));
    }
    std::vector<unsigned char> bytes{std::istreambuf_iterator<char>(in),
                                     std::istreambuf_iterator<char>()};
    if (in.bad()) {
        throw IoError(
            fmt::format("cannot read font \"{}\": {}", path.string(), std::strerror(errno)));
    }
    // stb_truetype trusts its input; check the header here so that the image layer gets a font.
    stbtt_fontinfo info;
    if (bytes.size() < 12 || stbtt_GetNumberOfFonts(bytes.data()) < 1 ||
        stbtt_InitFont(&info, bytes.data(), stbtt_GetFontOffsetForIndex(bytes.data(), 0)) == 0) {
        throw IoError(fmt::format("cannot use font \"{}\": not a TrueType font", path.string()));
    }
    return bytes;
}

}  // namespace illum::io
