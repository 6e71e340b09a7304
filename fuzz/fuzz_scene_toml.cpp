// The scene file reader (io::parse_scene: toml++, then illum's checks), from memory. File
// references resolve in a private folder holding a small OBJ, PLY and texture (tri.obj,
// tri.ply, tex.ppm), so that `file = ...` and `texture = ...` reach the importers too.
// The memory budget is 1 MiB (as `--memory-limit 1M` would be for loading alone: the estimate
// counts the scene's meshes, textures and parsed text, not the process or a renderer), so a
// scene that asks for more than ~20,000 triangles is refused by the budget's check (fuzzed that
// way) instead of being tessellated and subdivided, slow work under ASan that reaches no new code.
#include "core/error.h"
#include "fuzz_util.h"
#include "io/scene_toml.h"
#include "scene/memory.h"

#include <exception>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace illum;
    static const bool files = [] {
        fuzz::write_file("tri.obj",
                         "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\n");
        fuzz::write_file("tri.ply",
                         "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                         "property float y\nproperty float z\nelement face 1\n"
                         "property list uchar int vertex_indices\nend_header\n"
                         "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
        fuzz::write_file("tex.ppm", "P3\n2 1\n255\n255 0 0 0 0 255\n");
        return true;
    }();
    (void)files;
    std::vector<Diagnostic> warnings;
    io::SceneLoadOptions options;
    options.memory = scene::memory_budget(uint64_t{1} << 20);
    try {
        io::parse_scene(fuzz::as_text(data, size), "fuzz.toml", fuzz::work_dir(), &warnings,
                        options);
    } catch (const InputError&) {
    } catch (const IoError&) {
    } catch (const scene::MemoryLimitError&) {
    }
    return 0;
}
