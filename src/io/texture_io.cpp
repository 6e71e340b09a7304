// stb_image's implementation is not compiled here: Debian's libstb (PkgConfig::STB) already
// provides it, and image_io.cpp uses the same library.
#include "io/texture_io.h"

#include "core/error.h"
#include "core/srgb.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <stb_image.h>
#include <string_view>
#include <utility>
#include <vector>

namespace illum::io {

namespace fs = std::filesystem;

namespace {

// Thrown inside this file, without a subject; the public functions add the path or name.
struct DecodeFailure {
    std::string reason;
};

[[noreturn]] void fail(std::string reason) { throw DecodeFailure{std::move(reason)}; }

struct StbiFree {
    void operator()(void* data) const { stbi_image_free(data); }
};

std::string stb_reason() {
    const char* reason = stbi_failure_reason();
    return reason != nullptr ? reason : "unknown reason";
}

void check_size(int64_t width, int64_t height) {
    if (width < 1 || height < 1 || width > max_texture_size || height > max_texture_size) {
        fail(fmt::format("image size {}x{} is out of range; allowed 1x1 to {}x{}", width, height,
                         max_texture_size, max_texture_size));
    }
}

const std::array<float, 256>& srgb8_table() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i)
            t[static_cast<size_t>(i)] = srgb_to_linear(static_cast<float>(i) / 255.0f);
        return t;
    }();
    return table;
}

const std::array<float, 256>& linear8_table() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i) t[static_cast<size_t>(i)] = static_cast<float>(i) / 255.0f;
        return t;
    }();
    return table;
}

// Copies `pixels` (`channels` values per texel: grey, grey + alpha, RGB or RGBA; top row first)
// into RGB texels bottom row first, each value mapped by `decode`.
template <typename T, typename Decode>
std::vector<Color> flip_rows(const T* pixels, int width, int height, Decode decode,
                             int channels = 3) {
    std::vector<Color> texels(static_cast<size_t>(width) * static_cast<size_t>(height));
    const size_t c = static_cast<size_t>(channels);
    const size_t g = channels >= 3 ? 1 : 0;  // the offset of green and blue: 0 for grey
    for (int j = 0; j < height; ++j) {
        const T* row =
            pixels + static_cast<size_t>(height - 1 - j) * static_cast<size_t>(width) * c;
        Color* out = texels.data() + static_cast<size_t>(j) * static_cast<size_t>(width);
        for (size_t i = 0; i < static_cast<size_t>(width); ++i) {
            const T* p = row + c * i;
            out[i] = Color(decode(p[0]), decode(p[g]), decode(p[2 * g]));
        }
    }
    return texels;
}

/// stb_image reads binary PNM pixel data without checking for a short file (it fills the rest
/// from uninitialised memory), so the size is checked here: the header's width x height x
/// channels x (1 or 2 bytes) must follow it.
void check_pnm_size(std::span<const uint8_t> encoded) {
    if (encoded.size() < 2 || encoded[0] != 'P' || (encoded[1] != '5' && encoded[1] != '6')) {
        return;
    }
    size_t at = 2;
    uint64_t values[3] = {0, 0, 0};  // width, height, maxval
    for (uint64_t& v : values) {
        // Whitespace and comments, then digits.
        while (at < encoded.size()) {
            if (encoded[at] == '#') {
                while (at < encoded.size() && encoded[at] != '\n') ++at;
            } else if (std::isspace(encoded[at])) {
                ++at;
            } else {
                break;
            }
        }
        if (at >= encoded.size() || !std::isdigit(encoded[at])) return;  // stb_image reports it
        while (at < encoded.size() && std::isdigit(encoded[at]) && v < (uint64_t{1} << 40)) {
            v = v * 10 + (encoded[at++] - '0');
        }
    }
    ++at;  // the single whitespace character before the data
    uint64_t channels = encoded[1] == '6' ? 3 : 1;
    uint64_t needed = values[0] * values[1] * channels * (values[2] > 255 ? 2 : 1);
    uint64_t have = at <= encoded.size() ? encoded.size() - at : 0;
    if (have < needed) {
        fail(fmt::format("truncated: the {}x{} image needs {} bytes of pixel data, the file has {}",
                         values[0], values[1], needed, have));
    }
}

