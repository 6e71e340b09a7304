// A minimal PNG writer for tests: stored (uncompressed) deflate blocks, so that a test
// controls every byte of the file: bit depth, colour type, row order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace illum::test {

using Bytes = std::vector<uint8_t>;

inline uint32_t png_crc32(const uint8_t* data, size_t size) {
    uint32_t crc = ~0u;
    for (size_t i = 0; i < size; ++i) {
        crc ^= data[i];
        for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

inline void put_be32(Bytes& out, uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<uint8_t>(v >> shift));
}

inline void put_png_chunk(Bytes& out, const char* type, const Bytes& data) {
    put_be32(out, static_cast<uint32_t>(data.size()));
    size_t start = out.size();
    out.insert(out.end(), type, type + 4);
    out.insert(out.end(), data.begin(), data.end());
    put_be32(out, png_crc32(out.data() + start, out.size() - start));
}

/// A PNG of `pixels`: the raw scanlines, top row first, without filter bytes; colour type
/// 0 grey, 2 RGB, 4 grey + alpha, 6 RGBA. At most 65535 bytes of scanlines (one stored block).
inline Bytes make_png(int width, int height, int bit_depth, int colour_type, const Bytes& pixels) {
    size_t row_bytes = pixels.size() / static_cast<size_t>(height);
    Bytes raw;
    for (int y = 0; y < height; ++y) {
        raw.push_back(0);  // filter: none
        auto row = pixels.begin() + static_cast<ptrdiff_t>(static_cast<size_t>(y) * row_bytes);
        raw.insert(raw.end(), row, row + static_cast<ptrdiff_t>(row_bytes));
    }
    // zlib: header, one final stored block, Adler-32.
    Bytes z = {0x78, 0x01, 0x01};
    auto len = static_cast<uint16_t>(raw.size());
    z.push_back(static_cast<uint8_t>(len));
    z.push_back(static_cast<uint8_t>(len >> 8));
    z.push_back(static_cast<uint8_t>(~len));
    z.push_back(static_cast<uint8_t>(static_cast<uint16_t>(~len) >> 8));
    z.insert(z.end(), raw.begin(), raw.end());
    uint32_t a = 1, b = 0;
    for (uint8_t c : raw) {
        a = (a + c) % 65521;
        b = (b + a) % 65521;
    }
    put_be32(z, (b << 16) | a);

    Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    Bytes ihdr;
    put_be32(ihdr, static_cast<uint32_t>(width));
    put_be32(ihdr, static_cast<uint32_t>(height));
    ihdr.insert(ihdr.end(),
                {static_cast<uint8_t>(bit_depth), static_cast<uint8_t>(colour_type), 0, 0, 0});
    put_png_chunk(png, "IHDR", ihdr);
    put_png_chunk(png, "IDAT", z);
    put_png_chunk(png, "IEND", {});
    return png;
}

}  // namespace illum::test
