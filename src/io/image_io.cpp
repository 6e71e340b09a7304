#include "io/image_io.h"

#include "core/error.h"
#include "image/encode.h"
#include "io/exr.h"
#include "io/file_write.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <limits>
#include <stb_image.h>
#include <string>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>
#include <vector>
#include <zlib.h>

namespace illum::io {

namespace fs = std::filesystem;

namespace {

enum class Format { Png, Pfm, Exr };

constexpr const char* supported_extensions = ".png, .pfm, .exr";

std::string lower_extension(const fs::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

[[noreturn]] void fail_write(const fs::path& path, const std::string& reason) {
    throw IoError("cannot write '" + path.string() + "': " + reason);
}

[[noreturn]] void fail_read(const fs::path& path, const std::string& reason) {
    throw IoError("cannot read '" + path.string() + "': " + reason);
}

/// The 8-bit value of every float, as `encode(v)` gives it, without evaluating it: encode(v) =
/// the number of k in 1..255 with v >= threshold[k]. Exact for any non-decreasing encode that
/// maps NaN and v <= 0 to 0 and v >= 1 to 255 (unorm8 and sRGB + unorm8 are; checked
/// exhaustively over every float in [0, 1] for both): threshold[k] is found by bisection on
/// the bit patterns of the floats in [0, 1], the smallest v with encode(v) >= k. A lookup: the
/// count at the start of v's bucket of 2^15 consecutive floats, plus the few thresholds inside
/// the bucket that v passes (usually none), where the sRGB encoding costs a powf per channel.
class Unorm8Table {
public:
    template <class Encode>
    explicit Unorm8Table(Encode&& encode) {
        m_threshold[0] = -std::numeric_limits<float>::infinity();
        for (int k = 1; k < 256; ++k) {
            uint32_t lo = 0, hi = std::bit_cast<uint32_t>(1.0f);  // encode(hi) = 255 >= k
            while (lo < hi) {
                uint32_t mid = lo + (hi - lo) / 2;
                if (encode(std::bit_cast<float>(mid)) >= k) {
                    hi = mid;
                } else {
                    lo = mid + 1;
                }
            }
            m_threshold[k] = std::bit_cast<float>(lo);
        }
        m_threshold[256] = std::numeric_limits<float>::infinity();
        unsigned k = 0;
        for (uint32_t bucket = 0; bucket < buckets; ++bucket) {
            float start = std::bit_cast<float>(bucket << bucket_shift);
            while (k < 255 && start >= m_threshold[k + 1]) ++k;
            m_start[bucket] = static_cast<uint8_t>(k);
        }
    }
    uint8_t operator()(float v) const {
        if (!(v > 0.0f)) return 0;  // also NaN
        if (v >= 1.0f) return 255;
        unsigned k = m_start[std::bit_cast<uint32_t>(v) >> bucket_shift];
        while (v >= m_threshold[k + 1]) ++k;  // threshold[256] = inf ends it
        return static_cast<uint8_t>(k);
    }

private:
    static constexpr unsigned bucket_shift = 15;
    static constexpr uint32_t buckets = (0x3F800000u >> bucket_shift) + 1;
    float m_threshold[257];
    uint8_t m_start[buckets];
};

const Unorm8Table& unorm8_table(Encoding encoding) {
    static const Unorm8Table linear([](float v) { return image::unorm8_from_float(v); });
    static const Unorm8Table srgb(
        [](float v) { return image::unorm8_from_float(image::srgb_from_linear(v)); });
    return encoding == Encoding::Srgb ? srgb : linear;
}

void put_be32(unsigned char* p, uint32_t v) {
    p[0] = static_cast<unsigned char>(v >> 24);
    p[1] = static_cast<unsigned char>(v >> 16);
    p[2] = static_cast<unsigned char>(v >> 8);
    p[3] = static_cast<unsigned char>(v);
}

void append_png_chunk(std::vector<unsigned char>& out, const char type[4],
                      const unsigned char* data, size_t size) {
    unsigned char head[8];
    put_be32(head, static_cast<uint32_t>(size));
    std::memcpy(head + 4, type, 4);
    out.insert(out.end(), head, head + 8);
    if (size > 0) out.insert(out.end(), data, data + size);
    uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(type), 4);
    if (size > 0) crc = crc32_z(crc, data, size);
    unsigned char tail[4];
    put_be32(tail, static_cast<uint32_t>(crc));
    out.insert(out.end(), tail, tail + 4);
}

/// Raw deflate of `size` bytes at zlib's fastest level; the last part ends the stream
/// (Z_FINISH), the others end on a byte boundary (Z_FULL_FLUSH: no back-references across
/// parts), so that the parts concatenate into one valid deflate stream (as pigz does).
bool deflate_part(const unsigned char* data, size_t size, bool last,
                  std::vector<unsigned char>& out) {
    z_stream zs{};
    if (deflateInit2(&zs, 1, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) return false;
    out.resize(deflateBound(&zs, size) + 16);
    zs.next_in = const_cast<Bytef*>(data);
    zs.avail_in = static_cast<uInt>(size);
    zs.next_out = out.data();
    zs.avail_out = static_cast<uInt>(out.size());
    int rc = deflate(&zs, last ? Z_FINISH : Z_FULL_FLUSH);
    bool ok = last ? rc == Z_STREAM_END : (rc == Z_OK && zs.avail_in == 0);
    out.resize(zs.total_out);
    deflateEnd(&zs);
    return ok;
}

/// 8-bit RGB PNG: rows with filter Up (each byte minus the one above: the sky and the floor of
/// a render are mostly vertical runs), deflated at zlib's fastest level in parts compressed
/// in parallel. Any PNG decoder reads the same pixels as from stb_image_write's files.
std::vector<unsigned char> encode_png(const image::Image& img, Encoding encoding,
                                      const fs::path& path) {
    const size_t w = static_cast<size_t>(img.width), h = static_cast<size_t>(img.height);
    const size_t stride = 3 * w + 1;
    const Unorm8Table& table = unorm8_table(encoding);
    std::vector<unsigned char> filtered(stride * h);
    // Parts: whole rows, at most one per hardware thread, none smaller than ~1 MB.
    const size_t raw = stride * h;
    size_t parts =
        std::clamp<size_t>(raw >> 20, 1, std::max(1u, std::thread::hardware_concurrency()));
    parts = std::min<size_t>(parts, 8);
    std::vector<size_t> first_row(parts + 1);
    for (size_t p = 0; p <= parts; ++p) first_row[p] = h * p / parts;

    auto filter_rows = [&](size_t y0, size_t y1) {
        std::vector<unsigned char> prev(3 * w, 0), cur(3 * w);
        if (y0 > 0) {
            const Color* src = &img.pixels[(y0 - 1) * w];
            for (size_t i = 0; i < w; ++i) {
                for (int c = 0; c < 3; ++c) prev[3 * i + c] = table(src[i][c]);
            }
        }
        for (size_t y = y0; y < y1; ++y) {
            const Color* src = &img.pixels[y * w];
            for (size_t i = 0; i < w; ++i) {
                for (int c = 0; c < 3; ++c) cur[3 * i + c] = table(src[i][c]);
            }
            unsigned char* dst = &filtered[y * stride];
            dst[0] = 2;  // Up
            for (size_t i = 0; i < 3 * w; ++i) {
                dst[1 + i] = static_cast<unsigned char>(cur[i] - prev[i]);
            }
            prev.swap(cur);
        }
    };
    std::vector<std::vector<unsigned char>> compressed(parts);
    std::vector<uLong> adlers(parts);
    std::vector<char> ok(parts, 0);
    auto work = [&](size_t p) {
        size_t y0 = first_row[p], y1 = first_row[p + 1];
        filter_rows(y0, y1);
        const unsigned char* data = filtered.data() + y0 * stride;
        size_t size = (y1 - y0) * stride;
        adlers[p] = adler32_z(1L, data, size);
        ok[p] = deflate_part(data, size, p + 1 == parts, compressed[p]) ? 1 : 0;
    };
    {
        std::vector<std::thread> threads;
        for (size_t p = 1; p < parts; ++p) threads.emplace_back(work, p);
        work(0);
        for (std::thread& t : threads) t.join();
    }
    uLong adler = adlers[0];
    for (size_t p = 1; p < parts; ++p) {
        size_t size = (first_row[p + 1] - first_row[p]) * stride;
        adler = adler32_combine(adler, adlers[p], static_cast<z_off_t>(size));
    }
    for (char k : ok) {
        if (k == 0) fail_write(path, "PNG encoding failed (zlib)");
    }

    std::vector<unsigned char> idat;
    size_t total = 6;
    for (const auto& c : compressed) total += c.size();
    idat.reserve(total);
    idat.push_back(0x78);  // zlib header: deflate, 32K window, fastest level (FLEVEL 0)
    idat.push_back(0x01);  // FCHECK: 0x7801 is a multiple of 31
    for (const auto& c : compressed) idat.insert(idat.end(), c.begin(), c.end());
    unsigned char trailer[4];
    put_be32(trailer, static_cast<uint32_t>(adler));
    idat.insert(idat.end(), trailer, trailer + 4);

    static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    std::vector<unsigned char> bytes(signature, signature + 8);
    bytes.reserve(idat.size() + 64);
    unsigned char ihdr[13];
    put_be32(ihdr, static_cast<uint32_t>(w));
    put_be32(ihdr + 4, static_cast<uint32_t>(h));
    ihdr[8] = 8;   // bit depth
    ihdr[9] = 2;   // colour type: RGB
    ihdr[10] = 0;  // deflate
    ihdr[11] = 0;  // adaptive filtering (per-row filter bytes)
    ihdr[12] = 0;  // no interlace
    append_png_chunk(bytes, "IHDR", ihdr, sizeof ihdr);
    append_png_chunk(bytes, "IDAT", idat.data(), idat.size());
    append_png_chunk(bytes, "IEND", nullptr, 0);
    return bytes;
}

void append_float_le(std::vector<unsigned char>& out, float f) {
    auto bits = std::bit_cast<uint32_t>(f);
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>(bits >> (8 * i)));
}

std::vector<unsigned char> encode_pfm(const image::Image& img) {
    std::string header = "PF\n" + std::to_string(img.width) + " " + std::to_string(img.height) +
                         "\n-1.0\n";  // a negative scale means little-endian floats
    std::vector<unsigned char> bytes(header.begin(), header.end());
    bytes.reserve(bytes.size() + img.pixels.size() * 12);
    // PFM stores the bottom row first.
    for (int y = img.height - 1; y >= 0; --y) {
        for (int x = 0; x < img.width; ++x) {
            const Color& c = img.at(x, y);
            append_float_le(bytes, c.x);
            append_float_le(bytes, c.y);
            append_float_le(bytes, c.z);
        }
    }
    return bytes;
}

std::vector<unsigned char> read_all(const fs::path& path) {
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail_read(path, std::strerror(errno));
    std::vector<unsigned char> bytes;
    unsigned char buffer[1 << 16];
    for (;;) {
        ssize_t n = ::read(fd, buffer, sizeof buffer);
        if (n < 0) {
            if (errno == EINTR) continue;
            int err = errno;
            ::close(fd);
            fail_read(path, std::strerror(err));
        }
        if (n == 0) break;
        bytes.insert(bytes.end(), buffer, buffer + n);
    }
    ::close(fd);
    return bytes;
}

image::Image decode_png(const std::vector<unsigned char>& bytes, const fs::path& path) {
    int w = 0, h = 0, channels = 0;
    unsigned char* data =
        stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &w, &h, &channels, 3);
    if (data == nullptr) fail_read(path, std::string("not a valid PNG: ") + stbi_failure_reason());
    image::Image img(w, h);
    for (size_t i = 0; i < img.pixels.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            img.pixels[i][c] = static_cast<float>(data[3 * i + static_cast<size_t>(c)]) / 255.0f;
        }
    }
    stbi_image_free(data);
    return img;
}

