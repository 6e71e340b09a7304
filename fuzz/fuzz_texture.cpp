// Image decoding: textures from memory through stb_image (PNG, JPEG, TGA, BMP, GIF, PSD, PNM,
// Radiance HDR: io::decode_texture), and, for input with EXR's magic number or PFM's "PF" /
// "Pf", the reference-image reader io::read_image (OpenEXR, illum's own PFM reader).
#include "core/error.h"
#include "fuzz_util.h"
#include "io/image_io.h"
#include "io/texture_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace illum;
    bool exr =
        size >= 4 && data[0] == 0x76 && data[1] == 0x2f && data[2] == 0x31 && data[3] == 0x01;
    bool pfm = size >= 2 && data[0] == 'P' && (data[1] == 'F' || data[1] == 'f');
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