/// A PNG's size from its IHDR chunk. stb_image refuses a PNG larger than it decodes (or of
/// zero size) in stbi_info, and then tries the other formats, whose "unknown image type" hides
/// why; read from the header here, the size gets check_size's message.
std::optional<std::pair<uint32_t, uint32_t>> png_header_size(std::span<const uint8_t> encoded) {
    static constexpr uint8_t signature[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static constexpr uint8_t ihdr[] = {'I', 'H', 'D', 'R'};
    if (encoded.size() < 24 ||
        !std::equal(std::begin(signature), std::end(signature), encoded.begin()) ||
        !std::equal(std::begin(ihdr), std::end(ihdr), encoded.begin() + 12)) {
        return std::nullopt;
    }
    auto be32 = [&](size_t at) {
        return uint32_t{encoded[at]} << 24 | uint32_t{encoded[at + 1]} << 16 |
               uint32_t{encoded[at + 2]} << 8 | uint32_t{encoded[at + 3]};
    };
    return std::pair{be32(16), be32(20)};
}

/// stb_image also reads a short TGA without complaint (the missing pixels are zeros), so an
/// 18-byte file could claim 16384x16384 and be decoded into gigabytes.
/// TGA has no magic number: stb_image takes a file for one when no other format claims it,
/// which `other_format` approximates by the other formats' signatures.
void check_tga_size(std::span<const uint8_t> encoded) {
    auto starts = [&](std::string_view magic) {
        return encoded.size() >= magic.size() &&
               std::equal(magic.begin(), magic.end(), encoded.begin(),
                          [](char m, uint8_t b) { return static_cast<uint8_t>(m) == b; });
    };
    bool other_format = starts("\xff\xd8") || starts("\x89PNG") || starts("GIF8") || starts("BM") ||
                        starts("8BPS") || starts("\x53\x80\xf6\x34") || starts("P5") ||
                        starts("P6") || starts("#?");
    if (other_format || encoded.size() < 18) return;
    auto u16 = [&](size_t at) { return uint64_t{encoded[at]} | uint64_t{encoded[at + 1]} << 8; };
    const uint64_t type = encoded[2];
    const uint64_t pixels = u16(12) * u16(14);
    const uint64_t bytes_per_pixel = (uint64_t{encoded[16]} + 7) / 8;
    const uint64_t colormap = encoded[1] == 1 ? u16(5) * ((uint64_t{encoded[7]} + 7) / 8) : 0;
    const uint64_t at = 18 + uint64_t{encoded[0]} + colormap;
    // Run-length coded (types 9-11): at least one packet (a byte and a pixel) per 128 pixels.
    uint64_t needed =
        type >= 9 ? (pixels + 127) / 128 * (1 + bytes_per_pixel) : pixels * bytes_per_pixel;
    uint64_t have = at <= encoded.size() ? encoded.size() - at : 0;
    if (have < needed) {
        fail(
            fmt::format("truncated: the {}x{} TGA image needs at least {} bytes of pixel data, "
                        "the file has {}",
                        u16(12), u16(14), needed, have));
    }
}

/// stb_image's Radiance HDR reader loops without end on a zero-length run-length packet and
/// fills a short file's missing pixels with zeros (a 57-byte file can take minutes), so the scan
/// lines are walked here first: each must be complete, and every packet non-empty.
void check_hdr_data(std::span<const uint8_t> encoded) {
    const std::string_view text(reinterpret_cast<const char*>(encoded.data()), encoded.size());
    if (text.rfind("#?", 0) != 0) return;
    // The header ends with an empty line, or, as stb_image reads it, a line that starts with a
    // NUL byte ("\n\0\0...\n" ends stb's header, so it must end this walk too).
    size_t at = text.find('\n');
    for (;;) {
        if (at == std::string_view::npos) return;  // stb_image reports it
        ++at;
        if (at < text.size() && (text[at] == '\n' || text[at] == '\0')) {
            at = text.find('\n', at);
            if (at == std::string_view::npos) return;
            ++at;
            break;
        }
        at = text.find('\n', at);
    }
    size_t eol = text.find('\n', at);
    unsigned long long height = 0, width = 0;
    if (eol == std::string_view::npos || std::sscanf(std::string(text.substr(at, eol - at)).c_str(),
                                                     "-Y %llu +X %llu", &height, &width) != 2) {
        return;  // stb_image reports it, or reads an orientation illum does not check
    }
    if (width == 0 || height == 0) return;  // check_size refused it already
    at = eol + 1;
    auto truncated = [&] {
        fail(fmt::format("truncated: the {}x{} Radiance HDR image's pixel data ends early", width,
                         height));
    };
    for (unsigned long long y = 0; y < height; ++y) {
        const size_t left = encoded.size() - at;
        const bool rle = width >= 8 && width < 32768 && left >= 4 && encoded[at] == 2 &&
                         encoded[at + 1] == 2 && (encoded[at + 2] & 0x80) == 0;
        if (!rle) {
            // Flat RGBE from here to the end, 4 bytes per pixel.
            if (left / 4 / width < height - y) truncated();
            return;
        }
        if ((uint64_t{encoded[at + 2]} << 8 | encoded[at + 3]) != width) return;  // stb reports
        at += 4;
        for (int channel = 0; channel < 4; ++channel) {
            for (unsigned long long x = 0; x < width;) {
                if (at >= encoded.size()) truncated();
                unsigned count = encoded[at++];
                size_t bytes = count;  // a literal packet
                if (count > 128) {
                    count -= 128;
                    bytes = 1;  // a run: one value
                }
                if (count == 0) fail("corrupt Radiance HDR data: an empty run-length packet");
                if (count > width - x) return;  // stb_image reports it
                if (encoded.size() - at < bytes) truncated();
                at += bytes;
                x += count;
            }
        }
    }
}

scene::Texture decode(std::span<const uint8_t> encoded, std::string name, scene::ColorSpace cs) {
    if (encoded.empty()) fail("no data (0 bytes)");
    if (encoded.size() > static_cast<size_t>(INT_MAX))
        fail(fmt::format("{} bytes is more than stb_image reads (2 GiB)", encoded.size()));
    const auto* bytes = reinterpret_cast<const stbi_uc*>(encoded.data());
    const int length = static_cast<int>(encoded.size());

    // The size from the header first, so that a huge image is refused before it is decoded.
    int width = 0, height = 0, channels = 0;
    if (auto png = png_header_size(encoded)) check_size(png->first, png->second);
    if (stbi_info_from_memory(bytes, length, &width, &height, &channels) == 0) {
        fail("not a PNG, JPEG, TGA, BMP, GIF, PSD, PNM or Radiance HDR image (stb_image: " +
             stb_reason() + ")");
    }
    check_size(width, height);
    check_pnm_size(encoded);
    check_tga_size(encoded);
    check_hdr_data(encoded);

    std::vector<Color> texels;
    if (stbi_is_hdr_from_memory(bytes, length) != 0) {
        std::unique_ptr<float, StbiFree> data(
            stbi_loadf_from_memory(bytes, length, &width, &height, &channels, 3));
        if (!data) fail("corrupt or unsupported image (stb_image: " + stb_reason() + ")");
        check_size(width, height);
        texels = flip_rows(data.get(), width, height, [](float v) { return v; });
    } else if (stbi_is_16_bit_from_memory(bytes, length) != 0) {
        // The file's own channels, expanded to RGB here: stb_image 2.27 converts a 16-bit PNM's
        // channels with its 8-bit routine, returning half the buffer (found by fuzz_texture).
        std::unique_ptr<stbi_us, StbiFree> data(
            stbi_load_16_from_memory(bytes, length, &width, &height, &channels, 0));
        if (!data) fail("corrupt or unsupported image (stb_image: " + stb_reason() + ")");
        check_size(width, height);
        if (channels < 1 || channels > 4)
            fail(fmt::format("unsupported number of channels: {}", channels));
        if (encoded[0] == 'P') {
            // PNM's 16-bit values are big-endian; stb_image 2.27 returns them as they lie.
            const size_t count = static_cast<size_t>(width) * static_cast<size_t>(height) *
                                 static_cast<size_t>(channels);
            for (stbi_us* v = data.get(); v != data.get() + count; ++v) {
                *v = static_cast<stbi_us>((*v >> 8) | (*v << 8));
            }
        }
        if (cs == scene::ColorSpace::Srgb) {
            // A table is cheaper than a pow per value once an image has more than ~20k texels.
            std::vector<float> table(65536);
            for (size_t i = 0; i < table.size(); ++i) {
                table[i] = srgb_to_linear(static_cast<float>(i) / 65535.0f);
            }
            texels = flip_rows(
                data.get(), width, height, [&](stbi_us v) { return table[v]; }, channels);
        } else {
            texels = flip_rows(
                data.get(), width, height,
                [](stbi_us v) { return static_cast<float>(v) / 65535.0f; }, channels);
        }
    } else {
        std::unique_ptr<stbi_uc, StbiFree> data(
            stbi_load_from_memory(bytes, length, &width, &height, &channels, 3));
        if (!data) fail("corrupt or unsupported image (stb_image: " + stb_reason() + ")");
        check_size(width, height);
        const std::array<float, 256>& table =
            cs == scene::ColorSpace::Srgb ? srgb8_table() : linear8_table();
        texels = flip_rows(data.get(), width, height, [&](stbi_uc v) { return table[v]; });
    }
    return scene::Texture::from_texels(std::move(name), width, height, std::move(texels));
}

std::vector<uint8_t> read_file(const fs::path& path) {
    // A FIFO would block the open, a device such as /dev/zero never end.
    std::error_code ec;
    fs::file_status status = fs::status(path, ec);
    if (fs::exists(status) && !fs::is_regular_file(status) && !fs::is_directory(status)) {
        fail("not a regular file (a FIFO, socket or device)");
    }
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                         &std::fclose);
    if (!file) fail(std::strerror(errno));
    std::vector<uint8_t> bytes;
    uint8_t buffer[1 << 16];
    for (;;) {
        size_t n = std::fread(buffer, 1, sizeof buffer, file.get());
        bytes.insert(bytes.end(), buffer, buffer + n);
        if (n < sizeof buffer) {
            if (std::ferror(file.get())) fail(std::strerror(errno));  // e.g. EISDIR for a folder
            break;
        }
        if (bytes.size() > static_cast<size_t>(INT_MAX))
            fail("the file is larger than stb_image reads (2 GiB)");
    }
    return bytes;
}

}  // namespace

