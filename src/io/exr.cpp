#include "io/exr.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfCompression.h>
#include <Iex.h>
#include <half.h>

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "core/error.h"
#include "io/image_io.h"

namespace illum::io {

namespace {

/// The largest EXR image read: 2^28 pixels, as a scene's [image] (3 GiB of float RGB already).
constexpr int64_t max_exr_pixels = int64_t{1} << 28;

class MemoryOStream final : public Imf::OStream {
public:
    explicit MemoryOStream(std::vector<unsigned char>& out) : Imf::OStream("memory"), m_out(out) {}
    void write(const char c[], int n) override {
        size_t end = m_pos + static_cast<size_t>(n);
        if (end > m_out.size()) m_out.resize(end);
        std::memcpy(m_out.data() + m_pos, c, static_cast<size_t>(n));
        m_pos = end;
    }
    uint64_t tellp() override { return m_pos; }
    void seekp(uint64_t pos) override { m_pos = static_cast<size_t>(pos); }

private:
    std::vector<unsigned char>& m_out;
    size_t m_pos = 0;
};

class MemoryIStream final : public Imf::IStream {
public:
    MemoryIStream(const std::vector<unsigned char>& in, const std::string& name)
        : Imf::IStream(name.c_str()), m_in(in) {}
    bool read(char c[], int n) override {
        if (m_pos + static_cast<size_t>(n) > m_in.size())
            throw Iex::InputExc("unexpected end of file");
        std::memcpy(c, m_in.data() + m_pos, static_cast<size_t>(n));
        m_pos += static_cast<size_t>(n);
        return m_pos < m_in.size();
    }
    uint64_t tellg() override { return m_pos; }
    void seekg(uint64_t pos) override { m_pos = static_cast<size_t>(pos); }

private:
    const std::vector<unsigned char>& m_in;
    size_t m_pos = 0;
};

}  // namespace

std::vector<unsigned char> encode_exr(const image::Image& img, ExrPixelType type) {
    const int w = img.width;
    const int h = img.height;
    const size_t n = img.pixels.size();
    Imf::Header header(w, h);
    header.compression() = Imf::ZIP_COMPRESSION;
    Imf::PixelType pt = type == ExrPixelType::Half ? Imf::HALF : Imf::FLOAT;
    const char* names[3] = {"R", "G", "B"};
    for (const char* name : names) header.channels().insert(name, Imf::Channel(pt));

    // Planar copies in the file's pixel type (OpenEXR does not convert on output).
    std::vector<float> planes(type == ExrPixelType::Float ? 3 * n : 0);
    std::vector<half> half_planes(type == ExrPixelType::Half ? 3 * n : 0);
    for (size_t i = 0; i < n; ++i) {
        for (size_t c = 0; c < 3; ++c) {
            float v = img.pixels[i][static_cast<int>(c)];
            if (type == ExrPixelType::Float) {
                planes[c * n + i] = v;
            } else {
                half_planes[c * n + i] = half(v);
            }
        }
    }
    Imf::FrameBuffer fb;
    const size_t size = type == ExrPixelType::Float ? sizeof(float) : sizeof(half);
    for (size_t c = 0; c < 3; ++c) {
        char* base = type == ExrPixelType::Float
                         ? reinterpret_cast<char*>(planes.data() + c * n)
                         : reinterpret_cast<char*>(half_planes.data() + c * n);
        fb.insert(names[c], Imf::Slice(pt, base, size, size * static_cast<size_t>(w)));
    }
    std::vector<unsigned char> bytes;
    try {
        MemoryOStream stream(bytes);
        Imf::OutputFile file(stream, header);
        file.setFrameBuffer(fb);
        file.writePixels(h);
    } catch (const std::exception& e) {
        throw IoError(std::string("EXR encoding failed: ") + e.what());
    }
    return bytes;
}

image::Image decode_exr(const std::vector<unsigned char>& bytes, const std::string& name) {
    try {
        MemoryIStream stream(bytes, name);
        Imf::InputFile file(stream);
        const Imath::Box2i dw = file.header().dataWindow();
        // In 64 bits (the corners are any ints), and refused before anything is allocated: a
        // 400-byte header could otherwise ask for gigabytes (found by fuzz_texture).
        const int64_t w64 = int64_t{dw.max.x} - dw.min.x + 1;
        const int64_t h64 = int64_t{dw.max.y} - dw.min.y + 1;
        if (w64 < 1 || h64 < 1 || w64 * h64 > max_exr_pixels) {
            throw IoError(fmt::format("cannot read '{}': the data window is {}x{}; at most {} "
                                      "(2^28) pixels are allowed",
                                      name, w64, h64, max_exr_pixels));
        }
        const int w = static_cast<int>(w64);
        const int h = static_cast<int>(h64);
        const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
        const Imf::ChannelList& channels = file.header().channels();
        bool grey = channels.findChannel("R") == nullptr && channels.findChannel("Y") != nullptr;
        std::vector<float> planes(3 * n, 0.0f);
        Imf::FrameBuffer fb;
        const char* names[3] = {"R", "G", "B"};
        for (size_t c = 0; c < 3; ++c) {
            // Slices are addressed by absolute pixel coordinates: shift the base by the origin.
            char* base = reinterpret_cast<char*>(planes.data() + c * n) -
                         (static_cast<ptrdiff_t>(dw.min.x) +
                          static_cast<ptrdiff_t>(dw.min.y) * w) *
                             static_cast<ptrdiff_t>(sizeof(float));
            fb.insert(grey ? "Y" : names[c],
                      Imf::Slice(Imf::FLOAT, base, sizeof(float), sizeof(float) * static_cast<size_t>(w),
                                 1, 1, 0.0));
            if (grey) break;
        }
        file.setFrameBuffer(fb);
        file.readPixels(dw.min.y, dw.max.y);
        image::Image img(w, h);
        for (size_t i = 0; i < n; ++i) {
            for (size_t c = 0; c < 3; ++c) {
                img.pixels[i][static_cast<int>(c)] = planes[(grey ? 0 : c) * n + i];
            }
        }
        return img;
    } catch (const IoError&) {
        throw;
    } catch (const std::exception& e) {
        throw IoError("cannot read '" + name + "': not a valid EXR file: " + e.what());
    }
}

void write_exr(const image::Image& img, const std::filesystem::path& path, ExrPixelType type) {
    std::vector<unsigned char> bytes;
    try {
        bytes = encode_exr(img, type);
    } catch (const IoError& e) {
        throw IoError("cannot write '" + path.string() + "': " + e.what());
    }
    write_file_atomically(path, bytes);
}

image::Image read_exr(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError("cannot read '" + path.string() + "': " + std::strerror(errno));
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
    return decode_exr(bytes, path.string());
}

}  // namespace illum::io
