// The OBJ reader and its MTL libraries (io::read_obj). The input is an OBJ file, optionally
// followed by the line "#--mtl--" and an MTL file, written as fuzz.obj and fuzz.mtl in a
// private folder (`mtllib fuzz.mtl` in the OBJ part reads it).
#include "core/error.h"
#include "fuzz_util.h"
#include "io/obj.h"

#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace illum;
    std::string_view text = fuzz::as_text(data, size);
    constexpr std::string_view separator = "\n#--mtl--\n";
    size_t split = text.find(separator);
    std::string_view obj = text.substr(0, split);
    std::string_view mtl;
    if (split != std::string_view::npos) mtl = text.substr(split + separator.size());
    auto path = fuzz::write_file("fuzz.obj", obj);
    fuzz::write_file("fuzz.mtl", mtl);
    io::MeshImportOptions options;
    options.parts = true;  // both layouts: the merged mesh and the parts
    try {
        io::read_obj(path, options);
    } catch (const IoError&) {
    }
    return 0;
}