scene::Texture load_texture(const fs::path& path, scene::ColorSpace cs) {
    try {
        std::vector<uint8_t> bytes = read_file(path);
        return decode(bytes, path.string(), cs);
    } catch (const DecodeFailure& e) {
        throw IoError("cannot read '" + path.string() + "': " + e.reason);
    }
}

std::optional<std::pair<int, int>> texture_file_size(const fs::path& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return std::nullopt;  // a FIFO would block the open
    std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "rb"), std::fclose);
    int width = 0, height = 0, channels = 0;
    if (!file || stbi_info_from_file(file.get(), &width, &height, &channels) == 0) {
        return std::nullopt;
    }
    return std::pair{width, height};
}

scene::Texture decode_texture(std::span<const uint8_t> encoded, const std::string& name,
                              scene::ColorSpace cs) {
    try {
        return decode(encoded, name, cs);
    } catch (const DecodeFailure& e) {
        throw IoError("cannot decode texture '" + name + "': " + e.reason);
    }
}

scene::Texture texture_from_rgba8(std::string name, int width, int height,
                                  std::span<const uint8_t> rgba, scene::ColorSpace cs) {
    try {
        check_size(width, height);
        size_t count = static_cast<size_t>(width) * static_cast<size_t>(height);
        if (rgba.size() != 4 * count) {
            fail(fmt::format("{} bytes of RGBA8 data for {}x{} texels (expected {})", rgba.size(),
                             width, height, 4 * count));
        }
        const std::array<float, 256>& table =
            cs == scene::ColorSpace::Srgb ? srgb8_table() : linear8_table();
        std::vector<Color> texels(count);
        for (int j = 0; j < height; ++j) {
            const uint8_t* row =
                rgba.data() + static_cast<size_t>(height - 1 - j) * static_cast<size_t>(width) * 4;
            Color* out = texels.data() + static_cast<size_t>(j) * static_cast<size_t>(width);
            for (int i = 0; i < width; ++i) {
                out[i] = Color(table[row[4 * i]], table[row[4 * i + 1]], table[row[4 * i + 2]]);
            }
        }
        return scene::Texture::from_texels(std::move(name), width, height, std::move(texels));
    } catch (const DecodeFailure& e) {
        throw IoError("cannot decode texture '" + name + "': " + e.reason);
    }
}

}  // namespace illum::io