image::Image decode_pfm(const std::vector<unsigned char>& bytes, const fs::path& path) {
    // Header: "PF" (RGB) or "Pf" (grey), width, height, scale, each separated by whitespace,
    // then exactly one whitespace character before the raster.
    size_t pos = 0;
    auto skip_space = [&] {
        while (pos < bytes.size() && std::isspace(bytes[pos])) ++pos;
    };
    auto token = [&] {
        skip_space();
        std::string t;
        while (pos < bytes.size() && !std::isspace(bytes[pos]) && t.size() < 32) {
            t.push_back(static_cast<char>(bytes[pos++]));
        }
        return t;
    };
    std::string magic = token();
    if (magic != "PF" && magic != "Pf") fail_read(path, "not a PFM file (expected 'PF' or 'Pf')");
    int channels = magic == "PF" ? 3 : 1;
    long w = 0, h = 0;
    double scale = 0.0;
    try {
        w = std::stol(token());
        h = std::stol(token());
        scale = std::stod(token());
    } catch (const std::exception&) {
        fail_read(path, "malformed PFM header");
    }
    if (w <= 0 || h <= 0 || w > (1 << 20) || h > (1 << 20) || scale == 0.0) {
        fail_read(path, "malformed PFM header");
    }
    ++pos;  // the single whitespace character after the scale
    size_t count = static_cast<size_t>(w) * static_cast<size_t>(h) * static_cast<size_t>(channels);
    if (pos > bytes.size() || bytes.size() - pos < count * 4) {
        fail_read(path, "truncated PFM data");
    }
    bool little = scale < 0.0;
    auto read_float = [&](size_t index) {
        const unsigned char* p = bytes.data() + pos + 4 * index;
        uint32_t bits = 0;
        for (int i = 0; i < 4; ++i) {
            int shift = little ? 8 * i : 8 * (3 - i);
            bits |= static_cast<uint32_t>(p[i]) << shift;
        }
        return std::bit_cast<float>(bits);
    };
    image::Image img(static_cast<int>(w), static_cast<int>(h));
    size_t index = 0;
    for (int y = img.height - 1; y >= 0; --y) {  // bottom row first
        for (int x = 0; x < img.width; ++x) {
            Color& c = img.at(x, y);
            if (channels == 3) {
                c.x = read_float(index++);
                c.y = read_float(index++);
                c.z = read_float(index++);
            } else {
                c = Color(read_float(index++));
            }
        }
    }
    return img;
}

}  // namespace

