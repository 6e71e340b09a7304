// The path tracer's render state (docs/path-tracing.md, "Render state and --resume"): the
// film's per-pixel sums in full precision, the samples done, and what the image depends on
// (seed, sampler, filter, size, max_depth, illum's version, a digest of the scene), written
// beside the image so that a stopped render can be continued to a bit-identical result.
//
// File format (little-endian), version 1:
//   8 bytes   magic 89 'I' 'L' 'S' 'T' 'A' 'T' 'E'
//   u32       format version (1)
//   u32       H, the length of the header text (at most 64 KiB)
//   H bytes   header: lines "key value\n" (version, width, height, spp, seed, max_depth,
//             filter, sampler, nonfinite, scene.<part> as 16 hex digits)
//   f64 x 3wh the per-pixel sums of the samples (r, g, b), row 0 at the top
//   f64 x 3wh the per-pixel sums of their squares
//   u32       CRC-32 (zlib's) of every byte before it
// Every pixel has `spp` samples (the film holds whole passes only).
#pragma once

#include "core/math.h"
#include "scene/scene.h"

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace illum::io {

/// 64-bit hashes of the parts of a loaded scene that can change a path-traced image (every
/// value and array, as bits; not names, source positions or the PNG encoding), so that a
/// refused state names which part differs.
struct SceneDigest {
    uint64_t camera = 0;
    uint64_t background = 0;
    uint64_t render = 0;  ///< the [render] settings
    uint64_t lights = 0;
    uint64_t materials = 0;
    uint64_t objects = 0;   ///< shapes, transforms, meshes as tessellated
    uint64_t textures = 0;  ///< decoded texels
};

SceneDigest scene_digest(const scene::Scene& scene);

struct RenderStateInfo {
    std::string version;  ///< illum's
    int width = 0;
    int height = 0;
    uint32_t spp = 0;
    uint32_t seed = 0;
    int max_depth = 0;
    std::string filter;   ///< box | tent | gaussian
    std::string sampler;  ///< sobol | independent
    uint64_t nonfinite_samples = 0;
    SceneDigest scene;
};

struct RenderState {
    RenderStateInfo info;
    std::vector<DVec3> sum;     ///< width * height
    std::vector<DVec3> sum_sq;  ///< width * height
};

/// Where the state of a render written to `image` goes: `image` + ".illum-state".
std::filesystem::path render_state_path(const std::filesystem::path& image);

/// Writes atomically (write_file_atomically: temporary, fsync, rename). Throws IoError.
void write_render_state(const std::filesystem::path& path, const RenderStateInfo& info,
                        std::span<const DVec3> sum, std::span<const DVec3> sum_sq);

/// Reads and checks a state (magic, version, header, size, checksum) before allocating the
/// sums. Throws IoError naming the path and what is wrong.
RenderState read_render_state(const std::filesystem::path& path);

/// What differs between a state's settings and a render's, one phrase each ("seed: 7 in the
/// state, 8 now"); empty when the state can be continued. The spp are not compared.
std::vector<std::string> render_state_differences(const RenderStateInfo& state,
                                                  const RenderStateInfo& now);

}  // namespace illum::io
