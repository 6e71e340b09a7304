// The PLY reader (ascii and binary) through io::import_mesh, which adds the conversion to the
// merged mesh and the parts.
#include "core/error.h"
#include "fuzz_util.h"
#include "io/mesh_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace illum;
    auto path = fuzz::write_file("fuzz.ply", fuzz::as_text(data, size));
    io::MeshImportOptions options;
    options.parts = true;
    try {
        io::import_mesh(path, options);
    } catch (const IoError&) {
    }
    return 0;
}
