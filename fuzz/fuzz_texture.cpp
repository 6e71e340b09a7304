// Texture decoding from memory: stb_image (PNG, JPEG, TGA, BMP, GIF, PSD, PNM, Radiance HDR)
// through io::decode_texture, and OpenEXR through io::decode_exr for input with EXR's magic
// number.
#include <vector>

#include "core/error.h"
#include "io/exr.h"
#include "io/texture_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace illum;
    try {
        if (size >= 4 && data[0] == 0x76 && data[1] == 0x2f && data[2] == 0x31 && data[3] == 0x01) {
            io::decode_exr(std::vector<unsigned char>(data, data + size), "fuzz.exr");
        } else {
            io::decode_texture({data, size}, "fuzz", scene::ColorSpace::Srgb);
        }
    } catch (const IoError&) {
    }
    return 0;
}
