// Image decoding: textures from memory through stb_image (PNG, JPEG, TGA, BMP, GIF, PSD, PNM,
// Radiance HDR: io::decode_texture), and, for input with EXR's magic number or PFM's "PF" /
// "Pf", the reference-image reader io::read_image (OpenEXR, illum's own PFM reader).
// An image whose header claims more than 2^16 texels but no more than illum's limit (2^28) is
// valid work, not a new path: decoding it takes 0.05-1 s under ASan, so it is only read to its
// header. Claims beyond the limit are decoded, to fuzz the refusal.
#include "core/error.h"
#include "fuzz_util.h"
#include "io/image_io.h"
#include "io/texture_io.h"

#include <algorithm>
#include <cstring>
#include <optional>
#include <stb_image.h>
#include <string_view>

namespace {

int32_t int32_at(const uint8_t* p) {
    int32_t v;
    std::memcpy(&v, p, 4);  // EXR is little-endian, as x86
    return v;
}

/// The texels the header claims: stb_image's formats, or an EXR file's largest dataWindow.
std::optional<int64_t> claimed_texels(const uint8_t* data, size_t size, bool exr) {
    if (exr) {
        // Every dataWindow the header has (OpenEXR keeps the last one): the largest claim.
        constexpr std::string_view key("dataWindow\0box2i\0\x10\0\0\0", 21);
        std::optional<int64_t> most;
        for (const uint8_t* at = data;;) {
            at = std::search(at, data + size, key.begin(), key.end());
            if (size - static_cast<size_t>(at - data) < key.size() + 16) return most;
            const uint8_t* v = at + key.size();
            int64_t w = int64_t{int32_at(v + 8)} - int32_at(v) + 1;
            int64_t h = int64_t{int32_at(v + 12)} - int32_at(v + 4) + 1;
            if (w > 0 && h > 0) {
                int64_t texels = w > (int64_t{1} << 31) / h ? int64_t{1} << 31 : w * h;
                most = std::max(most.value_or(0), texels);
            }
            at = v;
        }
    }
    int width = 0, height = 0, channels = 0;
    if (!stbi_info_from_memory(data, static_cast<int>(size), &width, &height, &channels)) {
        return std::nullopt;
    }
    return int64_t{width} * height;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace illum;
    bool exr =
        size >= 4 && data[0] == 0x76 && data[1] == 0x2f && data[2] == 0x31 && data[3] == 0x01;
    bool pfm = size >= 2 && data[0] == 'P' && (data[1] == 'F' || data[1] == 'f');
    if (auto texels = claimed_texels(data, size, exr)) {
        if (*texels > (int64_t{1} << 16) && *texels <= (int64_t{1} << 28)) return 0;
    }
    try {
        if (exr || pfm) {
            io::read_image(fuzz::write_file("fuzz.img", fuzz::as_text(data, size)));
        } else {
            io::decode_texture({data, size}, "fuzz", scene::ColorSpace::Srgb);
        }
    } catch (const IoError&) {
    }
    return 0;
}