std::string image_extension(const fs::path& path) {
    std::string ext = lower_extension(path);
    if (ext.empty() && writes_straight(path)) return ".png";
    return ext;
}

void write_image(const image::Image& img, const fs::path& path, Encoding encoding) {
    std::string ext = image_extension(path);
    Format format;
    if (ext == ".png") {
        format = Format::Png;
    } else if (ext == ".pfm") {
        format = Format::Pfm;
    } else if (ext == ".exr") {
        format = Format::Exr;
    } else {
        fail_write(path, "unknown image extension '" + path.extension().string() +
                             "'; supported: " + supported_extensions);
    }
    if (img.width <= 0 || img.height <= 0 ||
        img.pixels.size() != static_cast<size_t>(img.width) * static_cast<size_t>(img.height)) {
        fail_write(path, "the image is empty or inconsistent (" + std::to_string(img.width) + "x" +
                             std::to_string(img.height) + ", " + std::to_string(img.pixels.size()) +
                             " pixels)");
    }
    // Encode fully in memory first, so that nothing touches the disk if encoding fails.
    std::vector<unsigned char> bytes;
    if (format == Format::Exr) {
        try {
            bytes = encode_exr(img, ExrPixelType::Float);  // linear float, unclamped
        } catch (const IoError& e) {
            fail_write(path, e.what());
        }
    } else {
        bytes = format == Format::Png ? encode_png(img, encoding, path) : encode_pfm(img);
    }
    write_file_atomically(path, bytes);
}

image::Image read_image(const fs::path& path) {
    std::vector<unsigned char> bytes = read_all(path);
    static const unsigned char png_magic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (bytes.size() >= 8 && std::memcmp(bytes.data(), png_magic, 8) == 0) {
        return decode_png(bytes, path);
    }
    if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == 'F' || bytes[1] == 'f')) {
        return decode_pfm(bytes, path);
    }
    static const unsigned char exr_magic[4] = {0x76, 0x2f, 0x31, 0x01};
    if (bytes.size() >= 4 && std::memcmp(bytes.data(), exr_magic, 4) == 0) {
        return decode_exr(bytes, path.string());
    }
    fail_read(path, std::string("not a PNG, PFM or EXR file; supported: ") + supported_extensions);
}

}  // namespace illum::io
