#include "io/image_io.h"

#include <fcntl.h>
#include <stb_image.h>
#include <stb_image_write.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"
#include "image/encode.h"
#include "io/exr.h"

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

std::vector<unsigned char> encode_png(const image::Image& img, scene::Encoding encoding,
                                      const fs::path& path) {
    std::vector<unsigned char> rgb(img.pixels.size() * 3);
    for (size_t i = 0; i < img.pixels.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            float v = img.pixels[i][c];
            if (encoding == scene::Encoding::Srgb)
                v = image::srgb_from_linear(v);
            rgb[3 * i + static_cast<size_t>(c)] = image::unorm8_from_float(v);
        }
    }
    std::vector<unsigned char> bytes;
    auto append = [](void* context, void* data, int size) {
        auto* out = static_cast<std::vector<unsigned char>*>(context);
        auto* p = static_cast<unsigned char*>(data);
        out->insert(out->end(), p, p + size);
    };
    if (stbi_write_png_to_func(append, &bytes, img.width, img.height, 3, rgb.data(),
                               img.width * 3) == 0) {
        fail_write(path, "PNG encoding failed");
    }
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

/// Writes `bytes` to a fresh temporary file beside `path` and renames it over `path`.
void write_atomically(const fs::path& path, const std::vector<unsigned char>& bytes) {
    fs::path dir = path.parent_path();
    // Built with += : GCC 12 warns falsely (-Wrestrict) on "literal" + std::string&&.
    std::string name = ".";
    name += path.filename().string();
    name += ".tmp-XXXXXX";
    std::string tmp = (dir / name).string();
    int fd = ::mkstemp(tmp.data());
    if (fd < 0)
        fail_write(path, std::strerror(errno));

    auto abandon = [&](const std::string& reason) {
        ::close(fd);
        ::unlink(tmp.c_str());
        fail_write(path, reason);
    };
    // mkstemp creates the file 0600; an image is not a secret.
    if (::fchmod(fd, 0644) != 0)
        abandon(std::strerror(errno));
    size_t done = 0;
    while (done < bytes.size()) {
        ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0) {
            if (errno == EINTR)
                continue;
            abandon(std::strerror(errno));
        }
        done += static_cast<size_t>(n);
    }
    // close() can report a delayed write error (NFS, quota): check it too.
    if (::close(fd) != 0) {
        int err = errno;
        ::unlink(tmp.c_str());
        fail_write(path, std::strerror(err));
    }
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
        int err = errno;
        ::unlink(tmp.c_str());
        fail_write(path, std::strerror(err));
    }
}

std::vector<unsigned char> read_all(const fs::path& path) {
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        fail_read(path, std::strerror(errno));
    std::vector<unsigned char> bytes;
    unsigned char buffer[1 << 16];
    for (;;) {
        ssize_t n = ::read(fd, buffer, sizeof buffer);
        if (n < 0) {
            if (errno == EINTR)
                continue;
            int err = errno;
            ::close(fd);
            fail_read(path, std::strerror(err));
        }
        if (n == 0)
            break;
        bytes.insert(bytes.end(), buffer, buffer + n);
    }
    ::close(fd);
    return bytes;
}

image::Image decode_png(const std::vector<unsigned char>& bytes, const fs::path& path) {
    int w = 0, h = 0, channels = 0;
    unsigned char* data =
        stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &w, &h, &channels, 3);
    if (data == nullptr)
        fail_read(path, std::string("not a valid PNG: ") + stbi_failure_reason());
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
    if (magic != "PF" && magic != "Pf")
        fail_read(path, "not a PFM file (expected 'PF' or 'Pf')");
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

void write_image(const image::Image& img, const fs::path& path, scene::Encoding encoding) {
    std::string ext = lower_extension(path);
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
    write_atomically(path, bytes);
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

void write_file_atomically(const fs::path& path, const std::vector<unsigned char>& bytes) {
    write_atomically(path, bytes);
}

}  // namespace illum::io
