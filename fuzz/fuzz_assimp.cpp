// Model files through assimp as illum drives it (io::import_scene: io::import_mesh's assimp
// path, then cameras, lights, materials and embedded textures): glTF 2.0 as JSON (.gltf) or
// binary (.glb, chosen by its "glTF" magic). assimp itself is not instrumented (Debian's
// library), so coverage guides by illum's side only.
#include "core/error.h"
#include "fuzz_util.h"
#include "io/scene_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace illum;
    bool glb = size >= 4 && data[0] == 'g' && data[1] == 'l' && data[2] == 'T' && data[3] == 'F';
    auto path = fuzz::write_file(glb ? "fuzz.glb" : "fuzz.gltf", fuzz::as_text(data, size));
    try {
        io::import_scene(path);
    } catch (const IoError&) {
    } catch (const InputError&) {
        // The checks before assimp (io/nesting_guard.h) name the file's line and column.
    }
    return 0;
}
